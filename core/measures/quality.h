// Triangle and vertex quality: angles, aspect ratios, valences.
#pragma once

#include <vector>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct QualityReport {
  std::vector<double> face_min_angle;        // degrees, per face (by FaceId); NaN for non-triangles
  std::vector<double> face_aspect_ratio;     // circumradius / (2 inradius): 1 for equilateral
  double min_angle = 0, mean_min_angle = 0;  // degrees, over triangles
  double max_aspect_ratio = 0;
  std::vector<size_t> min_angle_histogram;  // 6 degree bins from 0 to 60
  std::vector<size_t> valence_histogram;  // index = valence (0..12), the last bin holds 12 and more
  double interior_valence6 = 0;           // fraction of interior vertices with valence 6
  size_t degenerate_faces = 0;            // zero area
};

/// O(faces + vertices).
QualityReport mesh_quality(const HalfedgeMesh& mesh);

/// Circumradius / (2 inradius) of a triangle (1 equilateral, infinite when degenerate).
double triangle_aspect_ratio(const Vec3& a, const Vec3& b, const Vec3& c);
/// The smallest angle of a triangle, degrees.
double triangle_min_angle(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace polylab

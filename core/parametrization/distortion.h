// How far a parametrization is from an isometry, per face and overall, from the singular
// values s1 >= s2 of each triangle's Jacobian (surface plane -> UV), after scaling the UVs to
// the surface's total area (Hormann, Levy and Sheffer 2007, "Mesh parameterization: theory
// and practice", section 2).
#pragma once

#include <vector>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct DistortionReport {
  size_t flipped = 0;     // triangles with negative orientation in UV
  size_t degenerate = 0;  // triangles with (near) zero UV area; no distortion is measured
  /// Angle distortion (conformal error) s1/s2 - 1: 0 for a conformal triangle.
  double angle_mean = 0, angle_max = 0;  // mean weighted by surface area
  /// Area distortion |ln(s1 s2)|: 0 where the triangle keeps its (normalized) area.
  double area_mean = 0, area_max = 0;
  /// Sander et al. (2001) L2 stretch of the map UV -> surface, sqrt((1/s1^2 + 1/s2^2) / 2)
  /// per face, and its area-weighted root mean square: 1 for an isometry, larger otherwise.
  double stretch_l2 = 0;
  /// Per face, indexed by FaceId; NaN for degenerate triangles and deleted faces.
  std::vector<double> face_angle, face_area, face_stretch;
};

/// Measures the UVs of a triangle mesh: the corner UVs h:texcoord if present, else the
/// vertex UVs v:texcoord (InputError if it has neither). O(faces).
DistortionReport measure_uv_distortion(const HalfedgeMesh& mesh);

}  // namespace polylab

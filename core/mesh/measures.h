// Differential-free geometric measures of a mesh: normals, areas, volume, bounds, edge lengths.
#pragma once

#include <array>

#include "core/geometry/bbox.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

/// Newell's normal of a polygon: the area-weighted normal, exact for planar polygons and a
/// robust average for non-planar ones. Unit length, or zero for a degenerate face.
Vec3 face_normal(const HalfedgeMesh& mesh, FaceId f);

/// Area of a (possibly non-planar) polygon: half the length of its Newell vector.
double face_area(const HalfedgeMesh& mesh, FaceId f);

Vec3 face_centroid(const HalfedgeMesh& mesh, FaceId f);

/// The centroid of a triangle given by its corners (the spatial trees' split key).
inline Vec3 triangle_centroid(const std::array<Vec3, 3>& t) {
  return (t[0] + t[1] + t[2]) / 3;
}

enum class NormalWeighting {
  Area,   // each face's normal weighted by its area
  Angle,  // weighted by the corner angle at the vertex (Thürmer and Wüthrich 1998)
};

/// Unit vertex normals, indexed by VertexId. Isolated vertices and vertices whose faces cancel
/// out get (0, 0, 0). Cost: O(halfedges).
std::vector<Vec3> vertex_normals(const HalfedgeMesh& mesh,
                                 NormalWeighting weighting = NormalWeighting::Angle);

/// Stores vertex_normals() in v:normal (added if missing) and returns the property.
VertexProperty<Vec3> compute_vertex_normals(HalfedgeMesh& mesh,
                                            NormalWeighting weighting = NormalWeighting::Angle);

/// Unit face normals into f:normal.
FaceProperty<Vec3> compute_face_normals(HalfedgeMesh& mesh);

double surface_area(const HalfedgeMesh& mesh);

/// Signed volume by the divergence theorem (sum over faces, fan-triangulated). Meaningful for
/// closed, consistently oriented meshes; positive when the faces point outward.
double enclosed_volume(const HalfedgeMesh& mesh);

BoundingBox bounding_box(const HalfedgeMesh& mesh);

struct EdgeLengthStats {
  size_t count = 0;
  double min = 0, max = 0, mean = 0, stddev = 0;
};
EdgeLengthStats edge_length_stats(const HalfedgeMesh& mesh);

// Inline: called per edge in the remesher's passes.
inline double edge_length(const HalfedgeMesh& mesh, EdgeId e) {
  return (mesh.position(mesh.vertex(e, 0)) - mesh.position(mesh.vertex(e, 1))).norm();
}

}  // namespace polylab

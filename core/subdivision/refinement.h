// What the face-splitting subdivision schemes share (Bærentzen et al. 2012, Guide to
// Computational Geometry Processing, ch. 7): the parameters, which edges are sharp (boundary
// and creases) and how each vertex is classified by them (Hoppe et al. 1994), and the
// assembly of one refined level: new vertices numbered old vertices first, then one per edge,
// then one per face; new faces given corner by corner; texture coordinates and colours carried
// along linearly (per corner within each face, so UV seams stay seams); sharp edges handed on
// to the halves they split into.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

enum class SubdivisionBoundary {
  Smooth,  // the scheme's rules for boundaries: a boundary is a crease curve
  Fixed,   // boundary vertices stay where they are; boundary edges are split at their midpoints
};

struct SubdivisionParams {
  int levels = 1;
  SubdivisionBoundary boundary = SubdivisionBoundary::Smooth;
  /// Edges whose faces' normals differ by more than this (degrees) are creases; 0: none.
  double crease_angle = 0;
};

/// Per edge (by EdgeId): 1 for boundary edges and for creases sharper than `crease_angle`.
std::vector<uint8_t> sharp_edges(const HalfedgeMesh& mesh, double crease_angle);

/// How a vertex is refined, by the sharp edges at it (Hoppe et al. 1994): none is smooth, one a
/// dart (smoothed like a smooth vertex), two a crease (smoothed along the crease curve), three
/// or more a corner (kept), and so is a boundary vertex of a single face. With a fixed
/// boundary, every boundary vertex is a corner.
enum class VertexRule : uint8_t { Smooth, Dart, Crease, Corner };

struct VertexClass {
  VertexRule rule = VertexRule::Smooth;
  /// For a crease: the other ends of its two sharp edges.
  VertexId crease_ends[2];
  /// A crease whose neighbourhood is that of a regular patch: an interior vertex of valence 6
  /// with three faces on each side, or a boundary vertex with three faces.
  bool regular_crease = false;
};

/// The vertex rule of a crease curve, the cubic B-spline's: 3/4 v + 1/8 of its two crease ends.
Vec3 crease_vertex_point(const HalfedgeMesh& mesh, VertexId v, const VertexClass& c);

std::vector<VertexClass> classify_vertices(const HalfedgeMesh& mesh,
                                           const std::vector<uint8_t>& sharp,
                                           SubdivisionBoundary boundary);

/// One refined level under construction. The scheme sets `positions` (old vertices, then edge
/// points, then face points if it makes them) and adds the faces; build() makes the mesh.
class Refinement {
 public:
  /// What a corner of a new face sits on, and so where its attributes come from.
  struct Corner {
    enum Kind : uint8_t { AtVertex, AtEdge, AtFace };
    Kind kind;
    /// AtVertex: the corner of face(h) at to_vertex(h). AtEdge: the edge of h, seen from
    /// face(h). AtFace: face(h).
    HalfedgeId h;
  };

  /// Numbers the live elements of `coarse`; `face_points` says whether the scheme adds a
  /// vertex per face.
  Refinement(const HalfedgeMesh& coarse, bool face_points);

  uint32_t vertex(VertexId v) const { return vertex_index_[v.idx()]; }
  uint32_t edge_point(EdgeId e) const { return n_vertices_ + edge_index_[e.idx()]; }
  uint32_t face_point(FaceId f) const { return n_vertices_ + n_edges_ + face_index_[f.idx()]; }
  size_t size() const { return n_vertices_ + n_edges_ + (face_points_ ? n_faces_ : 0); }

  /// The refined positions, indexed as above (the scheme fills all of them).
  std::vector<Vec3> positions;

  void add_face(std::initializer_list<Corner> corners);

  /// The faces of the 1-to-4 split of every triangle (Loop, midpoint), by its edge points.
  void split_triangles();
  /// The faces of the split of every n-gon into n quads around its face point (Catmull-Clark).
  void split_into_quads();

  /// The refined mesh, and in `sharp` (per EdgeId of the coarse mesh on entry) the sharp edges
  /// of the refined one: the two halves of every sharp edge.
  HalfedgeMesh build(std::vector<uint8_t>& sharp, Progress& progress) const;

 private:
  uint32_t corner_vertex(const Corner& c) const;

  const HalfedgeMesh& coarse_;
  bool face_points_;
  uint32_t n_vertices_ = 0, n_edges_ = 0, n_faces_ = 0;
  std::vector<uint32_t> vertex_index_, edge_index_, face_index_;
  std::vector<uint32_t> face_offsets_{0};
  std::vector<uint32_t> face_vertices_;
  std::vector<Corner> corners_;
};

/// One level of a scheme: the refined mesh, with `sharp` (per EdgeId) updated to it.
using SubdivisionLevel = std::function<HalfedgeMesh(
    const HalfedgeMesh&, std::vector<uint8_t>& sharp, const SubdivisionParams&, Progress&)>;

/// Runs `params.levels` levels, starting from the boundary and the creases of `mesh`, each level
/// given its share of the bar by the growth of the face count per level.
HalfedgeMesh subdivide_levels(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                              double growth, Progress& progress, const SubdivisionLevel& level);

/// Checks that the mesh can be subdivided by a scheme for `face_size`-gons (0: any polygons):
/// InputError otherwise, naming the face that is not and what to run first.
void require_faces(const HalfedgeMesh& mesh, size_t face_size, const char* scheme);

}  // namespace polylab

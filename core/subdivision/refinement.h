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
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/mesh/polygon_soup.h"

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
  /// Adaptive refinement: per vertex of the input, 1 where to refine (empty: everywhere). The
  /// faces whose corners are all selected refine; each level then refines the new faces inside
  /// the region refined before, one ring in from its rim, so the transition faces a level makes
  /// are never split again and keep their shape.
  std::vector<uint8_t> selection;
};

/// What one level hands on to the next.
struct LevelState {
  std::vector<uint8_t> sharp;   // per EdgeId: boundary edges and creases
  std::vector<uint8_t> refine;  // per FaceId: the faces to refine (empty: every face)
  std::vector<uint8_t>
      corners;  // per VertexId: vertices that stay corners (Doo-Sabin's kept points)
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

/// The point after v on the sharp curve that runs from `other` through v: the crease's other end
/// if v is a crease vertex, else (v ends the curve) the mirror image of `other` in v.
Vec3 curve_point_beyond(const HalfedgeMesh& mesh, const std::vector<VertexClass>& classes,
                        VertexId v, VertexId other);

/// The vertex rule of a crease curve, the cubic B-spline's: 3/4 v + 1/8 of its two crease ends.
Vec3 crease_vertex_point(const HalfedgeMesh& mesh, VertexId v, const VertexClass& c);

std::vector<VertexClass> classify_vertices(const HalfedgeMesh& mesh,
                                           const std::vector<uint8_t>& sharp,
                                           SubdivisionBoundary boundary);

/// One refined level under construction: the scheme sets `positions` (old vertices, which start
/// where they are, then edge points, then face points if it makes them); build() makes the refined
/// mesh directly from the coarse one's connectivity (no polygon soup, no edge matching), in
/// O(corners).
class Refinement {
 public:
  enum class Split {
    Triangles,  // every triangle into four (Loop, midpoint)
    Quads,      // every n-gon into n quads around its face point (Catmull-Clark)
  };

  /// `coarse` must have no deleted elements (subdivide_levels sees to it).
  Refinement(const HalfedgeMesh& coarse, Split split);

  uint32_t vertex(VertexId v) const { return v.idx(); }
  uint32_t edge_point(EdgeId e) const { return n_vertices_ + e.idx(); }
  uint32_t face_point(FaceId f) const { return n_vertices_ + n_edges_ + f.idx(); }
  size_t size() const { return n_vertices_ + n_edges_ + (split_ == Split::Quads ? n_faces_ : 0); }

  /// The refined positions, indexed as above (the scheme fills all of them).
  std::vector<Vec3> positions;

  /// The refined mesh, and `state` (of the coarse mesh on entry) updated to it: the sharp edges
  /// are the two halves of every sharp edge. With faces to refine (adaptive), only those split,
  /// with the red-green closure (Bank et al. 1983): a triangle with all three edges split splits
  /// too, one with one or two split edges is cut into two or three without a new point; other
  /// polygons take the edge points of their split edges as extra corners. Vertices and edge
  /// points whose faces do not all refine are kept where they are or put at the edge's midpoint,
  /// so the unrefined part keeps its shape.
  HalfedgeMesh build(LevelState& state, Progress& progress);

 private:
  HalfedgeMesh build_uniform(std::vector<uint8_t>& sharp, Progress& progress);
  HalfedgeMesh build_adaptive(LevelState& state, Progress& progress);

  const HalfedgeMesh& coarse_;
  Split split_;
  uint32_t n_vertices_, n_edges_, n_faces_;
};

/// One level of a scheme: the refined mesh, with `state` updated to it.
using SubdivisionLevel = std::function<HalfedgeMesh(const HalfedgeMesh&, LevelState& state,
                                                    const SubdivisionParams&, Progress&)>;

/// Per FaceId: 1 for the faces a selection (per vertex) refines, those whose corners are all
/// selected.
std::vector<uint8_t> selected_faces(const HalfedgeMesh& mesh,
                                    const std::vector<uint8_t>& selection);

/// Runs `params.levels` levels, starting from the boundary and the creases of `mesh` and the
/// faces of the selection, each level given its share of the bar by the growth of the face count
/// per level. InputError if a selection covers no whole face.
HalfedgeMesh subdivide_levels(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                              double growth, Progress& progress, const SubdivisionLevel& level);

/// The refined mesh of a scheme that builds its faces as polygons (sqrt(3), Doo-Sabin, adaptive
/// levels): fresh normals if the coarse mesh had normals, and in `sharp` the refined edges
/// between the vertex pairs of `sharp_pairs`.
HalfedgeMesh build_from_polygons(const PolygonSoup& soup, const HalfedgeMesh& coarse,
                                 const std::vector<std::pair<uint32_t, uint32_t>>& sharp_pairs,
                                 std::vector<uint8_t>& sharp);

/// Adaptive levels: the faces of `fine` (built from `soup`, face for face) that the next level
/// refines, the pieces of refined faces (`piece`, per face of the soup) none of whose corners is
/// on the rim of the refined region (`rim`, per soup vertex; those past its end are not), one
/// ring in from it, so the transition faces a level makes are never cut again.
std::vector<uint8_t> next_refinement(const PolygonSoup& soup, const HalfedgeMesh& fine,
                                     const std::vector<uint8_t>& piece,
                                     const std::vector<uint8_t>& rim, const char* scheme);

/// Checks that the mesh can be subdivided by a scheme for `face_size`-gons (0: any polygons):
/// InputError otherwise, naming the face that is not and what to run first.
void require_faces(const HalfedgeMesh& mesh, size_t face_size, const char* scheme);

}  // namespace polylab

// Quadric error simplification (Garland and Heckbert 1997): edges collapse in order of the
// squared distance of their optimal vertex to the planes of the faces merged into it.
#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

enum class DistanceTracking {
  Off,
  On,
  Auto  // on for inputs of at most kAutoTrackingFaces faces
};
constexpr size_t kAutoTrackingFaces = 25000;

/// One collapse as simplify_qem made it: vertex `from` merges into vertex `to` (indices of the
/// mesh after simplify_qem's garbage collection) at `position`, with its quadric error and the
/// error bound reported.
struct QemCollapse {
  uint32_t from = 0, to = 0;
  Vec3 position = Vec3::Zero();
  double quadric_error = 0, error_bound = 0;
};

struct QemParams {
  size_t target_faces = 0;  // stop at this many faces (0: only the error bound stops)
  /// Without tracking (below): stop before the first collapse whose vertex would be farther
  /// than this (model units) from the planes of the original faces merged into it. The bound
  /// is conservative: it is the root of the sum of squared plane distances, which no single
  /// distance exceeds. With tracking: refuse every collapse whose tracked distance exceeds it.
  double max_error = std::numeric_limits<double>::infinity();
  /// Constraint quadrics (planes through each boundary edge, perpendicular to its face) keep
  /// boundaries where they are; boundary vertices then only slide along their boundary.
  bool preserve_boundary = true;
  /// Edges whose faces meet at more than this angle (degrees; 0: none) are kept as sharp
  /// features with the same constraint quadrics.
  double feature_angle = 0;
  /// Refuse collapses that leave a triangle with circumradius / (2 inradius) above this
  /// (0: no cap). 1 is equilateral; a cap of about 10-20 keeps slivers out.
  double max_aspect_ratio = 0;
  /// Track the distance between the result and the input (Klein, Liebich and Strasser 1996)
  /// and put it first in the order of collapses, the quadric error second. The quadric alone
  /// misses faces that cut off a thin part or bridge a groove between well placed vertices,
  /// which matters most in coarse results: the bunny at 10% has a symmetric Hausdorff error of
  /// 1.37% of its diagonal without, 0.83% with. It costs 40 to 60 times the plain quadric's
  /// time (the bunny: 0.1 s against 2 ms), hence Auto. With tracking, max_error bounds the
  /// tracked distance, not the quadric's far larger sum, except along boundaries and
  /// features, whose constraint quadrics keep their bound.
  DistanceTracking track_distance = DistanceTracking::Auto;
  /// Told of every collapse just before it is made, with the faces left after it (a trace).
  std::function<void(const QemCollapse&, size_t faces_after)> on_collapse;
};

/// Makes collapses [begin, end) of a log on the mesh simplify_qem started from (after its
/// garbage collection), so the first `end` collapses give its positions and connectivity as
/// they were then (normals, colours and UVs are not blended as simplify_qem does).
void replay_collapses(HalfedgeMesh& mesh, const std::vector<QemCollapse>& log, size_t begin,
                      size_t end);

struct QemReport {
  size_t faces_before = 0, faces_after = 0;
  size_t collapses = 0;
  /// The largest error bound of a collapse that was made (model units): the tracked distance
  /// when tracking, else the root of the quadric error.
  double max_error = 0;
  bool tracked = false;  // whether the distance was tracked
  bool stopped_by_error = false;
};

/// Simplifies a triangle mesh in place (polygon meshes: throws InputError; triangulate first).
/// Every collapse passes the link condition (topology: genus, boundaries and manifoldness are
/// kept) and a normal-flip test on all changed faces. The optimal position solves the quadric's
/// 3x3 system regularized toward the edge midpoint, so singular quadrics (flat regions,
/// straight creases) place the vertex near the edge instead of far away. Vertex
/// normals, colours and texture coordinates (per vertex, or per corner with seams kept) are
/// interpolated along each collapsed edge; other per-vertex and per-face scalars stay with
/// the elements that remain.
/// Without distance tracking or corner UVs, the collapses run in passes on compact arrays
/// (batched_collapses, quadric.h): each pass ranks all edges once and collapses them in that
/// order, each vertex at most once, and the mesh is built again from the arrays at the end.
/// Otherwise they run one at a time on the halfedge mesh from an indexed heap (keys updated
/// in place), which leaves deleted elements for garbage_collection(). Both are O(n log n).
QemReport simplify_qem(HalfedgeMesh& mesh, const QemParams& params, Progress& progress);

}  // namespace polylab

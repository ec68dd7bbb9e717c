// Mesh optimization by edge flips: each flip replaces the diagonal of two triangles by the
// other one, changing connectivity and, off the plane, a little of the shape.
#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

enum class FlipEnergy {
  /// Maximize the smallest angle of the two triangles (Lawson's flip; in the plane it yields
  /// the Delaunay triangulation, on a surface the intrinsic Delaunay criterion of the
  /// triangles as they are).
  MinAngle,
  /// Bring valences toward 6 inside and 4 on the boundary (Botsch and Kobbelt 2004).
  Valence,
  /// Minimize the sum of squared dihedral angles (between face normals) over the edges of
  /// the two triangles: edges align with the directions of least curvature (Dyn, Hormann,
  /// Kim and Levin 2001).
  Dihedral,
};

struct FlipParams {
  FlipEnergy energy = FlipEnergy::MinAngle;
  /// A flip is only taken when its new triangles stay within this distance (model units) of
  /// the surface as it was before optimization (infinity: no bound).
  double max_deviation = std::numeric_limits<double>::infinity();
  /// Edges never to flip (indexed by EdgeId; empty: none), e.g. sharp features.
  const std::vector<uint8_t>* locked_edges = nullptr;
  size_t max_flips = 0;  // 0: up to 50 flips per edge, a guard that is never reached in practice
  /// Told of every flip just before it is made (a trace).
  std::function<void(EdgeId)> on_flip;
  /// Whether to report the energy before and after (two passes over the whole mesh, which a
  /// caller flipping a few edges many times, as remeshing does, need not pay for).
  bool measure_energy = true;
};

struct FlipReport {
  size_t flips = 0;
  double energy_before = 0, energy_after = 0;  // min angle (degrees), sum of |valence - target|,
                                               // or sum of squared dihedral angles
};

/// Flips greedily from a work queue until no flip improves the energy locally. Each energy
/// strictly improves with every flip, so it terminates. A flip is refused if the new edge
/// exists already, if a new triangle is degenerate or folds over (its normal turns more than
/// 90 degrees from the old ones), or if it leaves the deviation bound. Triangle meshes only
/// (InputError otherwise). O(n) flips in practice, O(log n) each with a deviation bound.
FlipReport optimize_flips(HalfedgeMesh& mesh, const FlipParams& params, Progress& progress);

/// |valence + change - target| of a vertex, the target being 6 inside and 4 on the boundary.
int valence_deviation(const HalfedgeMesh& mesh, VertexId v, int change = 0);

/// Whether flipping edge a-b of the triangles (a, b, c) and (b, a, d) gives two triangles that
/// are not degenerate and whose normals stay within 90 degrees of both old ones (no fold).
bool flip_keeps_orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Every vertex's valence minus its target (6 inside, 4 on the boundary), kept up to date
/// through flips: counting by a walk around the vertex is what valence flips spent most of
/// their time on.
class Valences {
 public:
  explicit Valences(const HalfedgeMesh& mesh);
  /// How much flipping interior edge e lowers the sum of |valence - target| over its four
  /// corners (the ends of e lose an edge, the apexes of its triangles gain one).
  int flip_gain(const HalfedgeMesh& mesh, EdgeId e) const;
  /// Call before flip(mesh, e): moves the counts with it.
  void flip(const HalfedgeMesh& mesh, EdgeId e);

 private:
  std::vector<int> deviation_;
};

/// The energy the flips optimize, over the whole mesh (what FlipReport reports).
double flip_energy(const HalfedgeMesh& mesh, FlipEnergy energy);

}  // namespace polylab

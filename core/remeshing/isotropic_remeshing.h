// Isotropic remeshing (Botsch and Kobbelt 2004, "A remeshing approach to multiresolution
// modeling"): equal edge lengths, valence 6, near-equilateral triangles, on the input surface.
#pragma once

#include <functional>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct IsotropicRemeshReport;

struct IsotropicRemeshParams {
  double target_edge_length = 0;  // model units; must be positive
  int iterations = 10;
  /// Edges whose faces meet at more than this angle (degrees) are sharp features: they stay
  /// edges of the result, remeshed along themselves. Feature and boundary vertices where the
  /// line turns by more than this are corners and never move. 0: no features (boundaries
  /// are still kept, but their corners may be rounded).
  double feature_angle = 60;
  /// Project the vertices back onto the input surface (and feature lines) after each
  /// relaxation; without it the surface slowly shrinks where it is curved.
  bool project = true;
  /// Told after every iteration (1, 2, ...) and after the regularization rounds that follow
  /// (0), with the counts so far (a trace).
  std::function<void(int iteration, const HalfedgeMesh&, const IsotropicRemeshReport&)> on_pass;
};

struct IsotropicRemeshReport {
  size_t splits = 0, collapses = 0, flips = 0;
  size_t feature_edges = 0;  // of the input, boundaries included
  size_t corners = 0;        // vertices held fixed
};

/// Each iteration: split edges longer than 4/3 of the target at their midpoint, collapse edges
/// shorter than 4/5 of it (unless that makes an edge longer than 4/3, breaks the link
/// condition or flips a face), flip edges toward valence 6 (4 on boundaries), move vertices
/// toward the centroid of their neighbours within the tangent plane (feature vertices along
/// their feature line), and project onto the input: by a walk over the input's triangles from
/// the one the vertex was last on (SurfaceWalk), with a BVH search where the walk ends farther
/// than a hundredth of an edge from the point, and for feature lines. Then three rounds per
/// iteration of random valence-neutral flips (which move 5-7 dislocations until pairs meet
/// and cancel), greedy valence flips and relaxation: they take the share of valence-6
/// vertices on a sphere or the bunny from about 81% to over 90%, for about 70% more time.
/// Last, min-angle flips on the edges of triangles below 25 degrees and one more relaxation
/// remove the thin triangles that few iterations leave. The random flips use a fixed seed:
/// the same input and parameters give the same mesh. Boundaries and features keep their place.
/// Triangle meshes only (InputError otherwise). O(n log n) per iteration. Vertex normals are
/// recomputed if the mesh had them; other attributes (colours, UVs) do not survive new
/// vertices and are removed.
IsotropicRemeshReport remesh_isotropic(HalfedgeMesh& mesh, const IsotropicRemeshParams& params,
                                       Progress& progress);

}  // namespace polylab

// Distances between two surfaces, as Metro does (Cignoni, Rocchini and Scopigno 1998): points
// sampled uniformly over one surface, and their closest points on the other (through a BVH).
#pragma once

#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct DistanceParams {
  size_t samples = 100000;  // per direction, on top of the surface's vertices
  uint64_t seed = 1;
};

struct OneSidedDistance {
  double max = 0;  // the one-sided Hausdorff distance
  double rms = 0;  // root mean square over the (area-uniform) samples
  double mean = 0;
};

struct DistanceReport {
  OneSidedDistance forward;   // from the mesh to the reference
  OneSidedDistance backward;  // from the reference to the mesh
  double hausdorff = 0;       // max of both directions
  double rms = 0;             // over both sample sets together
  double diagonal = 0;        // of the reference's bounding box; ratios are fractions of it
  std::vector<double> vertex_distance;  // per vertex of the mesh (by VertexId): to the reference
};

/// O((samples + vertices) log n). Throws InputError if either surface has no faces.
DistanceReport mesh_distance(const HalfedgeMesh& mesh, const HalfedgeMesh& reference,
                             const DistanceParams& params, Progress& progress);

}  // namespace polylab

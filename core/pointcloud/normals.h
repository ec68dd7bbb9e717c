// Normals of a point cloud (Hoppe, DeRose, Duchamp, McDonald and Stuetzle 1992): the direction
// of least variance of each point's neighbourhood (PCA), then a consistent orientation
// propagated over a minimum spanning tree of the neighbour graph, weighted 1 - |n_i . n_j| so
// that the propagation follows flat regions first, plus how far the neighbour lies along the
// normals, so that it does not jump across thin parts (ears, walls) where the two sides'
// normals are parallel and opposite; or each normal turned toward a viewpoint.
#pragma once

#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

enum class NormalOrientation {
  Mst,        // Hoppe's propagation; each tree's root (its highest point) points up (+z)
  Viewpoint,  // toward `viewpoint` (a scanner's position)
  None,       // PCA's arbitrary signs
};

struct NormalParams {
  int k = 12;         // neighbours for PCA and for the orientation graph
  double radius = 0;  // > 0: PCA over the points within this radius instead of k
  NormalOrientation orient = NormalOrientation::Mst;
  Vec3 viewpoint = Vec3::Zero();
};

struct NormalReport {
  size_t trees = 0;  // connected parts of the neighbour graph, each oriented on its own
};

/// One unit normal per vertex (indexed by VertexId). InputError for fewer than 3 points, or
/// when a neighbourhood has no spread (all duplicates, or collinear): raise k or downsample.
/// O(n k log n).
std::vector<Vec3> estimate_normals(const HalfedgeMesh& cloud, const NormalParams& params,
                                   Progress& progress, NormalReport* report = nullptr);

}  // namespace polylab

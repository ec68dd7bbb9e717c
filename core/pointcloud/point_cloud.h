// A point cloud is a HalfedgeMesh with vertices and no faces; v:normal and v:color are its
// optional attributes. These helpers check and reshape one.
#pragma once

#include <string>
#include <vector>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

class PointKdTree;

/// The positions of the live vertices, after checking there are at least `min_points` and that
/// every coordinate is finite (InputError naming `what` otherwise).
std::vector<Vec3> checked_points(const HalfedgeMesh& cloud, size_t min_points, const char* what);

/// Values given in the order of checked_points() (live vertices), spread to one per vertex
/// slot (indexed by VertexId), `fill` at deleted slots.
template <class T>
std::vector<T> by_vertex(const HalfedgeMesh& cloud, const std::vector<T>& dense, const T& fill) {
  std::vector<T> out(cloud.vertices_size(), fill);
  size_t i = 0;
  for (VertexId v : cloud.vertices())
    if (!cloud.is_deleted(v)) out[v.idx()] = dense[i++];
  return out;
}

/// The cloud made of the vertices where keep[v] is set (indexed by VertexId), with every vertex
/// property carried along (faces on dropped vertices go with them).
HalfedgeMesh keep_points(const HalfedgeMesh& cloud, const std::vector<char>& keep);

/// The average spacing of the points: the mean distance to the nearest other point, from at
/// most 2000 evenly spread points. 0 for fewer than 2 points. With a tree already built over
/// the points, pass it instead.
double mean_point_spacing(const std::vector<Vec3>& points);
double mean_point_spacing(const PointKdTree& tree);

}  // namespace polylab

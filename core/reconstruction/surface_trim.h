// Keeping the part of a reconstructed surface that the data supports. A reconstruction closes
// what the points leave open (the far side of a single scan, a hole): these cut such invented
// geometry away, by distance to the points or by their sampling density there (as
// PoissonRecon's surface trimmer does), so that an open scan gives an open surface.
#pragma once

#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct TrimReport {
  size_t removed_faces = 0;
  size_t split_vertices = 0;  // vertices where two kept fans met, made two
};

/// Removes the faces whose centroid is farther than `reach` from every point. O(F log n).
TrimReport crop_to_points(HalfedgeMesh& mesh, const std::vector<Vec3>& points, double reach,
                          Progress& progress);

/// Removes the faces where the sampling density (8 / (pi r^2), r the distance to the 8th
/// nearest point, averaged over the face's corners) is below the `quantile` of the points'
/// own densities. O((V + n) log n).
TrimReport trim_by_density(HalfedgeMesh& mesh, const std::vector<Vec3>& points, double quantile,
                           Progress& progress);

}  // namespace polylab

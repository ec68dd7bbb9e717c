// Screened Poisson surface reconstruction (Kazhdan, Bolitho and Hoppe 2006, "Poisson surface
// reconstruction"; Kazhdan and Hoppe 2013, "Screened Poisson surface reconstruction"). The
// oriented points define a vector field V (their normals, splatted with their share of the
// surface area); the indicator function chi of the solid is the one whose gradient fits V best,
// screened so that it also takes one value (the surface's) at the points:
//
//   E(chi) = int |grad chi - V|^2 + alpha sum_s a_s (chi(s) - 1/2)^2.
//
// chi lives in the span of degree-2 B-splines on an adaptive octree (poisson_octree.h), fine
// near the samples and coarse elsewhere; each sample is splatted at the depth where its node
// holds about samples_per_node samples, so sparse regions get smoother, wider support. The
// system is solved depth by depth, coarse to fine (a cascadic multigrid): each depth solves by
// conjugate gradients for its detail given the coarser solution. The surface is chi's level
// set at the average value at the samples, extracted by dual marching cubes on the octree
// (crack-free across depths), optionally trimmed where the sampling density is low.
#pragma once

#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct PoissonParams {
  int depth = 8;                  // finest octree depth: 2^depth nodes across the cube, <= 10
  double point_weight = 4;        // screening weight alpha (0: the unscreened 2006 method)
  double samples_per_node = 1.0;  // samples a node holds at the depth a sample is splatted at
  double density_trim = 0;        // quantile of the samples' density below which the surface is
                                  // removed (0: keep the closed surface), in [0, 1)
  double scale = 1.1;             // side of the cube over the longest side of the points' box
  int full_depth = 5;             // the octree is complete down to this depth
  int iterations = 8;             // conjugate-gradient iterations per depth, at most
  double tolerance = 1e-6;        // or until the residual falls by this factor
};

struct PoissonReport {
  size_t active_nodes = 0;  // unknowns of the system, all depths
  size_t ghost_nodes = 0;
  std::vector<size_t> active_per_depth;  // [d] for d = 0..depth (0 at depth 0)
  size_t leaves = 0;                     // leaves of the active tree (extraction cells)
  int deepest_splat = 0;                 // the finest depth a sample reached
  double mean_splat_depth = 0;
  int iterations = 0;   // conjugate-gradient iterations, all depths
  double residual = 0;  // relative residual at the finest depth
  double iso_value = 0;
  bool flipped = false;  // the normals pointed inward: the surface was turned around
  size_t trimmed_faces = 0;
  size_t non_manifold_repairs = 0;
  double seconds_tree = 0, seconds_system = 0, seconds_solve = 0, seconds_extract = 0,
         seconds_trim = 0;
};

/// A closed (or, with density_trim, trimmed) manifold surface through the oriented points
/// (unit normals; their orientation must be consistent, outward or all inward). InputError for
/// fewer than 4 points, normals missing or zero, coordinates that are not finite, or a depth
/// outside [2, 10]. Cost: O(n log n) for the samples plus O(nodes * iterations) for the
/// solve, where the nodes grow with the surface area at the finest depth.
HalfedgeMesh reconstruct_poisson(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                                 const PoissonParams& params, Progress& progress,
                                 PoissonReport* report = nullptr);

/// Each point's share of the surface area: pi r^2 / k with r the distance to its k-th nearest
/// neighbour, capped at 8 times the median so that stray points do not weigh as a patch.
/// The density of a point is the inverse. O(n k log n).
std::vector<double> sample_areas(const std::vector<Vec3>& points, Progress& progress, int k = 8);

}  // namespace polylab

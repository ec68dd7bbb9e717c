// A simulated single-view range scanner, for test data and samples that behave like real
// scans: a pinhole camera at a viewpoint casts a square grid of rays over the model's
// bounding sphere and keeps the first hit of each, the way a laser triangulation or
// time-of-flight scanner sees a surface. What real scans have, the simulation has too: only
// the side facing the scanner, a density that falls with distance and with the angle to the
// surface, no returns at grazing angles, random dropouts, and noise along the ray.
#pragma once

#include <cstdint>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct RangeScanParams {
  Vec3 viewpoint = Vec3::Zero();  // scanner position, model units; outside the bounding sphere
  int resolution = 256;           // rays per side of the image: resolution^2 rays
  double noise = 0;               // standard deviation of the range error, model units
  double dropout = 0.05;          // fraction of rays lost at random
  double max_incidence_deg = 80;  // rays meeting the surface more obliquely return nothing
  uint64_t seed = 1;
};

struct RangeScanReport {
  size_t rays = 0;
  size_t hits = 0;     // rays that met the surface
  size_t grazing = 0;  // hits lost to the incidence limit
  size_t dropped = 0;  // hits lost at random
};

/// The scan as a point cloud (no normals: a scanner measures positions). InputError for a
/// model without faces, or a viewpoint inside the model's bounding sphere.
/// Cost: O(resolution^2 log n).
HalfedgeMesh simulate_range_scan(const HalfedgeMesh& surface, const RangeScanParams& params,
                                 Progress& progress, RangeScanReport* report = nullptr);

}  // namespace polylab

// Delaunay refinement (Ruppert 1995; Shewchuk 2002, "Delaunay refinement algorithms for
// triangular mesh generation"; Bærentzen et al. 2012, ch. 14): new points go in at the
// circumcentres of triangles whose smallest angle is too small or whose area too large, and at
// the midpoints of segments a point encroaches upon (lies inside the diametral circle of).
// A circumcentre that would encroach upon segments is not inserted; the segments are split
// instead. Segments at an input vertex are split on concentric shells (powers of two from it),
// and a skinny triangle whose shortest edge joins two points on one shell of two segments that
// meet at a small input angle is left as it is: such angles cannot be improved, and this is
// what makes the method terminate with them (Shewchuk 2002, sec. 3.6).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/delaunay/delaunay_2d.h"

namespace polylab {

struct Refine2dParams {
  /// The smallest angle wanted, in degrees. Ruppert's method is proved to end up to 20.7° and
  /// does in practice up to about 33°.
  double min_angle = 20;
  /// The largest triangle area as a fraction of the domain's area, or 0 for no limit.
  double max_area_fraction = 0;
  /// At most this many new points.
  size_t max_new_points = 4'000'000;
};

/// A point refinement added, and where it falls in the triangulation before refinement: the
/// corners (input point indices) and weights of the triangle it lies in.
struct SteinerPoint {
  Vec2 position;
  std::array<uint32_t, 3> corners;
  Vec3 weights;
};

struct Refined2d {
  /// Triangles over the input points followed by the new ones (index points.size() + k is
  /// new_points[k]).
  Delaunay2d triangulation;
  std::vector<SteinerPoint> new_points;
  /// Triangles left below the angle at small input angles.
  size_t small_input_angle_triangles = 0;
  /// Whether max_new_points stopped the refinement.
  bool capped = false;
};

/// Refines the (constrained) Delaunay triangulation of the points: inside the constraints with
/// params.inside_only, else inside the convex hull, whose edges then count as segments.
Refined2d delaunay_refine_2d(const std::vector<Vec2>& points, const Delaunay2dParams& params,
                             const Refine2dParams& refine, Progress& progress);

}  // namespace polylab

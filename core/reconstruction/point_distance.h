// Distance fields of a point cloud on a grid, for volumetric reconstruction: the signed
// distance to the tangent planes of oriented points (Hoppe et al. 1992), known only in a
// narrow band around the points, and the plain (unsigned) distance to the nearest point.
#pragma once

#include <vector>

#include "core/error.h"
#include "core/isosurface/scalar_grid.h"

namespace polylab {

struct PointDistanceParams {
  int k = 6;         // neighbours whose tangent planes are averaged (Gaussian weights)
  double band = 0;   // nodes farther than this from every point stay NaN (model units), > 0
  double sigma = 0;  // width of the weights (model units); 0: half the band
};

/// Fills the nodes of `grid` within `band` of a point with the weighted signed distance to the
/// tangent planes of the nearest points, negative inside (normals point out); others NaN.
/// Preconditions: points and unit normals of equal, non-zero size. O(band nodes * k log n).
void signed_distance_from_points(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                                 ScalarGrid& grid, const PointDistanceParams& params,
                                 Progress& progress);

struct Classification {
  size_t enclosed = 0;     // unknown nodes the band encloses (now inside)
  size_t leaks = 0;        // known inside (negative) nodes next to the outside: the band is open
  size_t inside_band = 0;  // known inside (negative) nodes
};

/// Unknown (NaN) nodes that the grid's border reaches through unknown nodes become +value,
/// the others (enclosed by the band) -value: the inside and outside of a closed band. Where
/// the band is open (an open surface, or samples too sparse for the band), inside nodes touch
/// the outside; they are counted as leaks.
Classification classify_unknown_nodes(ScalarGrid& grid, float value);

/// The width of the band around the points where their distance is computed: 3 cells, or
/// 4 point spacings where the samples are sparser (so that the band has few holes between
/// randomly spread samples), but no more than 6 cells: where sparse samples leave gaps, the
/// closing surface fills them (close_with_surface), and a wider band would only extrapolate
/// tangent planes farther. `spacing` is the points' mean_point_spacing().
double distance_band(double spacing, double cell);

/// Marks the nodes within `band` of any point (index per node, 1 = near), and possibly some
/// up to half a cell diagonal farther. O(points + occupied nodes * band^3).
std::vector<char> nodes_near_points(const std::vector<Vec3>& points, const ScalarGrid& grid,
                                    double band);

/// Fields a method knows only within a band of the points (a signed distance there, NaN
/// elsewhere) are completed everywhere so that their zero set is closed: the unknown nodes
/// take the signed distance to a closing surface, a screened Poisson reconstruction of the
/// same points (closed by construction, and closing holes and the far side of an open scan
/// smoothly), and in the outer half of the band the method's values blend into it, so that the
/// two zero sets join without a step. Inside and outside cannot leak into each other, whatever
/// the band's holes.

/// The closing surface: Poisson at the depth of a grid of `resolution` cells along the points'
/// longest side.
HalfedgeMesh closing_surface(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                             int resolution, Progress& progress);

/// The grid for such a field: `resolution` cells along the points' longest side, `margin` more
/// around (at least the band's width), and as many as it takes to cover the closing surface
/// too (the far side of a scan reaches beyond the points).
ScalarGrid closing_grid(const std::vector<Vec3>& points, const HalfedgeMesh& closing,
                        int resolution, int margin);

/// Fills the unknown nodes and blends the band's edge, as above. `own_share`, when given,
/// receives per node the weight of the method's own value (1 near the points, 0 where the
/// closing surface decides). Cost: O(nodes log n).
void close_with_surface(ScalarGrid& grid, const HalfedgeMesh& closing,
                        const std::vector<Vec3>& points, double band, Progress& progress,
                        std::vector<float>* own_share = nullptr);

/// The points' signed distance (signed_distance_from_points over distance_band()) on a closing
/// grid, closed as above: the field of iso.* with field=points.
ScalarGrid closed_signed_distance(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                                  int resolution, int margin, Progress& progress);

}  // namespace polylab

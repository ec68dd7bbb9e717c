// B-spline and NURBS curves and tensor-product surfaces (Bærentzen et al. 2012, Guide to
// Computational Geometry Processing, ch. 6; the algorithms of Piegl and Tiller 1997, "The NURBS
// Book"): evaluation by de Boor's algorithm on homogeneous control points, derivatives, knot
// insertion (Boehm 1980) and degree elevation. A Bézier curve is the B-spline with one span and
// clamped knots; de Casteljau evaluates it directly.
#pragma once

#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct SplineCurve {
  int degree = 3;
  /// Non-decreasing, control.size() + degree + 1 of them; the curve lives on
  /// [knots[degree], knots[control.size()]].
  std::vector<double> knots;
  std::vector<Vec3> control;
  /// Empty for a polynomial curve; otherwise one positive weight per control point (NURBS).
  std::vector<double> weights;

  double t_min() const { return knots[size_t(degree)]; }
  double t_max() const { return knots[control.size()]; }
};

/// The basis functions of degree p over `knots` (n control points) that are nonzero at t:
/// N_{first + k}(t) = values[k], k = 0..p.
struct BasisAt {
  size_t first = 0;
  std::vector<double> values;
};
BasisAt basis_at(const std::vector<double>& knots, int degree, size_t n, double t);

/// InputError if the degree is below 1 or not below the number of control points, the knots
/// are too few, too many or decreasing, or a weight is not positive.
void check_curve(const SplineCurve& curve);

/// Clamped knots with uniform spacing on [0, 1] for n control points of degree p (the curve
/// starts at the first control point and ends at the last).
std::vector<double> clamped_uniform_knots(size_t n, int degree);

/// The Bézier curve of the control polygon (degree = points - 1) as a SplineCurve.
SplineCurve bezier_curve(std::vector<Vec3> control);

/// The Bézier curve's point at t in [0, 1] by de Casteljau's algorithm.
Vec3 de_casteljau(const std::vector<Vec3>& control, double t);

/// The point at t (clamped to the curve's range), by de Boor's algorithm.
Vec3 evaluate(const SplineCurve& curve, double t);

/// De Boor's construction of the point at t (clamped), round by round: the degree + 1 control
/// points that act at t, then the points each round of affine combinations makes, one fewer each
/// time, down to the point (for a Bézier curve, de Casteljau's). A NURBS curve's rounds run on
/// the homogeneous points and are given projected.
std::vector<std::vector<Vec3>> de_boor_construction(const SplineCurve& curve, double t);

/// The point and its derivatives up to `order` at t: out[k] is the k-th derivative (the
/// quotient rule for NURBS).
std::vector<Vec3> derivatives(const SplineCurve& curve, double t, int order);

/// The same curve with the knot t inserted once (Boehm's algorithm): one more control point.
SplineCurve insert_knot(const SplineCurve& curve, double t);

/// The same curve one degree higher: split into Bézier segments, each elevated exactly.
SplineCurve elevate_degree(const SplineCurve& curve);

/// Global interpolation through the points (chord-length parameters, averaged knots); the
/// parameters used come back in `parameters` if given. InputError for fewer than degree + 1
/// points or two equal consecutive points.
SplineCurve interpolate_curve(const std::vector<Vec3>& points, int degree,
                              std::vector<double>* parameters = nullptr);

/// The least-squares curve of `n_control` control points through the points (chord-length
/// parameters, clamped uniform knots).
SplineCurve approximate_curve(const std::vector<Vec3>& points, size_t n_control, int degree);

struct SplineSurface {
  int degree_u = 3, degree_v = 3;
  std::vector<double> knots_u, knots_v;
  /// The control net: rows along u, columns along v; control[i * columns + j].
  size_t rows = 0, columns = 0;
  std::vector<Vec3> control;
  /// Empty, or one positive weight per control point.
  std::vector<double> weights;
};

/// InputError as for curves, in each direction, and for a net of the wrong size.
void check_surface(const SplineSurface& surface);

/// The point at (u, v), each clamped to its range.
Vec3 evaluate(const SplineSurface& surface, double u, double v);

/// The unit normal S_u x S_v at (u, v); where a collapsed row or column of the net makes the
/// derivatives parallel, its limit from just inside the domain (zero if there is none).
Vec3 surface_normal(const SplineSurface& surface, double u, double v);

/// Interpolation of a (rows x columns) grid of points, row-major: curves through the rows, then
/// through the columns of their control points, with the parameters averaged over the grid.
SplineSurface interpolate_surface(const std::vector<Vec3>& grid, size_t rows, size_t columns,
                                  int degree_u, int degree_v);

}  // namespace polylab

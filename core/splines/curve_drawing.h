// What the web app's curve editor draws: a control polygon in the plane made into its Bézier,
// B-spline or NURBS curve, sampled, with de Casteljau's or de Boor's construction of the point
// at one parameter. Requests and drawings cross the wasm boundary as JSON (CurveRequest and
// CurveDrawing in core/ops/boundary_schema.cpp).
#pragma once

#include <string>
#include <vector>

#include "core/splines/bspline.h"

namespace polylab {

struct CurveRequest {
  std::string kind = "bspline";  // bezier, bspline (clamped uniform knots) or nurbs
  int degree = 3;                // B-spline and NURBS; a Bézier curve's is points - 1
  std::vector<Vec3> points;
  std::vector<double> weights;  // NURBS: one positive weight per point
  double t = 0.5;               // in [0, 1], across the curve's parameter range
  int samples = 256;
};

struct CurveDrawing {
  std::vector<Vec3> curve;                      // samples + 1 points
  std::vector<std::vector<Vec3>> construction;  // de Boor's rounds at t
  std::vector<double> knots;
  double parameter = 0;  // t in the curve's own range
  int degree = 0;
};

/// InputError, saying what to change, for too few points for the degree or bad weights.
CurveDrawing draw_curve(const CurveRequest& request);

/// draw_curve from and to JSON, for the bindings.
std::string curve_drawing_json(const std::string& request);

}  // namespace polylab

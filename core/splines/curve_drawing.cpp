#include "core/splines/curve_drawing.h"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace polylab {

CurveDrawing draw_curve(const CurveRequest& r) {
  const size_t n = r.points.size();
  if (r.kind != "bezier" && r.kind != "bspline" && r.kind != "nurbs")
    throw InputError("a curve is bezier, bspline or nurbs, not '" + r.kind + "'");
  if (n < 2) throw InputError("a curve needs at least 2 control points: click to add some");
  SplineCurve c;
  if (r.kind == "bezier") {
    c = bezier_curve(r.points);
  } else {
    if (r.degree < 1) throw InputError("the degree must be at least 1");
    if (n <= size_t(r.degree))
      throw InputError("a curve of degree " + std::to_string(r.degree) + " needs at least " +
                       std::to_string(r.degree + 1) + " control points: add " +
                       std::to_string(size_t(r.degree) + 1 - n) + " or lower the degree");
    c.degree = r.degree;
    c.control = r.points;
    c.knots = clamped_uniform_knots(n, r.degree);
    if (r.kind == "nurbs") {
      if (r.weights.size() != n)
        throw InputError("a NURBS curve needs one weight per control point");
      c.weights = r.weights;
    }
  }
  check_curve(c);  // weights must be positive
  CurveDrawing d;
  const int samples = std::clamp(r.samples, 2, 4096);
  for (int i = 0; i <= samples; ++i)
    d.curve.push_back(evaluate(c, c.t_min() + (c.t_max() - c.t_min()) * i / samples));
  d.parameter = c.t_min() + (c.t_max() - c.t_min()) * std::clamp(r.t, 0.0, 1.0);
  d.construction = de_boor_construction(c, d.parameter);
  d.knots = c.knots;
  d.degree = c.degree;
  return d;
}

namespace {

nlohmann::ordered_json xy(const Vec3& p) {
  return nlohmann::ordered_json::array({p.x(), p.y()});
}

}  // namespace

std::string curve_drawing_json(const std::string& text) {
  CurveRequest r;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    r.kind = j.at("kind").get<std::string>();
    r.degree = j.at("degree").get<int>();
    for (const auto& p : j.at("points"))
      r.points.emplace_back(p.at(0).get<double>(), p.at(1).get<double>(), 0.0);
    r.weights = j.at("weights").get<std::vector<double>>();
    r.t = j.at("t").get<double>();
    r.samples = j.at("samples").get<int>();
  } catch (const nlohmann::json::exception&) {
    throw InputError("a curve request is {kind, degree, points: [[x, y]...], weights, t, samples}");
  }
  const CurveDrawing d = draw_curve(r);
  nlohmann::ordered_json out;
  out["curve"] = nlohmann::json::array();
  for (const Vec3& p : d.curve) out["curve"].push_back(xy(p));
  out["construction"] = nlohmann::json::array();
  for (const auto& round : d.construction) {
    nlohmann::ordered_json pts = nlohmann::ordered_json::array();
    for (const Vec3& p : round) pts.push_back(xy(p));
    out["construction"].push_back(pts);
  }
  out["knots"] = d.knots;
  out["parameter"] = d.parameter;
  out["degree"] = d.degree;
  return out.dump();
}

}  // namespace polylab

#include "core/delaunay/planar_drawing.h"

#include <nlohmann/json.hpp>

#include "core/delaunay/triangulation_2d.h"
#include "core/delaunay/voronoi.h"
#include "core/hull/convex_hull_2d.h"

namespace polylab {

namespace {

// The hull of some of the points, by their indices.
std::vector<uint32_t> hull_of(const std::vector<Vec2>& p, const std::vector<uint32_t>& subset) {
  std::vector<Vec2> q;
  for (uint32_t i : subset) q.push_back(p[i]);
  std::vector<uint32_t> hull = convex_hull_2d(q);
  for (uint32_t& i : hull) i = subset[i];
  return hull;
}

void add_cells(const std::vector<Vec2>& p, const Delaunay2d& d, Vec2 lo, Vec2 hi,
               PlanarDrawing& out) {
  for (const Vec2& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const VoronoiCells v = voronoi_cells(p, d, lo, hi);
  for (size_t c = 0; c < v.cells.size(); ++c) {
    std::vector<Vec2> polygon;
    for (uint32_t i : v.cells[c]) polygon.push_back(v.vertices[i]);
    out.cells.push_back(std::move(polygon));
    out.sites.push_back(v.site[c]);
  }
}

PlanarCircle circumcircle(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 centre = circumcentre(a, b, c);
  return {centre, (a - centre).norm()};
}

PlanarDrawing draw_triangulation(const PlanarRequest& r) {
  const std::vector<Vec2>& p = r.points;
  for (size_t i = 0; i < p.size(); ++i)
    if (!p[i].allFinite())
      throw InputError("point " + std::to_string(i) + " has a coordinate that is not a number");
  PlanarDrawing d;
  const LawsonTrace trace = lawson_trace(p, r.step < 0 ? SIZE_MAX : size_t(r.step));
  d.steps = trace.events.size();
  d.step = r.step < 0 ? d.steps : std::min(size_t(r.step), d.steps);
  d.inserted = trace.inserted.size();
  if (d.step < d.steps) {
    d.triangles = trace.triangles;
    d.hull = hull_of(p, trace.inserted);
    const LawsonEvent& e = trace.events[d.step];
    d.event = e;
    const auto& t = e.triangle;
    if (t[0] != kInfiniteVertex && t[1] != kInfiniteVertex && t[2] != kInfiniteVertex)
      d.circle = circumcircle(p[t[0]], p[t[1]], p[t[2]]);
    // Between insertions the triangulation is Delaunay, so its dual is the Voronoi diagram.
    if (e.kind != LawsonEvent::kFlip) add_cells(p, Delaunay2d{d.triangles, 0}, r.lo, r.hi, d);
    return d;
  }
  d.hull = convex_hull_2d(p);
  if (p.size() < 3) {
    d.note = "click to add points: a triangle needs 3";
    return d;
  }
  Progress progress;
  size_t duplicates = 0;
  Delaunay2dParams params;
  params.constraints = r.segments;
  try {
    const Triangulation2d tri = constrained_delaunay(p, params, progress, duplicates);
    d.triangles = tri.inside_triangles();
    d.constraints = tri.kept_edges();
  } catch (const InputError& e) {
    d.note = e.what();
    if (r.segments.empty()) return d;
    params.constraints.clear();  // the points alone still triangulate
    d.triangles = constrained_delaunay(p, params, progress, duplicates).inside_triangles();
  }
  if (r.segments.empty())
    add_cells(p, Delaunay2d{d.triangles, duplicates}, r.lo, r.hi, d);
  else
    add_cells(p, delaunay_2d(p, {}, progress), r.lo, r.hi, d);
  return d;
}

}  // namespace

PlanarDrawing draw_planar(const PlanarRequest& r) {
  PlanarDrawing d = draw_triangulation(r);
  if (r.circles)
    for (const auto& t : d.triangles)
      d.circles.push_back(circumcircle(r.points[t[0]], r.points[t[1]], r.points[t[2]]));
  return d;
}

namespace {

using Json = nlohmann::ordered_json;

Json xy(const Vec2& p) {
  return Json::array({p.x(), p.y()});
}

// Point indices for JSON: the vertex at infinity is -1.
Json indices(const uint32_t* v, size_t n) {
  Json out = Json::array();
  for (size_t i = 0; i < n; ++i) out.push_back(v[i] == kInfiniteVertex ? -1 : int64_t(v[i]));
  return out;
}

const char* kind_name(LawsonEvent::Kind k) {
  switch (k) {
    case LawsonEvent::kInsert:
      return "insert";
    case LawsonEvent::kSplitEdge:
      return "split_edge";
    case LawsonEvent::kFlip:
      return "flip";
    case LawsonEvent::kDuplicate:
      return "duplicate";
  }
  return "";
}

}  // namespace

std::string planar_drawing_json(const std::string& text) {
  PlanarRequest r;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    for (const auto& q : j.at("points"))
      r.points.emplace_back(q.at(0).get<double>(), q.at(1).get<double>());
    for (const auto& s : j.at("segments"))
      r.segments.emplace_back(s.at(0).get<uint32_t>(), s.at(1).get<uint32_t>());
    r.step = j.at("step").get<long>();
    const auto box = j.at("box");
    r.lo = Vec2(box.at(0).get<double>(), box.at(1).get<double>());
    r.hi = Vec2(box.at(2).get<double>(), box.at(3).get<double>());
    r.circles = j.at("circles").get<bool>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(
        "a planar request is {points: [[x, y]...], segments: [[i, j]...], step, box: [x0, y0, x1, "
        "y1]}");
  }
  const PlanarDrawing d = draw_planar(r);
  Json out;
  out["triangles"] = Json::array();
  for (const auto& t : d.triangles) out["triangles"].push_back(indices(t.data(), 3));
  out["constraints"] = Json::array();
  for (const auto& e : d.constraints) out["constraints"].push_back(indices(e.data(), 2));
  out["circles"] = Json::array();
  for (const PlanarCircle& c : d.circles)
    out["circles"].push_back({{"centre", xy(c.centre)}, {"radius", c.radius}});
  out["hull"] = indices(d.hull.data(), d.hull.size());
  out["cells"] = Json::array();
  for (const auto& cell : d.cells) {
    Json polygon = Json::array();
    for (const Vec2& q : cell) polygon.push_back(xy(q));
    out["cells"].push_back(std::move(polygon));
  }
  out["sites"] = indices(d.sites.data(), d.sites.size());
  out["steps"] = d.steps;
  out["step"] = d.step;
  out["inserted"] = d.inserted;
  if (d.event) {
    const LawsonEvent& e = *d.event;
    out["event"] = {{"kind", kind_name(e.kind)},
                    {"point", e.point},
                    {"triangle", indices(e.triangle.data(), 3)},
                    {"edge", indices(e.edge.data(), 2)}};
  }
  if (d.circle) out["circle"] = {{"centre", xy(d.circle->centre)}, {"radius", d.circle->radius}};
  out["note"] = d.note;
  return out.dump();
}

}  // namespace polylab

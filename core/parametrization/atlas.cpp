#include "core/parametrization/atlas.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/geometry/bbox.h"
#include "core/parametrization/chart_geometry.h"
#include "core/parametrization/disc_cut.h"

namespace polylab {

namespace {

struct Box2 {
  Vec2 min = Vec2::Constant(INFINITY), max = Vec2::Constant(-INFINITY);
  void add(const Vec2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  Vec2 size() const { return max - min; }
};

// Charts at their surface scale, packed in rows (tallest first) about as wide as the layout
// is tall, then the layout scaled uniformly into the unit square with a small margin.
void pack_charts(const std::vector<HalfedgeMesh*>& discs, std::vector<std::vector<Vec2>>& uvs) {
  const size_t n = uvs.size();
  std::vector<Box2> boxes(n);
  double box_area = 0;
  for (size_t c = 0; c < n; ++c) {
    double area3d = 0, area_uv = 0;
    for (FaceId f : discs[c]->faces()) {
      const auto v = triangle_vertices(*discs[c], f);
      const Vec3 &p0 = discs[c]->position(v[0]), &p1 = discs[c]->position(v[1]),
                 &p2 = discs[c]->position(v[2]);
      area3d += 0.5 * (p1 - p0).cross(p2 - p0).norm();
      area_uv +=
          0.5 * std::abs(signed_area2(uvs[c][v[0].idx()], uvs[c][v[1].idx()], uvs[c][v[2].idx()]));
    }
    const double s = area_uv > 0 ? std::sqrt(area3d / area_uv) : 1.0;
    for (Vec2& p : uvs[c]) p *= s;
    for (const Vec2& p : uvs[c]) boxes[c].add(p);
    box_area += boxes[c].size().prod();
  }
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return boxes[a].size().y() > boxes[b].size().y(); });
  double widest = 0;
  for (const Box2& b : boxes) widest = std::max(widest, b.size().x());
  const double row_width = std::max(widest, std::sqrt(box_area) * 1.2);
  const double gap = 0.01 * std::max(row_width, 1e-300);
  double x = 0, y = 0, row_height = 0, width = 0;
  for (size_t c : order) {
    const Vec2 size = boxes[c].size();
    if (x > 0 && x + size.x() > row_width) {
      x = 0;
      y += row_height + gap;
      row_height = 0;
    }
    const Vec2 offset = Vec2(x, y) - boxes[c].min;
    for (Vec2& p : uvs[c]) p += offset;
    x += size.x() + gap;
    width = std::max(width, x - gap);
    row_height = std::max(row_height, size.y());
  }
  const double height = y + row_height;
  const double extent = std::max(width, height);
  const double margin = 0.005;
  const double s = extent > 0 ? (1 - 2 * margin) / extent : 1.0;
  for (auto& chart : uvs)
    for (Vec2& p : chart) p = Vec2::Constant(margin) + s * p;
}

bool inside_unit_square(const std::vector<Vec2>& uv) {
  for (const Vec2& p : uv)
    if (!(p.x() >= 0 && p.x() <= 1 && p.y() >= 0 && p.y() <= 1)) return false;
  return true;
}

}  // namespace

AtlasReport parametrize_atlas(HalfedgeMesh& mesh, const ChartFlattener& flatten,
                              Progress& progress) {
  progress.set_range(0.0, 0.1);
  DiscCut cut = cut_to_discs(mesh, progress);
  std::vector<HalfedgeMesh*> discs;
  size_t total_faces = 0;
  for (auto& chart : cut.charts) total_faces += chart.disc.n_faces();
  std::vector<std::vector<Vec2>> uvs(cut.charts.size());
  size_t done = 0;
  for (size_t c = 0; c < cut.charts.size(); ++c) {
    HalfedgeMesh& disc = cut.charts[c].disc;
    discs.push_back(&disc);
    if (disc.n_faces() == 0) continue;
    const double begin = 0.1 + 0.85 * double(done) / double(total_faces);
    done += disc.n_faces();
    progress.set_range(begin, 0.1 + 0.85 * double(done) / double(total_faces));
    uvs[c] = flatten(disc, progress);
  }
  progress.set_range(0.95, 1.0);
  if (!(uvs.size() == 1 && inside_unit_square(uvs[0]))) pack_charts(discs, uvs);

  AtlasReport report;
  report.charts = cut.charts.size();
  report.seam_edges = cut.seam_edges.size();
  size_t used_vertices = 0;
  for (VertexId v : mesh.vertices())
    if (!mesh.is_isolated(v)) ++used_vertices;
  report.per_corner = cut.wedges != used_vertices;
  if (report.per_corner) {
    mesh.remove_vertex_property("v:texcoord");
    auto htex = mesh.halfedge_property<Vec2>("h:texcoord");
    for (HalfedgeId h : mesh.halfedges())
      if (!mesh.is_boundary(h))
        htex[h] = uvs[cut.corner_chart[h.idx()]][cut.corner_vertex[h.idx()]];
  } else {
    mesh.remove_halfedge_property("h:texcoord");
    auto vtex = mesh.vertex_property<Vec2>("v:texcoord");
    for (HalfedgeId h : mesh.halfedges())
      if (!mesh.is_boundary(h))
        vtex[mesh.to_vertex(h)] = uvs[cut.corner_chart[h.idx()]][cut.corner_vertex[h.idx()]];
  }
  progress.step(1.0, "writing UVs");
  return report;
}

std::vector<uint32_t> uv_seam_edges(const HalfedgeMesh& mesh) {
  std::vector<uint32_t> out;
  const auto htex = mesh.get_halfedge_property<Vec2>("h:texcoord");
  if (!htex) return out;
  for (EdgeId e : mesh.edges()) {
    if (mesh.is_deleted(e) || mesh.is_boundary(e)) continue;
    const HalfedgeId h0 = mesh.halfedge(e, 0), h1 = mesh.halfedge(e, 1);
    // At each end the corners of the two faces: h0 and prev(h1) at to_vertex(h0), and so on.
    if (htex[h0] != htex[mesh.prev(h1)] || htex[h1] != htex[mesh.prev(h0)]) {
      out.push_back(mesh.vertex(e, 0).idx());
      out.push_back(mesh.vertex(e, 1).idx());
    }
  }
  return out;
}

}  // namespace polylab

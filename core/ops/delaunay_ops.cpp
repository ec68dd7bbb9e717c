// Registration of delaunay.triangulate (OPERATIONS.md): the Delaunay triangulation of a model's
// vertices projected to a plane, their heights kept (a scanned terrain becomes a surface),
// optionally constrained by the model's boundary loops, which then cut away the outside and
// the holes.
#include <algorithm>
#include <memory>
#include <string>

#include "core/delaunay/alpha_shape.h"
#include "core/delaunay/delaunay_2d.h"
#include "core/delaunay/refine_2d.h"
#include "core/delaunay/voronoi.h"
#include "core/geometry/bbox.h"
#include "core/geometry/best_fit_plane.h"
#include "core/measures/quality.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/ops/registry.h"
#include "core/pointcloud/point_cloud.h"
#include "core/repair/orientation.h"

namespace polylab {

namespace {

// The model's vertices, and the same seen in the chosen plane.
struct Projected {
  std::vector<Vec3> positions;
  std::vector<Vec2> flat;
  std::vector<uint32_t> index;  // by VertexId
  PlaneFrame frame;
};

Projected project(const HalfedgeMesh& mesh, const std::string& plane) {
  Projected p;
  p.index.assign(mesh.vertices_size(), UINT32_MAX);
  for (VertexId v : mesh.vertices()) {
    p.index[v.idx()] = uint32_t(p.positions.size());
    p.positions.push_back(mesh.position(v));
  }
  p.frame = plane == "best_fit" ? best_fit_plane(p.positions) : PlaneFrame();
  p.flat.reserve(p.positions.size());
  for (const Vec3& q : p.positions) p.flat.push_back(p.frame.project(q));
  return p;
}

// The triangles as a mesh on the positions, without the points they leave out, facing the way
// the model did (its faces, or its points' normals), not the way the plane's axes happen to
// turn.
HalfedgeMesh surface(const std::vector<Vec3>& positions,
                     const std::vector<std::array<uint32_t, 3>>& triangles,
                     const HalfedgeMesh& model) {
  PolygonSoup soup;
  soup.positions = positions;
  for (const auto& t : triangles) soup.add_face({t[0], t[1], t[2]});
  HalfedgeMesh mesh = build_mesh(soup, {NonManifoldPolicy::Reject}).mesh;
  for (VertexId v : mesh.vertices())
    if (mesh.is_isolated(v)) mesh.delete_vertex(v);
  mesh.garbage_collection();
  Vec3 side = Vec3::Zero(), faces = Vec3::Zero();
  for (FaceId f : model.faces()) side += face_normal(model, f) * face_area(model, f);
  if (const auto normals = model.get_vertex_property<Vec3>("v:normal"))
    if (model.n_faces() == 0)
      for (VertexId v : model.vertices()) side += normals[v];
  for (FaceId f : mesh.faces()) faces += face_normal(mesh, f) * face_area(mesh, f);
  if (side.dot(faces) < 0) flip_orientation(mesh);
  return mesh;
}

// The model's boundary edges as segments, by projected point.
std::vector<std::pair<uint32_t, uint32_t>> boundary_segments(const HalfedgeMesh& mesh,
                                                             const Projected& in) {
  std::vector<std::pair<uint32_t, uint32_t>> segments;
  for (HalfedgeId h : mesh.halfedges())
    if (mesh.is_boundary(h))
      segments.emplace_back(in.index[mesh.from_vertex(h).idx()], in.index[mesh.to_vertex(h).idx()]);
  return segments;
}

ParamSpec plane_param() {
  return ParamSpec::choice("plane", {"xy", "best_fit"}, "best_fit",
                           "The plane the points are seen in: xy (a terrain), or the one they "
                           "lie closest to");
}

// delaunay.triangulate's trace: every point's insertion, in the order the triangulation
// inserts them, a step with the point drawn (a small cross) and the triangulation of the
// points inserted so far as the model then (the last one, with the constraints, the result).
void trace_insertions(const Projected& in, const Delaunay2dParams& params,
                      const HalfedgeMesh& model, Trace& trace) {
  const std::vector<uint32_t> order = delaunay_2d_order(in.flat);
  const double arm = 0.005 * BoundingBox::of(in.positions).diagonal();
  for (size_t k = 0; k < order.size(); ++k)
    trace.offer([&] {
      TraceStep step;
      const uint32_t point = order[k];
      step.note = "insert point " + std::to_string(point) + " (" + std::to_string(k + 1) + " of " +
                  std::to_string(order.size()) + ")";
      step.values = {{"inserted", k + 1}, {"point", point}};
      const Vec3& at = in.positions[point];
      for (int axis = 0; axis < 3; ++axis)
        step.overlay.add_segment(at - arm * Vec3::Unit(axis), at + arm * Vec3::Unit(axis),
                                 Overlay::kMarked);
      return step;
    });
  struct Input {
    Projected in;
    Delaunay2dParams params;
    std::vector<uint32_t> order;
    HalfedgeMesh model;
  };
  auto input = std::make_shared<const Input>(Input{in, params, order, model});
  trace.replays_any_step = true;
  trace.model_at = [input](size_t index) {
    const size_t count = std::min(index + 1, input->order.size());
    if (count == input->order.size()) {
      Progress quiet;
      const Delaunay2d d = delaunay_2d(input->in.flat, input->params, quiet);
      return surface(input->in.positions, d.triangles, input->model);
    }
    std::vector<Vec2> flat;
    std::vector<Vec3> positions;
    for (size_t k = 0; k < count; ++k) {
      flat.push_back(input->in.flat[input->order[k]]);
      positions.push_back(input->in.positions[input->order[k]]);
    }
    try {
      Progress quiet;
      const Delaunay2d d = delaunay_2d(flat, {}, quiet);
      return surface(positions, d.triangles, input->model);
    } catch (const InputError&) {  // fewer than three points off a line: only the points
      HalfedgeMesh points;
      for (const Vec3& q : positions) points.new_vertex(q);
      return points;
    }
  };
}

}  // namespace

void register_delaunay_operations(Registry& r) {
  r.add({"delaunay.triangulate",
         "Delaunay triangulation of the vertices seen in a plane, heights kept (terrains), "
         "optionally inside the boundary loops",
         "Randomized incremental Delaunay with a visibility walk on exact predicates; "
         "constrained Delaunay (Chew 1989) by cavity retriangulation (Anglada 1997); "
         "Bærentzen et al. 2012, ch. 14",
         Effect::Rebuilds,
         InputKind::Any,
         {plane_param(),
          ParamSpec::boolean("constrain_boundary", false,
                             "Keep the model's boundary edges and triangulate only inside them "
                             "(holes stay holes)"),
          ParamSpec::boolean("trace", false,
                             "Record the insertions, to show the triangulation after any of "
                             "them")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const Projected in = project(m.mesh, p.text("plane"));
           Delaunay2dParams params;
           if (p.boolean("constrain_boundary")) {
             params.constraints = boundary_segments(m.mesh, in);
             if (params.constraints.empty())
               throw InputError(
                   "the model has no boundary to constrain the triangulation with; run it "
                   "with constrain_boundary false");
             params.inside_only = true;
           }
           if (ctx.trace.enabled) trace_insertions(in, params, m.mesh, ctx.trace);
           const Delaunay2d d = delaunay_2d(in.flat, params, ctx.progress);
           m.mesh = surface(in.positions, d.triangles, m.mesh);
           ctx.figures["triangles"] = d.triangles.size();
           ctx.figures["duplicates"] = d.duplicates;
           ctx.figures["constraints"] = params.constraints.size();
         }});

  r.add({"delaunay.refine",
         "Delaunay refinement of the vertices seen in a plane, inside the model's boundary (or "
         "the points' hull), to a smallest angle and a largest area",
         "Ruppert 1995 with concentric shells; Shewchuk 2002, Delaunay refinement algorithms; "
         "Bærentzen et al. 2012, ch. 14",
         Effect::Rebuilds,
         InputKind::Any,
         {plane_param(),
          ParamSpec::number("min_angle", 20, 0, 34,
                            "The smallest angle wanted, in degrees (proved to end up to 20.7, "
                            "in practice up to about 33)"),
          ParamSpec::number("max_area_ratio", 0, 0, 1,
                            "The largest triangle area as a fraction of the area meshed; 0 for "
                            "no limit")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const Projected in = project(m.mesh, p.text("plane"));
           Delaunay2dParams params;
           params.constraints = boundary_segments(m.mesh, in);
           params.inside_only = !params.constraints.empty();
           Refine2dParams refine;
           refine.min_angle = p.number("min_angle");
           refine.max_area_fraction = p.number("max_area_ratio");
           const Refined2d r = delaunay_refine_2d(in.flat, params, refine, ctx.progress);
           // New points take their height (and place off the plane) from the surface before.
           std::vector<Vec3> positions = in.positions;
           for (const SteinerPoint& s : r.new_points) {
             Vec3 q = Vec3::Zero();
             for (int k = 0; k < 3; ++k) q += s.weights[k] * in.positions[s.corners[k]];
             positions.push_back(q);
           }
           m.mesh = surface(positions, r.triangulation.triangles, m.mesh);
           // The smallest angle as meshed, in the plane.
           std::vector<Vec3> flat;
           for (const Vec2& q : in.flat) flat.emplace_back(q.x(), q.y(), 0);
           for (const SteinerPoint& s : r.new_points)
             flat.emplace_back(s.position.x(), s.position.y(), 0);
           double smallest = 180;
           for (const auto& t : r.triangulation.triangles)
             smallest = std::min(smallest, triangle_min_angle(flat[t[0]], flat[t[1]], flat[t[2]]));
           ctx.figures["min_angle"] = smallest;
           ctx.figures["triangles"] = r.triangulation.triangles.size();
           ctx.figures["new_points"] = r.new_points.size();
           ctx.figures["below_min_angle"] = r.small_input_angle_triangles;
           if (r.capped)
             ctx.figures["note"] = "stopped at " + std::to_string(refine.max_new_points) +
                                   " new points: raise max_area_ratio or lower min_angle";
           else if (r.small_input_angle_triangles > 0)
             ctx.figures["note"] = std::to_string(r.small_input_angle_triangles) +
                                   " triangles stay below the angle, in input angles smaller "
                                   "than it";
         }});

  r.add({"delaunay.voronoi",
         "Voronoi cells of the vertices seen in a plane, as polygons clipped to their box",
         "The dual of the Delaunay triangulation (Bærentzen et al. 2012, ch. 14; Aurenhammer "
         "1991)",
         Effect::Rebuilds,
         InputKind::Any,
         {plane_param()},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const Projected in = project(m.mesh, p.text("plane"));
           const Delaunay2d d = delaunay_2d(in.flat, {}, ctx.progress);
           // The points' box with a margin, so the hull sites' cells have some room.
           Vec2 lo = in.flat[0], hi = in.flat[0];
           for (const Vec2& q : in.flat) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
           const double margin = 0.05 * (hi - lo).norm();
           lo -= Vec2(margin, margin), hi += Vec2(margin, margin);
           const VoronoiCells cells = voronoi_cells(in.flat, d, lo, hi);
           PolygonSoup soup;
           for (const Vec2& q : cells.vertices) soup.positions.push_back(in.frame.lift(q));
           for (const auto& cell : cells.cells) soup.add_face(cell.begin(), cell.end());
           m.mesh = build_mesh(soup, {NonManifoldPolicy::Reject}).mesh;
           ctx.figures["cells"] = cells.cells.size();
           ctx.figures["vertices"] = m.mesh.n_vertices();
         }});

  r.add({"recon.alpha_shape",
         "Alpha shape of the vertices: the surface an empty ball of radius alpha can touch, from "
         "the 3D Delaunay tetrahedralization",
         "Edelsbrunner and Mücke 1994; Bowyer–Watson on exact in-sphere tests",
         Effect::Rebuilds,
         InputKind::Any,
         {ParamSpec::number("alpha_ratio", 0, 0, 10,
                            "The ball's radius as a fraction of the bounding-box diagonal: "
                            "above the points' spacing, below the gaps to keep; 0 picks "
                            "6 times the mean spacing")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           std::vector<Vec3> points;
           for (VertexId v : m.mesh.vertices()) points.push_back(m.mesh.position(v));
           const double diagonal = BoundingBox::of(points).diagonal();
           const double alpha = p.number("alpha_ratio") > 0 ? p.number("alpha_ratio") * diagonal
                                                            : 6 * mean_point_spacing(points);
           const AlphaShape shape = alpha_shape(points, alpha, ctx.progress);
           if (shape.triangles.empty())
             throw InputError(
                 "the alpha shape is empty: alpha is below the points' spacing; raise "
                 "alpha_ratio");
           PolygonSoup soup;
           soup.positions = points;
           for (const auto& t : shape.triangles) soup.add_face({t[0], t[1], t[2]});
           BuildResult built = build_mesh(soup, {NonManifoldPolicy::Split});
           HalfedgeMesh mesh = std::move(built.mesh);
           for (VertexId v : mesh.vertices())
             if (mesh.is_isolated(v)) mesh.delete_vertex(v);
           mesh.garbage_collection();
           m.mesh = std::move(mesh);
           ctx.figures["faces"] = m.mesh.n_faces();
           ctx.figures["vertices"] = m.mesh.n_vertices();
           ctx.figures["alpha_ratio"] = alpha / diagonal;
           ctx.figures["tetrahedra"] = shape.tetrahedra;
           ctx.figures["solid_tetrahedra"] = shape.solid_tetrahedra;
           ctx.figures["manifold"] = built.report.manifold();
           if (!built.report.manifold())
             ctx.figures["note"] = std::to_string(built.report.non_manifold_edges +
                                                  built.report.non_manifold_vertices) +
                                   " non-manifold edges and vertices were cut apart";
         }});
}

}  // namespace polylab

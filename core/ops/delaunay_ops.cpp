// Registration of delaunay.triangulate (OPERATIONS.md): the Delaunay triangulation of a model's
// vertices projected to a plane, their heights kept (a scanned terrain becomes a surface),
// optionally constrained by the model's boundary loops, which then cut away the outside and
// the holes.
#include <string>

#include "core/delaunay/delaunay_2d.h"
#include "core/delaunay/voronoi.h"
#include "core/geometry/best_fit_plane.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/ops/registry.h"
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

ParamSpec plane_param() {
  return ParamSpec::choice("plane", {"xy", "best_fit"}, "best_fit",
                           "The plane the points are seen in: xy (a terrain), or the one they "
                           "lie closest to");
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
                             "(holes stay holes)")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const Projected in = project(m.mesh, p.text("plane"));
           const std::vector<uint32_t>& index = in.index;
           Delaunay2dParams params;
           if (p.boolean("constrain_boundary")) {
             for (HalfedgeId h : m.mesh.halfedges())
               if (m.mesh.is_boundary(h))
                 params.constraints.emplace_back(index[m.mesh.from_vertex(h).idx()],
                                                 index[m.mesh.to_vertex(h).idx()]);
             if (params.constraints.empty())
               throw InputError(
                   "the model has no boundary to constrain the triangulation with; run it "
                   "with constrain_boundary false");
             params.inside_only = true;
           }
           const Delaunay2d d = delaunay_2d(in.flat, params, ctx.progress);
           PolygonSoup soup;
           soup.positions = in.positions;
           for (const auto& t : d.triangles) soup.add_face({t[0], t[1], t[2]});
           HalfedgeMesh mesh = build_mesh(soup, {NonManifoldPolicy::Reject}).mesh;
           for (VertexId v : mesh.vertices())
             if (mesh.is_isolated(v)) mesh.delete_vertex(v);
           mesh.garbage_collection();
           // Facing the way the model did (its faces, or its points' normals), not the way the
           // plane's axes happen to turn.
           Vec3 side = Vec3::Zero(), faces = Vec3::Zero();
           for (FaceId f : m.mesh.faces()) side += face_normal(m.mesh, f) * face_area(m.mesh, f);
           if (const auto normals = m.mesh.get_vertex_property<Vec3>("v:normal"))
             if (m.mesh.n_faces() == 0)
               for (VertexId v : m.mesh.vertices()) side += normals[v];
           for (FaceId f : mesh.faces()) faces += face_normal(mesh, f) * face_area(mesh, f);
           if (side.dot(faces) < 0) flip_orientation(mesh);
           m.mesh = std::move(mesh);
           ctx.figures["triangles"] = d.triangles.size();
           ctx.figures["duplicates"] = d.duplicates;
           ctx.figures["constraints"] = params.constraints.size();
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
}

}  // namespace polylab

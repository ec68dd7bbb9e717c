// Registration of delaunay.triangulate (OPERATIONS.md): the Delaunay triangulation of a model's
// vertices projected to a plane, their heights kept (a scanned terrain becomes a surface),
// optionally constrained by the model's boundary loops, which then cut away the outside and
// the holes.
#include <string>

#include "core/delaunay/delaunay_2d.h"
#include "core/geometry/best_fit_plane.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/ops/registry.h"
#include "core/repair/orientation.h"

namespace polylab {

void register_delaunay_operations(Registry& r) {
  r.add({"delaunay.triangulate",
         "Delaunay triangulation of the vertices seen in a plane, heights kept (terrains), "
         "optionally inside the boundary loops",
         "Randomized incremental Delaunay with a visibility walk on exact predicates; "
         "constrained Delaunay (Chew 1989) by cavity retriangulation (Anglada 1997); "
         "Bærentzen et al. 2012, ch. 14",
         Effect::Rebuilds,
         InputKind::Any,
         {ParamSpec::choice("plane", {"xy", "best_fit"}, "best_fit",
                            "The plane the points are seen in: xy (a terrain), or the one they "
                            "lie closest to"),
          ParamSpec::boolean("constrain_boundary", false,
                             "Keep the model's boundary edges and triangulate only inside them "
                             "(holes stay holes)")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           std::vector<Vec3> positions;
           std::vector<uint32_t> index(m.mesh.vertices_size(), UINT32_MAX);
           for (VertexId v : m.mesh.vertices()) {
             index[v.idx()] = uint32_t(positions.size());
             positions.push_back(m.mesh.position(v));
           }
           const PlaneFrame frame =
               p.text("plane") == "best_fit" ? best_fit_plane(positions) : PlaneFrame();
           std::vector<Vec2> flat;
           flat.reserve(positions.size());
           for (const Vec3& q : positions) flat.push_back(frame.project(q));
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
           const Delaunay2d d = delaunay_2d(flat, params, ctx.progress);
           PolygonSoup soup;
           soup.positions = positions;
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
}

}  // namespace polylab

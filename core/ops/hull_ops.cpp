// Registration of hull.convex (OPERATIONS.md): the convex hull of a model's vertices, in space
// or in a plane.
#include <cmath>
#include <string>

#include "core/geometry/best_fit_plane.h"
#include "core/hull/convex_hull_2d.h"
#include "core/hull/convex_hull_3d.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/ops/registry.h"

namespace polylab {

namespace {

// The polygon of the hull of the points projected to the plane, as one face in that plane.
void flat_hull(Model& m, const std::vector<Vec3>& points, const PlaneFrame& frame, OpContext& ctx) {
  std::vector<Vec2> flat;
  flat.reserve(points.size());
  for (const Vec3& p : points) flat.push_back(frame.project(p));
  const std::vector<uint32_t> corners = convex_hull_2d(flat);
  if (corners.size() < 3)
    throw InputError(corners.size() == 2 ? "the points are collinear: their hull is a segment"
                                         : "the points are all one point: there is no hull");
  PolygonSoup soup;
  double area = 0, perimeter = 0;
  for (size_t k = 0; k < corners.size(); ++k) {
    const Vec2 &a = flat[corners[k]], &b = flat[corners[(k + 1) % corners.size()]];
    area += (a.x() * b.y() - b.x() * a.y()) / 2;
    perimeter += (b - a).norm();
    soup.positions.push_back(frame.lift(a));
  }
  std::vector<uint32_t> face(corners.size());
  for (uint32_t k = 0; k < face.size(); ++k) face[k] = k;
  soup.add_face(face.begin(), face.end());
  m.mesh = build_mesh(soup, {NonManifoldPolicy::Reject}).mesh;
  ctx.figures["hull_vertices"] = corners.size();
  ctx.figures["faces"] = 1;
  ctx.figures["area"] = area;
  ctx.figures["perimeter"] = perimeter;
  ctx.figures["volume"] = 0.0;
}

}  // namespace

void register_hull_operations(Registry& r) {
  r.add({"hull.convex",
         "Convex hull of the vertices: a closed triangle mesh, or in 2D a polygon in a plane",
         "Quickhull (Barber, Dobkin and Huhdanpaa 1996) and Andrew's monotone chain (1979) on "
         "exact orientation predicates (Shewchuk 1997); Bærentzen et al. 2012, ch. 13",
         Effect::Rebuilds,
         InputKind::Any,
         {ParamSpec::choice("dimension", {"3", "2"}, "3",
                            "3: the solid hull; 2: the hull of the points projected to a plane"),
          ParamSpec::choice("plane", {"xy", "best_fit"}, "best_fit",
                            "For 2D: the xy plane, or the plane the points lie closest to")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           std::vector<Vec3> points;
           for (VertexId v : m.mesh.vertices()) {
             const Vec3& q = m.mesh.position(v);
             if (!q.allFinite())
               throw InputError("vertex " + std::to_string(v.idx()) +
                                " has a coordinate that is not a number");
             points.push_back(q);
           }
           const bool solid = p.text("dimension") == "3";
           if (points.size() < (solid ? 4u : 3u))
             throw InputError(std::string("a hull in ") +
                              (solid ? "3D needs at least 4" : "2D needs at least 3") +
                              " points; this model has " + std::to_string(points.size()));
           if (!solid) {
             const PlaneFrame frame =
                 p.text("plane") == "best_fit" ? best_fit_plane(points) : PlaneFrame();
             flat_hull(m, points, frame, ctx);
             return;
           }
           const ConvexHull3d hull = convex_hull_3d(points, ctx.progress);
           if (hull.flat) {
             // All in one plane: the hull is the flat polygon there.
             flat_hull(m, points, best_fit_plane(points), ctx);
             ctx.figures["note"] = "the points are coplanar: the hull is a flat polygon";
             return;
           }
           PolygonSoup soup;
           std::vector<uint32_t> index(points.size(), UINT32_MAX);
           for (const auto& t : hull.triangles) {
             std::array<uint32_t, 3> corners;
             for (int k = 0; k < 3; ++k) {
               if (index[t[k]] == UINT32_MAX) {
                 index[t[k]] = uint32_t(soup.positions.size());
                 soup.positions.push_back(points[t[k]]);
               }
               corners[k] = index[t[k]];
             }
             soup.add_face({corners[0], corners[1], corners[2]});
           }
           m.mesh = build_mesh(soup, {NonManifoldPolicy::Reject}).mesh;
           ctx.figures["hull_vertices"] = m.mesh.n_vertices();
           ctx.figures["faces"] = m.mesh.n_faces();
           ctx.figures["area"] = surface_area(m.mesh);
           ctx.figures["volume"] = enclosed_volume(m.mesh);
         }});
}

}  // namespace polylab

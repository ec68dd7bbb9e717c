// Registration of spline.* (OPERATIONS.md): a quad-grid mesh taken as a control net and
// tessellated into its Bézier, B-spline or NURBS surface, and the least-squares B-spline
// surface of a disc mesh through its parametrization.
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/memory_budget.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/ops/op_support.h"
#include "core/ops/registry.h"
#include "core/parametrization/lscm.h"
#include "core/splines/bspline.h"
#include "core/splines/control_net.h"

namespace polylab {

namespace {

// Knots for n control points of degree p: clamped uniform, Bézier patches (interior knots of
// multiplicity p), or periodic (uniform, the net's first p rows repeated after its last).
std::vector<double> knots_for(const std::string& kind, size_t n, int p, bool closed,
                              const char* direction) {
  if (closed) {
    std::vector<double> k;
    for (size_t i = 0; i < n + size_t(p) + size_t(p) + 1; ++i) k.push_back(double(i));
    return k;
  }
  if (kind == "bezier") {
    if ((n - 1) % size_t(p) != 0)
      throw InputError("a Bézier net of degree " + std::to_string(p) + " in " + direction +
                       " needs " + std::to_string(p) + "k + 1 rows of points; this one has " +
                       std::to_string(n));
    std::vector<double> k(size_t(p) + 1, 0.0);
    const size_t patches = (n - 1) / size_t(p);
    for (size_t s = 1; s < patches; ++s)
      for (int m = 0; m < p; ++m) k.push_back(double(s) / double(patches));
    for (int m = 0; m <= p; ++m) k.push_back(1.0);
    return k;
  }
  return clamped_uniform_knots(n, p);
}

// The surface sampled at (samples + 1)^2 parameters, as triangles added to `soup`; a closed
// direction wraps around instead of repeating its first row.
void tessellate(PolygonSoup& soup, const SplineSurface& s, int samples, bool closed_u,
                bool closed_v, Progress& progress, double from, double to) {
  const double u0 = s.knots_u[size_t(s.degree_u)], u1 = s.knots_u[s.rows];
  const double v0 = s.knots_v[size_t(s.degree_v)], v1 = s.knots_v[s.columns];
  const size_t k = size_t(samples);
  const size_t nu = closed_u ? k : k + 1, nv = closed_v ? k : k + 1;
  const uint32_t base = uint32_t(soup.positions.size());
  for (size_t a = 0; a < nu; ++a) {
    progress.step(from + (to - from) * double(a) / double(nu), "evaluating the surface");
    for (size_t b = 0; b < nv; ++b) {
      const double u = u0 + (u1 - u0) * double(a) / double(k);
      const double v = v0 + (v1 - v0) * double(b) / double(k);
      soup.positions.push_back(evaluate(s, u, v));
      // The net's quads turn from +v to +u (control_grids), so its side is S_v x S_u.
      soup.normals.push_back(-surface_normal(s, u, v));
    }
  }
  // Rows run along u and columns along v as in the net: (a, b), (a, b+1), (a+1, b+1) keeps the
  // net's orientation.
  auto id = [&](size_t a, size_t b) { return base + uint32_t((a % nu) * nv + b % nv); };
  for (size_t a = 0; a < k; ++a)
    for (size_t b = 0; b < k; ++b) {
      soup.add_face({id(a, b), id(a, b + 1), id(a + 1, b + 1)});
      soup.add_face({id(a, b), id(a + 1, b + 1), id(a + 1, b)});
    }
}

// The spline of one sheet of the net, checked.
SplineSurface surface_of_grid(const HalfedgeMesh& net, const ControlGrid& grid,
                              const ParamValues& p) {
  const std::string kind = p.text("kind");
  SplineSurface s;
  s.degree_u = int(p.integer("degree_u"));
  s.degree_v = int(p.integer("degree_v"));
  const bool cu = p.boolean("closed_u"), cv = p.boolean("closed_v");
  if (grid.rows <= size_t(s.degree_u) || grid.columns <= size_t(s.degree_v))
    throw InputError("a surface of degree " + std::to_string(s.degree_u) + " x " +
                     std::to_string(s.degree_v) + " needs a net of at least " +
                     std::to_string(s.degree_u + 1) + " x " + std::to_string(s.degree_v + 1) +
                     " points; this one is " + std::to_string(grid.rows) + " x " +
                     std::to_string(grid.columns));
  const auto weight = net.get_vertex_property<double>("v:weight");
  // A closed direction repeats its first `degree` rows (or columns) after the last.
  s.rows = grid.rows + (cu ? size_t(s.degree_u) : 0);
  s.columns = grid.columns + (cv ? size_t(s.degree_v) : 0);
  for (size_t i = 0; i < s.rows; ++i)
    for (size_t j = 0; j < s.columns; ++j) {
      const VertexId v = grid.vertices[(i % grid.rows) * grid.columns + j % grid.columns];
      s.control.push_back(net.position(v));
      if (kind == "nurbs") s.weights.push_back(weight[v]);
    }
  s.knots_u = knots_for(kind, grid.rows, s.degree_u, cu, "u");
  s.knots_v = knots_for(kind, grid.columns, s.degree_v, cv, "v");
  check_surface(s);
  return s;
}

}  // namespace

void register_spline_operations(Registry& r) {
  r.add(
      {"spline.surface",
       "Tessellate a quad-grid control net as a Bézier, B-spline or NURBS surface",
       "Tensor-product splines by de Boor's algorithm (Bærentzen et al. 2012, Guide to "
       "Computational Geometry Processing, ch. 6; Piegl and Tiller 1997, The NURBS Book)",
       Effect::Rebuilds,
       InputKind::Mesh,
       {ParamSpec::choice("kind", {"bspline", "bezier", "nurbs"}, "bspline",
                          "bspline: clamped uniform knots; bezier: patches of degree+1 points "
                          "sharing their borders; nurbs: weights from the vertex field 'weight'"),
        ParamSpec::integer("degree_u", 3, 1, 7, "Degree along the net's rows"),
        ParamSpec::integer("degree_v", 3, 1, 7, "Degree along the net's columns"),
        ParamSpec::integer("samples", 64, 2, 1024, "Points per side of the tessellation", "points"),
        ParamSpec::boolean("closed_u", false,
                           "Close the surface in u (the first row follows the last)"),
        ParamSpec::boolean("closed_v", false,
                           "Close the surface in v (the first column follows the last)")},
       [](Model& m, const ParamValues& p, OpContext& ctx) {
         const std::string kind = p.text("kind");
         const bool cu = p.boolean("closed_u"), cv = p.boolean("closed_v");
         if (kind == "bezier" && (cu || cv))
           throw InputError("a Bézier net cannot be closed: use kind bspline");
         if (kind == "nurbs" && !m.mesh.get_vertex_property<double>("v:weight"))
           throw InputError("a NURBS net needs its weights as the vertex field 'weight'");
         // Each sheet of the net is a surface of its own (the teapot's 32 patches).
         const std::vector<ControlGrid> grids = control_grids(m.mesh);
         const double samples = double(p.integer("samples"));
         const double faces = 2 * double(grids.size()) * (samples - 1) * (samples - 1);
         check_memory("spline.surface", mesh_bytes(faces),
                      std::to_string(grids.size()) + (grids.size() == 1 ? " sheet" : " sheets") +
                          " of " + std::to_string(int64_t(samples)) + " x " +
                          std::to_string(int64_t(samples)) + " points",
                      "use fewer samples");
         std::vector<SplineSurface> surfaces;
         for (const ControlGrid& grid : grids) surfaces.push_back(surface_of_grid(m.mesh, grid, p));
         PolygonSoup soup;
         size_t control_points = 0;
         for (size_t i = 0; i < surfaces.size(); ++i) {
           const double share = 1.0 / double(surfaces.size());
           tessellate(soup, surfaces[i], int(p.integer("samples")), cu, cv, ctx.progress,
                      double(i) * share, double(i + 1) * share);
           control_points += surfaces[i].control.size();
         }
         m.mesh = build_mesh(soup, {NonManifoldPolicy::Reject}).mesh;
         ctx.figures["patches"] = surfaces.size();
         ctx.figures["control_points"] = control_points;
         ctx.figures["vertices"] = m.mesh.n_vertices();
         ctx.figures["faces"] = m.mesh.n_faces();
       }});

  r.add({"spline.fit",
         "Least-squares B-spline surface fitted to a disc mesh through its parametrization",
         "Least-squares tensor-product B-spline fitting with a smoothness term (Piegl and Tiller "
         "1997, The NURBS Book, sec. 9.4; Bærentzen et al. 2012, ch. 6)",
         Effect::Reshapes,
         InputKind::Mesh,
         {ParamSpec::integer("control_u", 8, 2, 200, "Control points along u"),
          ParamSpec::integer("control_v", 8, 2, 200, "Control points along v"),
          ParamSpec::integer("degree", 3, 1, 5, "Degree in both directions")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const int degree = int(p.integer("degree"));
           const size_t cu = size_t(p.integer("control_u")), cv = size_t(p.integer("control_v"));
           if (cu <= size_t(degree) || cv <= size_t(degree))
             throw InputError("degree " + std::to_string(degree) + " needs at least " +
                              std::to_string(degree + 1) + " control points each way");
           // The parametrization: the model's UVs per vertex (a param.* step), else LSCM.
           std::vector<Vec2> uv(m.mesh.vertices_size(), Vec2::Zero());
           if (const auto t = m.mesh.get_vertex_property<Vec2>("v:texcoord")) {
             uv = t.vector();
             ctx.figures["parametrization"] = "the model's UVs";
           } else if (const auto h = m.mesh.get_halfedge_property<Vec2>("h:texcoord")) {
             for (HalfedgeId g : m.mesh.halfedges())
               if (!m.mesh.is_boundary(g)) uv[m.mesh.to_vertex(g).idx()] = h[g];
             ctx.figures["parametrization"] = "the model's UVs";
           } else {
             if (!m.mesh.is_triangle_mesh())
               throw InputError(
                   "spline.fit parametrizes by LSCM, which needs triangles: run "
                   "mesh.triangulate or a param.* first");
             uv = flatten_lscm(m.mesh, ctx.progress);
             ctx.figures["parametrization"] = "LSCM";
           }
           Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
           for (VertexId v : m.mesh.vertices())
             lo = lo.cwiseMin(uv[v.idx()]), hi = hi.cwiseMax(uv[v.idx()]);
           const Vec2 size = (hi - lo).cwiseMax(Vec2(1e-300, 1e-300));
           SplineSurface s;
           s.degree_u = s.degree_v = degree;
           s.rows = cu;
           s.columns = cv;
           s.knots_u = clamped_uniform_knots(cu, degree);
           s.knots_v = clamped_uniform_knots(cv, degree);
           // Least squares N P = Q plus a small membrane term on the net, so control points no
           // vertex reaches stay between their neighbours.
           const size_t nc = cu * cv;
           std::vector<Eigen::Triplet<double>> entries;
           Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(long(nc), 3);
           std::vector<VertexId> live;
           for (VertexId v : m.mesh.vertices())
             if (!m.mesh.is_isolated(v)) live.push_back(v);
           // Each vertex adds its row of the basis matrix N to the normal equations N^T N, N^T Q.
           std::vector<std::pair<size_t, double>> row;
           for (VertexId v : live) {
             const Vec2 t = (uv[v.idx()] - lo).cwiseQuotient(size);
             const BasisAt bu = basis_at(s.knots_u, degree, cu, t.x());
             const BasisAt bv = basis_at(s.knots_v, degree, cv, t.y());
             row.clear();
             for (size_t a = 0; a < bu.values.size(); ++a)
               for (size_t b = 0; b < bv.values.size(); ++b)
                 if (bu.values[a] * bv.values[b] != 0)
                   row.emplace_back((bu.first + a) * cv + bv.first + b,
                                    bu.values[a] * bv.values[b]);
             for (const auto& [a, wa] : row) {
               rhs.row(long(a)) += wa * m.mesh.position(v).transpose();
               for (const auto& [b, wb] : row) entries.emplace_back(int(a), int(b), wa * wb);
             }
           }
           const double lambda = 1e-6 * double(live.size()) / double(nc);
           for (size_t i = 0; i < cu; ++i)
             for (size_t j = 0; j < cv; ++j) {
               const int a = int(i * cv + j);
               const int nbrs[4][2] = {{int(i) - 1, int(j)},
                                       {int(i) + 1, int(j)},
                                       {int(i), int(j) - 1},
                                       {int(i), int(j) + 1}};
               for (const auto& n : nbrs) {
                 if (n[0] < 0 || n[1] < 0 || n[0] >= int(cu) || n[1] >= int(cv)) continue;
                 const int b = n[0] * int(cv) + n[1];
                 entries.emplace_back(a, a, lambda);
                 entries.emplace_back(a, b, -lambda);
               }
             }
           Eigen::SparseMatrix<double> a{long(nc), long(nc)};
           a.setFromTriplets(entries.begin(), entries.end());
           Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
           if (solver.info() != Eigen::Success)
             throw Error("spline.fit: the least-squares system could not be factorized");
           const Eigen::MatrixXd x = solver.solve(rhs);
           for (size_t c = 0; c < nc; ++c) s.control.push_back(x.row(long(c)).transpose());
           // The mesh moves onto the surface at its UVs; the residual is how far each vertex went.
           const double diagonal = bounding_box(m.mesh).diagonal();
           std::vector<double> residual(m.mesh.vertices_size(), 0.0);
           double worst = 0, sum2 = 0;
           for (VertexId v : live) {
             const Vec2 t = (uv[v.idx()] - lo).cwiseQuotient(size);
             const Vec3 q = evaluate(s, t.x(), t.y());
             residual[v.idx()] = (q - m.mesh.position(v)).norm() / diagonal;
             worst = std::max(worst, residual[v.idx()]);
             sum2 += residual[v.idx()] * residual[v.idx()];
             m.mesh.position(v) = q;
           }
           if (auto normals = m.mesh.get_vertex_property<Vec3>("v:normal"))
             normals.vector() = vertex_normals(m.mesh);
           store_vertex_field(m, ctx, "fit_residual", residual);
           ctx.figures["control_points"] = nc;
           ctx.figures["residual_max_ratio"] = worst;
           ctx.figures["residual_rms_ratio"] = std::sqrt(sum2 / double(live.size()));
         }});
}

}  // namespace polylab

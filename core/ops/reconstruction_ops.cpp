// Registration of recon.* and iso.* (OPERATIONS.md): meshes from point clouds and fields.
#include <cmath>

#include "core/isosurface/analytic_fields.h"
#include "core/isosurface/dual_contouring.h"
#include "core/isosurface/marching_cubes.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/ops/op_support.h"
#include "core/ops/registry.h"
#include "core/pointcloud/normals.h"
#include "core/pointcloud/point_cloud.h"
#include "core/reconstruction/level_set.h"
#include "core/reconstruction/point_distance.h"
#include "core/reconstruction/rbf_reconstruction.h"

namespace polylab {

namespace {

// The points with unit normals, estimated for a cloud without them (reported as a figure).
void oriented_points(const HalfedgeMesh& m, std::vector<Vec3>& points, std::vector<Vec3>& normals,
                     OpContext& ctx, const char* what) {
  bool estimated;
  model_points(m, 10, true, ctx.progress, what, points, normals, &estimated);
  ctx.figures["normals_estimated"] = estimated;
}

// The model becomes the extracted surface, with its topology as figures. An empty surface is
// refused with `empty_message` before anything changes.
void adopt_surface(Model& m, HalfedgeMesh&& mesh, OpContext& ctx, const char* empty_message) {
  if (mesh.n_faces() == 0) throw InputError(empty_message);
  m.mesh = std::move(mesh);
  m.repairs = {};
  const Components c = connected_components(m.mesh);
  long genus = 0;
  size_t loops = 0;
  for (const auto& info : c.info) {
    genus += info.genus();
    loops += info.boundary_loops;
  }
  ctx.figures["vertices"] = m.mesh.n_vertices();
  ctx.figures["faces"] = m.mesh.n_faces();
  ctx.figures["components"] = c.count;
  ctx.figures["genus"] = genus;
  ctx.figures["boundary_loops"] = loops;
}

ParamSpec resolution_param(int def) {
  return ParamSpec::integer("resolution", def, 8, 512, "Grid cells along the longest side",
                            "cells");
}

ParamSpec field_param() {
  std::vector<std::string> choices{"points"};
  for (const std::string& n : analytic_field_names()) choices.push_back(n);
  return ParamSpec::choice("field", choices, "points",
                           "points: signed distance to the model's oriented points; or an "
                           "analytic shape (replaces the model)");
}

// The grid of the chosen field: the points' signed distance in a band, or an analytic field.
ScalarGrid field_grid(Model& m, const ParamValues& p, OpContext& ctx) {
  const std::string field = p.text("field");
  const int resolution = int(p.integer("resolution"));
  if (field != "points") {
    const AnalyticField& f = analytic_field(field);
    ScalarGrid grid = grid_over(f.box, resolution, 1);
    sample_field(grid, f.value, ctx.progress);
    return grid;
  }
  std::vector<Vec3> points, normals;
  ctx.progress.set_range(0, 0.3);
  oriented_points(m.mesh, points, normals, ctx, "the points' distance field");
  ctx.progress.set_range(0.3, 0.8);
  ScalarGrid grid = grid_over(BoundingBox::of(points), resolution, 3);
  const double band = distance_band(mean_point_spacing(points), grid.cell);
  signed_distance_from_points(points, normals, grid, {6, band, 0}, ctx.progress);
  ctx.progress.set_range(0.8, 1);
  return grid;
}

}  // namespace

void register_reconstruction_operations(Registry& r) {
  r.add({"recon.rbf",
         "RBF implicit surface through the oriented points (greedy centre reduction), then "
         "marching cubes",
         InputKind::PointCloud,
         {ParamSpec::choice("kernel", {"linear", "cubic"}, "cubic",
                            "Polyharmonic kernel: r (biharmonic) or r^3 (triharmonic)"),
          ParamSpec::number("tolerance_ratio", 1e-3, 1e-6, 0.1, "Largest residual accepted",
                            "fraction of the bbox diagonal"),
          resolution_param(128),
          ParamSpec::integer("max_centres", 1500, 50, 6000,
                             "Centre budget (the dense solve grows as its cube)")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           std::vector<Vec3> points, normals;
           ctx.progress.set_range(0, 0.1);
           oriented_points(m.mesh, points, normals, ctx, "RBF reconstruction");
           const double diagonal = bounding_box(m.mesh).diagonal();
           RbfParams params;
           params.kernel = p.text("kernel") == "linear" ? RbfKernel::Linear : RbfKernel::Cubic;
           params.tolerance = p.number("tolerance_ratio") * diagonal;
           params.resolution = int(p.integer("resolution"));
           params.max_centres = int(p.integer("max_centres"));
           RbfReport report;
           ctx.progress.set_range(0.1, 1);
           adopt_surface(m, reconstruct_rbf(points, normals, params, ctx.progress, &report), ctx,
                         "the RBF has no zero set near the points");
           ctx.figures["centres"] = report.centres;
           ctx.figures["constraints"] = report.constraints;
           ctx.figures["fits"] = report.fits;
           ctx.figures["max_residual_ratio"] = report.max_residual / diagonal;
         }});

  r.add({"recon.level_set",
         "Level-set reconstruction: the points' signed distance evolved toward the points with "
         "curvature regularization, then marching cubes",
         InputKind::PointCloud,
         {resolution_param(128), ParamSpec::integer("iterations", 40, 0, 1000, "Evolution steps"),
          ParamSpec::number("smoothness", 0.5, 0.0, 10.0,
                            "Curvature weight in cells: more fills gaps and smooths", "cells")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           std::vector<Vec3> points, normals;
           ctx.progress.set_range(0, 0.1);
           oriented_points(m.mesh, points, normals, ctx, "level-set reconstruction");
           LevelSetParams params;
           params.resolution = int(p.integer("resolution"));
           params.iterations = int(p.integer("iterations"));
           params.smoothness = p.number("smoothness");
           LevelSetReport report;
           ctx.progress.set_range(0.1, 1);
           adopt_surface(m, reconstruct_level_set(points, normals, params, ctx.progress, &report),
                         ctx, "the level set has no zero set: no surface is left");
           ctx.figures["cell"] = report.cell;
           ctx.figures["band_nodes"] = report.band_nodes;
         }});

  r.add({"iso.marching_cubes",
         "Marching cubes (asymptotic decider: crack-free, manifold) of the points' signed "
         "distance or an analytic field",
         InputKind::Any,
         {resolution_param(96), field_param()},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const ScalarGrid grid = field_grid(m, p, ctx);
           adopt_surface(m, marching_cubes(grid, {0.0}, ctx.progress), ctx,
                         "the field has no zero set in the grid");
           ctx.figures["grid"] = std::to_string(grid.nx) + "x" + std::to_string(grid.ny) + "x" +
                                 std::to_string(grid.nz);
         }});

  r.add({"iso.dual_contouring",
         "Dual contouring (one vertex per cell at the QEF minimum of the edge crossings): "
         "sharper features than marching cubes",
         InputKind::Any,
         {resolution_param(96), field_param()},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const ScalarGrid grid = field_grid(m, p, ctx);
           DualContouringReport report;
           adopt_surface(m, dual_contouring(grid, {}, ctx.progress, &report), ctx,
                         "the field has no zero set in the grid");
           ctx.figures["non_manifold_repairs"] = report.non_manifold_repairs;
         }});
}

}  // namespace polylab

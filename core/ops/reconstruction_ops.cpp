// Registration of recon.* and iso.* (OPERATIONS.md): meshes from point clouds and fields.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include <Eigen/Eigenvalues>

#include "core/isosurface/analytic_fields.h"
#include "core/isosurface/dual_contouring.h"
#include "core/isosurface/marching_cubes.h"
#include "core/memory_budget.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/ops/op_support.h"
#include "core/ops/registry.h"
#include "core/pointcloud/point_cloud.h"
#include "core/reconstruction/level_set.h"
#include "core/reconstruction/point_distance.h"
#include "core/reconstruction/poisson_reconstruction.h"
#include "core/reconstruction/rbf_reconstruction.h"
#include "core/reconstruction/surface_trim.h"
#include "core/repair/components.h"

namespace polylab {

namespace {

struct OrientedPoints {
  std::vector<Vec3> points, normals;
};

// What every reconstruction from points takes besides its own parameters.
std::vector<ParamSpec> with_point_options(std::vector<ParamSpec> own, bool crop) {
  own.push_back(ParamSpec::integer("normals_k", 12, 3, 200,
                                   "Neighbours for the normals estimated when the cloud has none"));
  own.push_back(ParamSpec::number("min_component_ratio", 0.01, 0.0, 1.0,
                                  "Drop components with less area than this fraction of the "
                                  "largest (blobs where there is no data)"));
  if (crop)
    own.push_back(ParamSpec::boolean(
        "crop_to_points", false,
        "Keep only the surface near the points: an open scan gives an open surface"));
  return own;
}

// The points with unit normals: their own, a mesh's, or estimated (PCA and MST orientation
// over normals_k neighbours, reported as a figure). Refuses what no reconstruction can use.
OrientedPoints oriented_points(const HalfedgeMesh& m, const ParamValues& p, OpContext& ctx,
                               const std::string& what) {
  OrientedPoints out;
  bool estimated = false;
  model_points(m, 10, true, ctx.progress, what, out.points, out.normals, &estimated,
               int(p.integer("normals_k")));
  ctx.figures["normals_estimated"] = estimated;
  if (out.normals.size() != out.points.size())
    throw InputError(what + " needs normals, and this model's could not be found or estimated");
  size_t zero = 0;
  for (const Vec3& n : out.normals) zero += !(n.squaredNorm() > 0.25);
  if (zero == out.normals.size())
    throw InputError(what +
                     ": every normal of this model is zero; estimate them with points.normals "
                     "(a cloud without normals gets estimated ones)");
  if (zero > 0) {
    // Points whose normal is zero carry no orientation: leave them out.
    OrientedPoints kept;
    for (size_t i = 0; i < out.points.size(); ++i)
      if (out.normals[i].squaredNorm() > 0.25) {
        kept.points.push_back(out.points[i]);
        kept.normals.push_back(out.normals[i]);
      }
    out = std::move(kept);
    ctx.figures["points_without_normal"] = zero;
    if (out.points.size() < 10)
      throw InputError(what + " needs at least 10 points with a normal; this model has " +
                       std::to_string(out.points.size()));
  }
  // All points on one plane bound no volume, whatever the method.
  Vec3 mean = Vec3::Zero();
  for (const Vec3& q : out.points) mean += q;
  mean /= double(out.points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Vec3& q : out.points) covariance += (q - mean) * (q - mean).transpose();
  const Eigen::Vector3d spread =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvalues();
  if (!(spread[0] > 1e-14 * spread[2]))
    throw InputError(what +
                     ": the points all lie on one plane, so they bound no volume; a flat patch "
                     "is triangulated in 2D, not reconstructed");
  return out;
}

// A closed surface has sum(a n) = 0 (the divergence theorem); one view of an object gives
// about half its area: the ratio tells a single open scan from a closed cloud.
void report_openness(const OrientedPoints& pts, OpContext& ctx, const char* remedy) {
  // An even thinning to at most 20,000 points estimates the same sums.
  const size_t stride = std::max<size_t>(1, pts.points.size() / 20000);
  std::vector<Vec3> points, normals;
  for (size_t i = 0; i < pts.points.size(); i += stride) {
    points.push_back(pts.points[i]);
    normals.push_back(pts.normals[i]);
  }
  const std::vector<double> area = sample_areas(points, ctx.progress);
  Vec3 sum = Vec3::Zero();
  double total = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    sum += area[i] * normals[i];
    total += area[i];
  }
  const double ratio = total > 0 ? sum.norm() / total : 0;
  ctx.figures["open_ratio"] = ratio;
  const bool open = ratio > 0.2;
  ctx.figures["open_scan"] = open;
  if (open && remedy)
    ctx.figures["advice"] =
        std::string(
            "the points look like one open scan, so the closed surface invents its "
            "far side; ") +
        remedy;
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

// Crop (when asked), drop the small components, adopt.
// (An analytic field has no points, and nothing to crop or clean.)
void finish_surface(Model& m, HalfedgeMesh mesh, const ParamValues& p, OpContext& ctx,
                    const std::vector<Vec3>& points, const char* empty_message) {
  if (points.empty()) return adopt_surface(m, std::move(mesh), ctx, empty_message);
  if (p.boolean("crop_to_points") && mesh.n_faces() > 0) {
    // Within three point spacings, or two of the surface's own edges where the grid is coarser.
    const double reach = std::max(3 * mean_point_spacing(points), 2 * edge_length_stats(mesh).mean);
    ctx.figures["cropped_faces"] = crop_to_points(mesh, points, reach, ctx.progress).removed_faces;
  }
  ctx.figures["removed_components"] =
      remove_small_components(mesh, p.number("min_component_ratio")).removed_components;
  adopt_surface(m, std::move(mesh), ctx, empty_message);
}

const char* kCropAdvice = "set crop_to_points=true for an open surface that stays within it";

// The stages every reconstruction from points shares: its points (with the openness report
// and `remedy` for a single scan, unless the user already trims) in the first 10% of the bar,
// the method in the next 88%, then crop, clean and adopt its surface.
template <class Method>
void reconstruct_from_points(Model& m, const ParamValues& p, OpContext& ctx, const char* what,
                             bool trims, const char* remedy, const char* empty_message,
                             Method&& method) {
  ctx.progress.set_range(0, 0.1);
  const OrientedPoints pts = oriented_points(m.mesh, p, ctx, what);
  report_openness(pts, ctx, trims || p.boolean("crop_to_points") ? nullptr : remedy);
  ctx.progress.set_range(0.1, 0.98);
  HalfedgeMesh mesh = method(pts);
  ctx.progress.set_range(0.98, 1);
  finish_surface(m, std::move(mesh), p, ctx, pts.points, empty_message);
}

// Refuses, before any work, a grid over `box` that would not fit in memory; bytes_per_cell
// covers the grids a method holds at once and the surface it extracts.
void check_grid_memory(const std::string& operation, const BoundingBox& box, int resolution,
                       double bytes_per_cell) {
  const Vec3 extent = box.is_empty() ? Vec3(1, 1, 1) : Vec3(box.max - box.min);
  const double longest = extent.maxCoeff();
  double cells = 1;
  for (int k = 0; k < 3; ++k)
    cells *= (longest > 0 ? std::ceil(resolution * extent[k] / longest) : 1) + 6;  // + padding
  check_memory(
      operation, cells * bytes_per_cell,
      "a grid of " + count_text(cells) + " cells at resolution " + std::to_string(resolution),
      "lower the resolution");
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

// The grid of the chosen field: the points' signed distance, closed where the points leave
// it unknown, or an analytic field.
ScalarGrid field_grid(const char* operation, Model& m, const ParamValues& p, OpContext& ctx,
                      OrientedPoints* pts) {
  constexpr double kBytesPerCell = 32;  // the field, the crossings, the surface
  const std::string field = p.text("field");
  const int resolution = int(p.integer("resolution"));
  check_grid_memory(operation, field == "points" ? bounding_box(m.mesh) : analytic_field(field).box,
                    resolution, kBytesPerCell);
  if (field != "points") {
    const AnalyticField& f = analytic_field(field);
    ScalarGrid grid = grid_over(f.box, resolution, 1);
    sample_field(grid, f.value, ctx.progress);
    return grid;
  }
  ctx.progress.set_range(0, 0.2);
  *pts = oriented_points(m.mesh, p, ctx, "the points' distance field");
  report_openness(*pts, ctx, p.boolean("crop_to_points") ? nullptr : kCropAdvice);
  ctx.progress.set_range(0.2, 0.9);
  ScalarGrid grid = closed_signed_distance(pts->points, pts->normals, resolution, 3, ctx.progress);
  ctx.progress.set_range(0.9, 1);
  return grid;
}

// iso.marching_cubes' trace: every slab of cells a step, with the cells the surface crosses
// drawn as boxes (at most kDrawn, evenly spread), their commonest cases, and the surface made
// up to it, which is marching cubes on the grid cut after the slab.
void trace_slabs(const ScalarGrid& grid, MarchingCubesParams& params, Trace& trace) {
  constexpr size_t kDrawn = 3000;
  params.on_slab = [&trace, &grid](int k, const std::vector<std::array<int, 3>>& cells,
                                   size_t triangles) {
    trace.offer([&] {
      TraceStep step;
      std::map<int, size_t> cases;
      for (const auto& c : cells) ++cases[c[2]];
      std::vector<std::pair<size_t, int>> commonest;
      for (const auto& [c, n] : cases) commonest.emplace_back(n, c);
      std::stable_sort(commonest.begin(), commonest.end(),
                       [](const auto& a, const auto& b) { return a.first > b.first; });
      nlohmann::ordered_json top = nlohmann::ordered_json::object();
      std::string words;
      for (size_t n = 0; n < commonest.size() && n < 6; ++n) {
        top[std::to_string(commonest[n].second)] = commonest[n].first;
        words += (n ? ", " : "") + std::to_string(commonest[n].second) + " (" +
                 std::to_string(commonest[n].first) + ")";
      }
      step.note = "slab " + std::to_string(k + 1) + " of " + std::to_string(grid.nz - 1) + ": " +
                  std::to_string(cells.size()) + " cells crossed" +
                  (words.empty() ? "" : "; commonest cases " + words);
      step.values = {{"slab", k + 1},
                     {"cells_crossed", cells.size()},
                     {"triangles", triangles},
                     {"cases", top}};
      const size_t stride = cells.size() / kDrawn + 1;
      const Vec3 half = Vec3::Constant(grid.cell / 2);
      for (size_t n = 0; n < cells.size(); n += stride) {
        const Vec3 lo = grid.node(cells[n][0], cells[n][1], k);
        step.overlay.add_box(lo, lo + 2 * half, 0, Overlay::kLeaf);
      }
      return step;
    });
  };
  trace.model_at = [grid = std::make_shared<const ScalarGrid>(grid)](size_t index) {
    ScalarGrid cut = *grid;
    cut.nz = int(std::min<size_t>(index + 2, size_t(grid->nz)));
    cut.values.resize(cut.size());
    Progress quiet;
    return marching_cubes(cut, {}, quiet);
  };
}

// recon.level_set's trace: every evolution step a step, with the front (marching cubes of
// phi) kept at about kFronts of them evenly spread, and at the start and the end.
void trace_front(LevelSetParams& params, Trace& trace) {
  constexpr int kFronts = 12;
  auto frames = std::make_shared<TraceFrames>();
  const int every = std::max(1, params.iterations / kFronts), last = params.iterations;
  params.on_step = [&trace, frames, every, last](int iteration, const ScalarGrid& phi) {
    size_t inside = 0;
    for (float x : phi.values) inside += x < 0;
    size_t faces = 0;
    const bool kept = iteration % every == 0 || iteration == last;
    if (kept) {
      Progress quiet;
      HalfedgeMesh front = marching_cubes(phi, MarchingCubesParams{}, quiet);
      faces = front.n_faces();
      frames->keep(trace.offered(), std::move(front));
    }
    trace.offer([&] {
      TraceStep step;
      step.note =
          (iteration == 0 ? std::string("the start") : "step " + std::to_string(iteration)) + ": " +
          std::to_string(inside) + " grid nodes inside" +
          (kept ? ", the front has " + std::to_string(faces) + " faces" : "");
      step.values = {{"iteration", iteration}, {"inside_nodes", inside}};
      if (kept) step.values["front_faces"] = faces;
      return step;
    });
  };
  trace.model_at = frames->model_at();  // it shares the frames kept as the run goes
}

}  // namespace

void register_reconstruction_operations(Registry& r) {
  r.add({"recon.poisson",
         "Screened Poisson reconstruction (Kazhdan and Hoppe 2013) on an adaptive octree, "
         "extracted crack-free by dual marching cubes; density_trim opens it where data is thin",
         "Kazhdan and Hoppe 2013, \"Screened Poisson surface reconstruction\"", Effect::Rebuilds,
         InputKind::PointCloud,
         with_point_options(
             {ParamSpec::integer("depth", PoissonParams{}.depth, 2, 10,
                                 "Finest octree depth: 2^depth cells across the points' box"),
              ParamSpec::number("point_weight", PoissonParams{}.point_weight, 0.0, 1000.0,
                                "Screening: how strongly the surface passes through the points "
                                "(0: plain Poisson)"),
              ParamSpec::number("samples_per_node", PoissonParams{}.samples_per_node, 0.5, 100.0,
                                "Samples per octree node: more smooths noisy or sparse data"),
              ParamSpec::number("density_trim", PoissonParams{}.density_trim, 0.0, 0.9,
                                "Remove the surface where the sampling density is below this "
                                "quantile of the points' own (0: keep it closed)")},
             true),
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           PoissonParams params;
           params.depth = int(p.integer("depth"));
           params.point_weight = p.number("point_weight");
           params.samples_per_node = p.number("samples_per_node");
           params.density_trim = p.number("density_trim");
           PoissonReport report;
           reconstruct_from_points(
               m, p, ctx, "Poisson reconstruction", params.density_trim > 0,
               "set density_trim (0.05, say) for an open surface that stays within the scan",
               "the Poisson indicator has no level set: no surface was found",
               [&](const OrientedPoints& pts) {
                 return reconstruct_poisson(pts.points, pts.normals, params, ctx.progress, &report);
               });
           ctx.figures["octree_nodes"] = report.active_nodes;
           ctx.figures["octree_leaves"] = report.leaves;
           ctx.figures["mean_splat_depth"] = report.mean_splat_depth;
           ctx.figures["solver_iterations"] = report.iterations;
           ctx.figures["solver_residual"] = report.residual;
           ctx.figures["normals_flipped"] = report.flipped;
           ctx.figures["trimmed_faces"] = report.trimmed_faces;
           ctx.figures["non_manifold_repairs"] = report.non_manifold_repairs;
           ctx.figures["seconds_octree"] = report.seconds_tree;
           ctx.figures["seconds_system"] = report.seconds_system;
           ctx.figures["seconds_solve"] = report.seconds_solve;
           ctx.figures["seconds_extraction"] = report.seconds_extract;
           ctx.figures["seconds_trim"] = report.seconds_trim;
         }});

  r.add({"recon.rbf",
         "RBF implicit surface through the oriented points (greedy centre reduction), then "
         "marching cubes",
         "Carr, Beatson, Cherrie, Mitchell, Fright, McCallum and Evans 2001, \"Reconstruction and "
         "representation of 3D objects with radial basis functions\"",
         Effect::Rebuilds, InputKind::PointCloud,
         with_point_options(
             {ParamSpec::choice("kernel", {"linear", "cubic"}, "cubic",
                                "Polyharmonic kernel: r (biharmonic) or r^3 (triharmonic)"),
              ParamSpec::number("tolerance_ratio", 1e-3, 1e-6, 0.1, "Largest residual accepted",
                                "fraction of the bbox diagonal"),
              resolution_param(128),
              ParamSpec::integer("max_centres", 1500, 50, 6000,
                                 "Centre budget (the dense solve grows as its cube)")},
             true),
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           check_grid_memory("recon.rbf", bounding_box(m.mesh), int(p.integer("resolution")),
                             36);  // the field and its surface
           RbfParams params;
           params.kernel = p.text("kernel") == "linear" ? RbfKernel::Linear : RbfKernel::Cubic;
           params.resolution = int(p.integer("resolution"));
           params.max_centres = int(p.integer("max_centres"));
           RbfReport report;
           double diagonal = 0;
           reconstruct_from_points(
               m, p, ctx, "RBF reconstruction", false, kCropAdvice,
               "the RBF has no zero set near the points", [&](const OrientedPoints& pts) {
                 diagonal = BoundingBox::of(pts.points).diagonal();
                 params.tolerance = p.number("tolerance_ratio") * diagonal;
                 return reconstruct_rbf(pts.points, pts.normals, params, ctx.progress, &report);
               });
           ctx.figures["centres"] = report.centres;
           ctx.figures["constraints"] = report.constraints;
           ctx.figures["fits"] = report.fits;
           ctx.figures["max_residual_ratio"] = report.max_residual / diagonal;
         }});

  r.add({"recon.level_set",
         "Level-set reconstruction: the points' signed distance evolved toward the points with "
         "curvature regularization, then marching cubes",
         "Zhao, Osher and Fedkiw 2001, \"Fast surface reconstruction using the level set method\"",
         Effect::Rebuilds, InputKind::PointCloud,
         with_point_options(
             {resolution_param(128),
              ParamSpec::integer("iterations", LevelSetParams{}.iterations, 0, 1000,
                                 "Evolution steps"),
              ParamSpec::number("smoothness", LevelSetParams{}.smoothness, 0.0, 10.0,
                                "Curvature weight in cells: more fills gaps and smooths", "cells"),
              ParamSpec::boolean("trace", false,
                                 "Record the evolving front: every step, with the surface at "
                                 "a dozen of them")},
             true),
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           check_grid_memory("recon.level_set", bounding_box(m.mesh), int(p.integer("resolution")),
                             40);  // phi, its update, the surface
           LevelSetParams params;
           params.resolution = int(p.integer("resolution"));
           params.iterations = int(p.integer("iterations"));
           params.smoothness = p.number("smoothness");
           if (ctx.trace.enabled) trace_front(params, ctx.trace);
           LevelSetReport report;
           reconstruct_from_points(m, p, ctx, "level-set reconstruction", false, kCropAdvice,
                                   "the level set has no zero set: no surface is left",
                                   [&](const OrientedPoints& pts) {
                                     return reconstruct_level_set(pts.points, pts.normals, params,
                                                                  ctx.progress, &report);
                                   });
           ctx.figures["cell"] = report.cell;
           ctx.figures["band_nodes"] = report.band_nodes;
         }});

  r.add({"iso.marching_cubes",
         "Marching cubes (asymptotic decider: crack-free, manifold) of the points' signed "
         "distance or an analytic field",
         "Lorensen and Cline 1987, \"Marching cubes\"; Nielson and Hamann 1991, \"The asymptotic "
         "decider\"",
         Effect::Rebuilds, InputKind::Any,
         with_point_options({resolution_param(96), field_param(),
                             ParamSpec::boolean("trace", false,
                                                "Record every slab of cells: the cells crossed, "
                                                "their cases and the surface so far")},
                            true),
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           OrientedPoints pts;
           const ScalarGrid grid = field_grid("iso.marching_cubes", m, p, ctx, &pts);
           MarchingCubesParams params;
           if (ctx.trace.enabled) trace_slabs(grid, params, ctx.trace);
           finish_surface(m, marching_cubes(grid, params, ctx.progress), p, ctx, pts.points,
                          "the field has no zero set in the grid");
           ctx.figures["grid"] = std::to_string(grid.nx) + "x" + std::to_string(grid.ny) + "x" +
                                 std::to_string(grid.nz);
         }});

  r.add({"iso.dual_contouring",
         "Dual contouring (one vertex per cell at the QEF minimum of the edge crossings): "
         "sharper features than marching cubes",
         "Ju, Losasso, Schaefer and Warren 2002, \"Dual contouring of Hermite data\"",
         Effect::Rebuilds, InputKind::Any,
         with_point_options({resolution_param(96), field_param()}, true),
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           OrientedPoints pts;
           const ScalarGrid grid = field_grid("iso.dual_contouring", m, p, ctx, &pts);
           DualContouringReport report;
           finish_surface(m, dual_contouring(grid, {}, ctx.progress, &report), p, ctx, pts.points,
                          "the field has no zero set in the grid");
           ctx.figures["non_manifold_repairs"] = report.non_manifold_repairs;
         }});
}

}  // namespace polylab

// Registration of register.* and points.merge (OPERATIONS.md): aligning this model to a
// target model, and merging aligned scans into one cloud.
#include <cmath>
#include <memory>
#include <sstream>

#include "core/mesh/measures.h"
#include "core/ops/op_support.h"
#include "core/ops/registry.h"
#include "core/pointcloud/downsample.h"
#include "core/pointcloud/normals.h"
#include "core/pointcloud/point_cloud.h"
#include "core/registration/icp.h"

namespace polylab {

namespace {

ParamSpec target_param() {
  return ParamSpec::model("target",
                          "The model to align to: a scene model (scene:NAME), original, "
                          "previous, sample:NAME, or a file");
}

// Moves the model, and reports the transform, the residuals and the per-vertex residual field.
void apply_and_report(Model& m, const RigidTransform& t, const IcpTarget& target, double diagonal,
                      OpContext& ctx) {
  transform_mesh(m.mesh, t);
  std::vector<double> residual(m.mesh.vertices_size(), NAN);
  double sum = 0;
  size_t n = 0;
  for (VertexId v : m.mesh.vertices()) {
    if (m.mesh.is_deleted(v)) continue;
    double d2;
    target.tree.nearest(m.mesh.position(v), &d2);
    residual[v.idx()] = std::sqrt(d2);
    sum += d2;
    ++n;
  }
  ctx.figures["rotation_degrees"] = t.rotation_angle_degrees();
  ctx.figures["translation"] =
      std::vector<double>{t.translation.x(), t.translation.y(), t.translation.z()};
  ctx.figures["scale"] = t.scale;
  ctx.figures["transform"] = t.matrix();
  ctx.figures["nearest_rms_ratio"] = n ? std::sqrt(sum / double(n)) / diagonal : 0.0;
  store_vertex_field(m, ctx, "residual", residual);
}

// register.icp's trace: every iteration a step with its RMS and pairs, drawn as segments from
// the moved point to its match (rejected ones marked, at most kDrawn of each, evenly spread),
// and the model at the iteration's pose.
void trace_iterations(const HalfedgeMesh& moving, const IcpTarget& target, double diagonal,
                      IcpParams& params, Trace& trace) {
  constexpr size_t kDrawn = 4000;
  auto poses = std::make_shared<std::vector<RigidTransform>>();
  params.on_iteration = [&trace, &target, poses, diagonal](const IcpIteration& it) {
    poses->push_back(*it.pose);
    trace.offer([&] {
      TraceStep step;
      step.note = "iteration " + std::to_string(it.iteration + 1) + ": " +
                  std::to_string(it.kept->size()) + " pairs, " +
                  std::to_string(it.rejected->size()) + " rejected";
      step.values = {{"iteration", it.iteration + 1},
                     {"rms_ratio", it.rms / diagonal},
                     {"pairs", it.kept->size()},
                     {"rejected", it.rejected->size()}};
      for (const auto* list : {it.kept, it.rejected}) {
        const size_t stride = list->size() / kDrawn + 1;
        for (size_t k = 0; k < list->size(); k += stride) {
          const auto [i, j] = (*list)[k];
          step.overlay.add_segment((*it.moved)[i], target.tree.points()[j],
                                   list == it.rejected ? Overlay::kMarked : 0);
        }
      }
      return step;
    });
  };
  trace.model_at = [input = std::make_shared<const HalfedgeMesh>(moving), poses](size_t index) {
    HalfedgeMesh mesh = *input;
    if (!poses->empty()) transform_mesh(mesh, (*poses)[std::min(index, poses->size() - 1)]);
    return mesh;
  };
}

void report_icp(const IcpReport& r, double diagonal, OpContext& ctx) {
  std::vector<double> rms;
  for (double x : r.rms) rms.push_back(x / diagonal);
  ctx.figures["iterations"] = r.iterations;
  ctx.figures["converged"] = r.converged();
  ctx.figures["stopped"] = stop_reason_name(r.stopped);
  ctx.figures["pairs"] = r.pairs;
  ctx.figures["rms_ratio"] = r.final_rms / diagonal;
  ctx.figures["rms_per_iteration"] = rms;
}

// "x y z > x y z; ..." (commas also accepted between numbers).
void parse_pairs(const std::string& text, std::vector<Vec3>& from, std::vector<Vec3>& to) {
  std::stringstream pairs(text);
  std::string pair;
  int index = 0;
  while (std::getline(pairs, pair, ';')) {
    if (pair.find_first_not_of(" \t\n") == std::string::npos) continue;
    ++index;
    const size_t arrow = pair.find('>');
    if (arrow == std::string::npos)
      throw InputError("pair " + std::to_string(index) + " needs the form 'x y z > x y z'");
    Vec3 sides[2];
    std::vector<double> v;
    for (int s = 0; s < 2; ++s) {
      if (!parse_numbers(s == 0 ? pair.substr(0, arrow) : pair.substr(arrow + 1), v) ||
          v.size() != 3)
        throw InputError("pair " + std::to_string(index) +
                         " needs three numbers on each side of '>'");
      sides[s] = Vec3(v[0], v[1], v[2]);
    }
    from.push_back(sides[0]);
    to.push_back(sides[1]);
  }
}

// This model's points and normals against the target's, ready for ICP.
struct Alignment {
  std::vector<Vec3> source, source_normals;
  std::unique_ptr<IcpTarget> target;
  double diagonal = 1;  // of the target; ratios are fractions of it
};

Alignment prepare_alignment(const HalfedgeMesh& moving, const HalfedgeMesh& fixed,
                            bool target_normals_needed, Progress& progress, const char* what) {
  Alignment a;
  a.diagonal = bounding_box(fixed).diagonal();
  std::vector<Vec3> points, normals;
  model_points(moving, 3, false, progress, std::string(what) + " (this model)", a.source,
               a.source_normals);
  model_points(fixed, 3, target_normals_needed, progress, std::string(what) + " (the target)",
               points, normals);
  a.target = std::make_unique<IcpTarget>(std::move(points), std::move(normals));
  return a;
}

IcpParams icp_params(const ParamValues& p, double diagonal) {
  IcpParams params;
  params.metric =
      p.text("metric") == "point_to_point" ? IcpMetric::PointToPoint : IcpMetric::PointToPlane;
  params.max_iterations = int(p.integer("max_iterations"));
  params.trim_fraction = p.number("trim_fraction");
  params.reject_distance = p.number("reject_distance_ratio") > 0
                               ? p.number("reject_distance_ratio") * diagonal
                               : INFINITY;
  params.with_scale = p.boolean("scale");
  // Neither a fraction nor a distance given: the median decides which pairs are outliers, so
  // partial overlap (two scans) works with the defaults.
  params.adaptive_rejection = params.trim_fraction == 0 && p.number("reject_distance_ratio") == 0;
  return params;
}

}  // namespace

void register_registration_operations(Registry& r) {
  r.add(
      {"register.icp",
       "Align this model to a target by ICP (point-to-point or point-to-plane, trimmed for "
       "partial overlap)",
       "Besl and McKay 1992, \"A method for registration of 3-D shapes\"; Chen and Medioni 1992 "
       "(point-to-plane)",
       Effect::Reshapes,
       InputKind::Any,
       {target_param(),
        ParamSpec::choice("metric", {"point_to_point", "point_to_plane"}, "point_to_plane",
                          "point_to_plane converges in fewer iterations; needs normals (estimated "
                          "for clouds without them)"),
        ParamSpec::integer("max_iterations", 50, 1, 1000, "Iterations at most"),
        ParamSpec::number("trim_fraction", 0.0, 0.0, 0.9,
                          "Drop this fraction of the farthest pairs (about 1 - overlap; with "
                          "both this and the distance 0, pairs beyond 3x the median are dropped)"),
        ParamSpec::number("reject_distance_ratio", 0.0, 0.0, 1.0,
                          "Drop pairs farther apart than this (0: by the median, or the fraction)",
                          "fraction of the bbox diagonal"),
        ParamSpec::boolean("scale", false, "Also fit a uniform scale (point-to-point)"),
        ParamSpec::choice("init", {"none", "coarse"}, "none",
                          "coarse: first match centroids and principal axes"),
        ParamSpec::boolean("trace", false,
                           "Record every iteration: its pairs, the rejected ones and the RMS")},
       [](Model& m, const ParamValues& p, OpContext& ctx) {
         const Model& target_model = ctx.model_parameter(p.text("target"));
         const double diagonal = bounding_box(target_model.mesh).diagonal();
         IcpParams params = icp_params(p, diagonal);
         ctx.progress.set_range(0, 0.1);
         const Alignment a =
             prepare_alignment(m.mesh, target_model.mesh, params.metric == IcpMetric::PointToPlane,
                               ctx.progress, "ICP");
         RigidTransform start;
         IcpReport coarse;
         if (p.text("init") == "coarse") {
           ctx.progress.set_range(0.1, 0.5);
           start = coarse_alignment(a.source, a.source_normals, *a.target, params, ctx.progress,
                                    &coarse);
         }
         ctx.progress.set_range(0.5, 1);
         if (ctx.trace.enabled) trace_iterations(m.mesh, *a.target, diagonal, params, ctx.trace);
         IcpReport report;
         const RigidTransform t =
             icp(a.source, a.source_normals, *a.target, start, params, ctx.progress, &report);
         // The convergence the user sees runs through the coarse stage's refinement too; that
         // stage's last RMS is this run's first (the same pose), so it is not listed twice: one
         // RMS at the start and one after each iteration.
         if (!coarse.rms.empty())
           report.rms.insert(report.rms.begin(), coarse.rms.begin(), coarse.rms.end() - 1);
         report.iterations += coarse.iterations;
         report_icp(report, a.diagonal, ctx);
         apply_and_report(m, t, *a.target, a.diagonal, ctx);
       }});

  r.add({"register.coarse",
         "Coarse alignment to a target: centroids and principal axes, the best of the axis sign "
         "choices after a short ICP",
         "Principal-axes alignment (Bærentzen et al. 2012, Guide to Computational Geometry "
         "Processing, ch. 15)",
         Effect::Reshapes,
         InputKind::Any,
         {target_param()},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const Model& target_model = ctx.model_parameter(p.text("target"));
           const Alignment a = prepare_alignment(m.mesh, target_model.mesh, false, ctx.progress,
                                                 "coarse alignment");
           IcpParams params;
           params.metric = IcpMetric::PointToPoint;
           const RigidTransform t =
               coarse_alignment(a.source, a.source_normals, *a.target, params, ctx.progress);
           apply_and_report(m, t, *a.target, a.diagonal, ctx);
         }});

  r.add({"register.pairs",
         "Align by three or more corresponding point pairs (closed-form absolute orientation)",
         "Horn 1987, \"Closed-form solution of absolute orientation using unit quaternions\"; "
         "Umeyama 1991",
         Effect::Reshapes,
         InputKind::Any,
         {ParamSpec::text("pairs", "",
                          "Pairs 'x y z > x y z' separated by ';': a point of this model, then "
                          "where it belongs"),
          ParamSpec::boolean("scale", false, "Also fit a uniform scale")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           std::vector<Vec3> from, to;
           parse_pairs(p.text("pairs"), from, to);
           const RigidTransform t = absolute_orientation(from, to, p.boolean("scale"));
           double worst = 0;
           for (size_t i = 0; i < from.size(); ++i)
             worst = std::max(worst, (t.apply(from[i]) - to[i]).norm());
           transform_mesh(m.mesh, t);
           ctx.figures["pairs"] = from.size();
           ctx.figures["max_pair_error"] = worst;
           ctx.figures["rotation_degrees"] = t.rotation_angle_degrees();
           ctx.figures["scale"] = t.scale;
           ctx.figures["transform"] = t.matrix();
         }});

  r.add({"points.merge",
         "Merge another model's points into this cloud (aligned scans into one), optionally "
         "voxel-downsampled",
         "Merging registered range scans (Bærentzen et al. 2012, Guide to Computational Geometry "
         "Processing, ch. 15)",
         Effect::Rebuilds,
         InputKind::Any,
         {ParamSpec::model("other", "The model whose points are added"),
          ParamSpec::choice("align", {"none", "icp", "coarse_icp"}, "none",
                            "First align the other model to this one: trimmed point-to-plane ICP, "
                            "after a coarse alignment for coarse_icp"),
          ParamSpec::number("trim_fraction", 0.2, 0.0, 0.9,
                            "For the alignment: drop this fraction of the farthest pairs"),
          ParamSpec::number("voxel_ratio", 0.0, 0.0, 0.5,
                            "Downsample the union to this cell (0: keep all)",
                            "fraction of the bbox diagonal")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const Model& other = ctx.model_parameter(p.text("other"));
           const size_t before = m.mesh.n_vertices();
           std::vector<Vec3> points, more, normals, more_normals;
           const std::string align = p.text("align");
           ctx.progress.set_range(0, 0.1);
           model_points(m.mesh, 1, align != "none", ctx.progress, "merging", points, normals);
           model_points(other.mesh, 1, false, ctx.progress, "merging", more, more_normals);
           if (align != "none") {
             // Scans merged one after another onto a reference: each is aligned to this model.
             const IcpTarget target(points, normals);
             IcpParams params;
             params.trim_fraction = p.number("trim_fraction");
             RigidTransform start;
             if (align == "coarse_icp") {
               ctx.progress.set_range(0.1, 0.5);
               start = coarse_alignment(more, more_normals, target, params, ctx.progress);
             }
             ctx.progress.set_range(0.5, 0.9);
             IcpReport report;
             const RigidTransform t =
                 icp(more, more_normals, target, start, params, ctx.progress, &report);
             for (Vec3& q : more) q = t.apply(q);
             for (Vec3& q : more_normals) q = t.rotation * q;
             const double diagonal = bounding_box(m.mesh).diagonal();
             report_icp(report, diagonal, ctx);
             ctx.figures["rotation_degrees"] = t.rotation_angle_degrees();
             ctx.figures["transform"] = t.matrix();
           }
           HalfedgeMesh cloud;
           const bool with_normals =
               normals.size() == points.size() && more_normals.size() == more.size();
           auto n =
               with_normals ? cloud.add_vertex_property<Vec3>("v:normal") : VertexProperty<Vec3>();
           for (size_t i = 0; i < points.size(); ++i) {
             const VertexId v = cloud.new_vertex(points[i]);
             if (n) n[v] = normals[i];
           }
           for (size_t i = 0; i < more.size(); ++i) {
             const VertexId v = cloud.new_vertex(more[i]);
             if (n) n[v] = more_normals[i];
           }
           if (p.number("voxel_ratio") > 0)
             cloud = voxel_downsample(cloud,
                                      {p.number("voxel_ratio") * bounding_box(cloud).diagonal()});
           m.mesh = std::move(cloud);
           m.repairs = {};
           ctx.figures["points_before"] = before;
           ctx.figures["points_added"] = more.size();
           ctx.figures["points"] = m.mesh.n_vertices();
         }});
}

}  // namespace polylab

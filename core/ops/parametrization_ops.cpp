// Registration of param.* (OPERATIONS.md): each flattens the mesh (cut into discs first where
// needed), writes UVs, and reports the distortion as figures and per-face fields.
#include "core/ops/op_support.h"
#include "core/ops/registry.h"
#include "core/parametrization/arap.h"
#include "core/parametrization/atlas.h"
#include "core/parametrization/distortion.h"
#include "core/parametrization/fixed_boundary.h"
#include "core/parametrization/lscm.h"

namespace polylab {

namespace {

ParamSpec boundary_param() {
  return ParamSpec::choice("boundary", {"circle", "square"}, "circle",
                           "Convex shape the boundary is mapped to, by arc length");
}

FixedBoundaryParams fixed_boundary_params(const ParamValues& p, FlatteningWeights weights) {
  FixedBoundaryParams params;
  params.weights = weights;
  params.boundary = p.text("boundary") == "square" ? BoundaryShape::Square : BoundaryShape::Circle;
  return params;
}

// Flattens with `flatten`, then measures: the figures and fields every param.* reports.
void parametrize_and_measure(Model& m, OpContext& ctx, const ChartFlattener& flatten) {
  const AtlasReport atlas = parametrize_atlas(m.mesh, flatten, ctx.progress);
  const DistortionReport d = measure_uv_distortion(m.mesh);
  ctx.figures["charts"] = atlas.charts;
  ctx.figures["seam_edges"] = atlas.seam_edges;
  ctx.figures["flipped_triangles"] = d.flipped;
  ctx.figures["degenerate_uv_triangles"] = d.degenerate;
  ctx.figures["angle_distortion_mean"] = d.angle_mean;
  ctx.figures["angle_distortion_max"] = d.angle_max;
  ctx.figures["area_distortion_mean"] = d.area_mean;
  ctx.figures["area_distortion_max"] = d.area_max;
  ctx.figures["stretch_l2"] = d.stretch_l2;
  store_face_field(m, ctx, "angle_distortion", d.face_angle);
  store_face_field(m, ctx, "area_distortion", d.face_area);
  store_face_field(m, ctx, "stretch", d.face_stretch);
}

void add_fixed_boundary(Registry& r, const char* name, const char* description,
                        const char* reference, FlatteningWeights weights) {
  r.add({name,
         description,
         reference,
         Effect::Measures,
         InputKind::Mesh,
         {boundary_param()},
         [weights](Model& m, const ParamValues& p, OpContext& ctx) {
           const FixedBoundaryParams params = fixed_boundary_params(p, weights);
           parametrize_and_measure(m, ctx, [&](const HalfedgeMesh& disc, Progress& progress) {
             return flatten_fixed_boundary(disc, params, progress);
           });
         }});
}

}  // namespace

void register_parametrization_operations(Registry& r) {
  add_fixed_boundary(r, "param.tutte", "Tutte embedding (uniform weights), fixed convex boundary",
                     "Tutte 1963, \"How to draw a graph\"; Floater and Hormann 2005, \"Surface "
                     "parameterization: a tutorial and survey\"",
                     FlatteningWeights::Uniform);
  add_fixed_boundary(r, "param.mean_value",
                     "Floater's mean-value (shape-preserving) weights, fixed convex boundary",
                     "Floater 2003, \"Mean value coordinates\"", FlatteningWeights::MeanValue);
  add_fixed_boundary(r, "param.harmonic", "Harmonic map (cotangent weights), fixed convex boundary",
                     "Eck et al. 1995, \"Multiresolution analysis of arbitrary meshes\"; Pinkall "
                     "and Polthier 1993, \"Computing discrete minimal surfaces and their "
                     "conjugates\"",
                     FlatteningWeights::Cotangent);
  r.add({"param.lscm",
         "Least-squares conformal map, free boundary (two far-apart pinned vertices)",
         "Lévy, Petitjean, Ray and Maillot 2002, \"Least squares conformal maps for automatic "
         "texture atlas generation\"",
         Effect::Measures,
         InputKind::Mesh,
         {},
         [](Model& m, const ParamValues&, OpContext& ctx) {
           parametrize_and_measure(m, ctx, [](const HalfedgeMesh& disc, Progress& progress) {
             return flatten_lscm(disc, progress);
           });
         }});
  r.add({"param.arap",
         "As-rigid-as-possible (local/global), free boundary, started from LSCM or mean-value",
         "Liu, Zhang, Xu, Gotsman and Gortler 2008, \"A local/global approach to mesh "
         "parameterization\"",
         Effect::Measures,
         InputKind::Mesh,
         {ParamSpec::integer("iterations", 20, 1, 1000, "Local/global iterations"),
          ParamSpec::choice("init", {"lscm", "mean_value"}, "lscm", "The starting map")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           ArapParams params;
           params.iterations = int(p.integer("iterations"));
           const bool from_lscm = p.text("init") == "lscm";
           double before = 0, after = 0;
           std::vector<double> per_iteration(size_t(params.iterations), 0.0);  // over the charts
           parametrize_and_measure(m, ctx, [&](const HalfedgeMesh& disc, Progress& progress) {
             // The start takes the first fifth of this chart's share of the bar.
             const double begin = progress.range_begin(), end = progress.range_end();
             const double split = begin + 0.2 * (end - begin);
             progress.set_range(begin, split);
             std::vector<Vec2> initial =
                 from_lscm
                     ? flatten_lscm(disc, progress)
                     : flatten_fixed_boundary(disc, {FlatteningWeights::MeanValue, {}}, progress);
             progress.set_range(split, end);
             ArapReport report;
             auto uv = flatten_arap(disc, std::move(initial), params, progress, &report);
             progress.set_range(begin, end);
             before += report.energy_before;
             after += report.energy_after;
             for (size_t i = 0; i < report.energy_per_iteration.size(); ++i)
               per_iteration[i] += report.energy_per_iteration[i];
             return uv;
           });
           ctx.figures["energy_before"] = before;
           ctx.figures["energy_after"] = after;
           ctx.figures["energy_per_iteration"] = per_iteration;
         }});
}

}  // namespace polylab

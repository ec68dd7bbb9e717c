// Registration of the smooth.* operations (OPERATIONS.md). Every filter can keep the boundary
// fixed and can be limited to a selection given as a field.
#include "core/mesh/measures.h"
#include "core/ops/op_support.h"
#include "core/ops/registry.h"
#include "core/smoothing/bilateral_denoising.h"
#include "core/smoothing/implicit_smoothing.h"
#include "core/smoothing/laplacian_smoothing.h"
#include "core/smoothing/normal_filtering.h"

namespace polylab {

namespace {

ParamSpec fix_boundary_param() {
  return ParamSpec::boolean("fix_boundary", false, "Keep boundary vertices exactly where they are");
}
ParamSpec selection_param() {
  ParamSpec s;
  s.name = "selection";
  s.type = ParamType::Text;
  s.default_value = std::string();
  s.help = "Smooth only where this vertex or face field is above 0.5 (empty: everywhere)";
  return s;
}
SmoothingScope scope_of(const HalfedgeMesh& mesh, const ParamValues& p) {
  return {p.boolean("fix_boundary"), selection_from_field(mesh, p.text("selection"))};
}

// Runs a position filter on the triangles of the model (a triangulated copy for polygon
// meshes: same vertices) and reports how far it moved them.
template <class Filter>
void filter_positions(Model& m, OpContext& ctx, Filter filter) {
  const HalfedgeMesh before = m.mesh;
  HalfedgeMesh storage;
  const HalfedgeMesh& tri = triangles_of(m.mesh, storage, ctx.progress);
  if (&tri == &m.mesh) {
    filter(m.mesh);
  } else {
    filter(storage);
    m.mesh.positions() = storage.positions();
  }
  // Normals a file brought describe the old surface: recompute them for the new one.
  if (auto normals = m.mesh.get_vertex_property<Vec3>("v:normal"))
    normals.vector() = vertex_normals(m.mesh);
  report_displacement(before, m.mesh, ctx);
}

LaplacianWeights weights_of(const ParamValues& p) {
  return p.text("weights") == "cotangent" ? LaplacianWeights::Cotangent : LaplacianWeights::Uniform;
}

}  // namespace

void register_smoothing_operations(Registry& r) {
  // A selection stays a selection when the vertices move: the smoothing keeps its field.
  auto add = [&r](Operation op) {
    op.keeps = {"selection"};
    r.add(std::move(op));
  };
  add({"smooth.laplacian",
       "Explicit Laplacian smoothing (shrinks the surface)",
       "Laplacian smoothing (Field 1988; Bærentzen et al. 2012, Guide to Computational Geometry "
       "Processing, sec. 9.1)",
       Effect::Reshapes,
       InputKind::Mesh,
       {ParamSpec::integer("iterations", 10, 1, 1000, "Smoothing steps"),
        ParamSpec::number("lambda", 0.5, 0.01, 1.0,
                          "Step size: 1 moves each vertex to its neighbours' mean"),
        ParamSpec::choice(
            "weights", {"uniform", "cotangent"}, "uniform",
            "Uniform averages neighbours; cotangent follows the geometry (mean-curvature flow)"),
        fix_boundary_param(), selection_param()},
       [](Model& m, const ParamValues& p, OpContext& ctx) {
         LaplacianSmoothingParams params{int(p.integer("iterations")), p.number("lambda"),
                                         weights_of(p), scope_of(m.mesh, p)};
         filter_positions(
             m, ctx, [&](HalfedgeMesh& mesh) { smooth_laplacian(mesh, params, ctx.progress); });
       }});

  add({"smooth.taubin",
       "Taubin lambda|mu smoothing: removes noise without shrinking",
       "Taubin 1995, \"A signal processing approach to fair surface design\"",
       Effect::Reshapes,
       InputKind::Mesh,
       {ParamSpec::integer("iterations", 10, 1, 1000, "Pairs of shrinking and inflating steps"),
        ParamSpec::number("lambda", 0.5, 0.01, 1.0, "The shrinking step (positive)"),
        ParamSpec::number("mu", -0.53, -1.5, -0.01, "The inflating step (negative, below -lambda)"),
        ParamSpec::choice("weights", {"uniform", "cotangent"}, "uniform", "Laplacian weights"),
        fix_boundary_param(), selection_param()},
       [](Model& m, const ParamValues& p, OpContext& ctx) {
         TaubinParams params{int(p.integer("iterations")), p.number("lambda"), p.number("mu"),
                             weights_of(p), scope_of(m.mesh, p)};
         filter_positions(m, ctx,
                          [&](HalfedgeMesh& mesh) { smooth_taubin(mesh, params, ctx.progress); });
       }});

  add({"smooth.implicit",
       "Implicit mean-curvature flow: stable for large steps (sparse Cholesky)",
       "Desbrun, Meyer, Schröder and Barr 1999, \"Implicit fairing of irregular meshes using "
       "diffusion and curvature flow\"",
       Effect::Reshapes,
       InputKind::Mesh,
       {ParamSpec::number(
            "time_step", 1.0, 0.001, 100000.0,
            "Time per step in squared mean edge lengths (explicit steps are stable to about 0.5)",
            "squared mean edge lengths"),
        ParamSpec::integer("iterations", 1, 1, 100, "Steps, each rebuilt from the current shape"),
        ParamSpec::boolean("preserve_volume", true,
                           "Rescale a closed mesh after each step to keep its volume"),
        fix_boundary_param(), selection_param()},
       [](Model& m, const ParamValues& p, OpContext& ctx) {
         ImplicitSmoothingParams params{p.number("time_step"), int(p.integer("iterations")),
                                        p.boolean("preserve_volume"), scope_of(m.mesh, p)};
         filter_positions(m, ctx, [&](HalfedgeMesh& mesh) {
           const ImplicitSmoothingReport report = smooth_implicit(mesh, params, ctx.progress);
           ctx.figures["solver"] = report.used_cholesky ? "cholesky" : "conjugate gradients";
           if (!report.used_cholesky) ctx.figures["cg_iterations"] = report.cg_iterations;
         });
       }});

  add({"smooth.bilateral",
       "Bilateral mesh denoising (Fleishman et al. 2003)",
       "Fleishman, Drori and Cohen-Or 2003, \"Bilateral mesh denoising\"",
       Effect::Reshapes,
       InputKind::Mesh,
       {ParamSpec::integer("iterations", 5, 1, 100, "Denoising passes"),
        ParamSpec::number("sigma_c_ratio", 0.0, 0.0, 0.2,
                          "Spatial scale; 0 is 1.5 mean edge lengths",
                          "fraction of the bbox diagonal"),
        ParamSpec::number("sigma_s_ratio", 0.0, 0.0, 0.2,
                          "Height scale; 0 adapts to each neighbourhood's spread",
                          "fraction of the bbox diagonal"),
        fix_boundary_param(), selection_param()},
       [](Model& m, const ParamValues& p, OpContext& ctx) {
         const double diagonal = bounding_box(m.mesh).diagonal();
         BilateralParams params{int(p.integer("iterations")), p.number("sigma_c_ratio") * diagonal,
                                p.number("sigma_s_ratio") * diagonal, scope_of(m.mesh, p)};
         filter_positions(
             m, ctx, [&](HalfedgeMesh& mesh) { denoise_bilateral(mesh, params, ctx.progress); });
       }});

  add({"smooth.normal_filter",
       "Feature-preserving denoising: bilateral normal filtering, then vertex update",
       "Zheng, Fu, Au and Tai 2011, \"Bilateral normal filtering for mesh denoising\"; Sun, Rosin, "
       "Martin and Langbein 2007 (vertex update)",
       Effect::Reshapes,
       InputKind::Mesh,
       {ParamSpec::integer("iterations", 20, 1, 200, "Normal filtering passes"),
        ParamSpec::number(
            "sigma", 0.35, 0.05, 2.0,
            "How different two normals may be and still average (smaller keeps sharper edges)"),
        ParamSpec::integer("vertex_iterations", 20, 0, 200, "Vertex update passes"),
        fix_boundary_param(), selection_param()},
       [](Model& m, const ParamValues& p, OpContext& ctx) {
         NormalFilteringParams params{int(p.integer("iterations")), p.number("sigma"),
                                      int(p.integer("vertex_iterations")), scope_of(m.mesh, p)};
         filter_positions(m, ctx, [&](HalfedgeMesh& mesh) {
           denoise_normal_filtering(mesh, params, ctx.progress);
         });
       }});
}

}  // namespace polylab

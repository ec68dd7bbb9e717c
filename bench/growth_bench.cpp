// Cost growth (issue 19): each kernel, run as users run it (the registry's operation, through
// run_operation), on inputs of three sizes a factor of about 10 and 4 apart. scripts/bench.mjs
// fits the exponent of time against size, natively and in wasm, and flags a kernel that grows
// faster than its method should: an exponent above 1.2 for an O(n log n) method is a bug.
#include <array>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "bench.h"
#include "core/ops/registry.h"
#include "core/registration/rigid_transform.h"
#include "core/samples/samples.h"

namespace polylab::bench {

namespace {

Progress quiet;

enum class Input {
  Mesh,    // a noisy closed torus of about n triangles
  Points,  // n points sampled on a torus, with normals
  Disc,    // an open bumpy grid of about n triangles
};

// Sizes about 10 and 4 apart: up to 4M where the kernel is fast enough, else up to 1M.
constexpr std::array<size_t, 3> kUpTo4M = {100000, 1000000, 4000000};
constexpr std::array<size_t, 3> kUpTo1M = {25000, 250000, 1000000};

struct Kernel {
  const char* name;
  const char* op;
  nlohmann::json params;
  Input input;
  std::array<size_t, 3> sizes;
  /// The exponent the method has: 1 for O(n) and O(n log n) (whose log n adds a few hundredths
  /// over these sizes), 1.5 for sparse factorizations of surface meshes (nested dissection).
  double expected;
};

const Kernel kKernels[] = {
    {"smooth.taubin_10", "smooth.taubin", {{"iterations", 10}}, Input::Mesh, kUpTo4M, 1},
    {"smooth.implicit_1", "smooth.implicit", {}, Input::Mesh, kUpTo4M, 1.5},
    {"curvature.principal", "curvature.principal", {}, Input::Mesh, kUpTo4M, 1},
    {"simplify.qem_10pct",
     "simplify.qem",
     {{"target_ratio", 0.1}, {"track_distance", "off"}},
     Input::Mesh,
     kUpTo4M,
     1},
    {"measure.distance", "measure.distance", {{"reference", "original"}}, Input::Mesh, kUpTo4M, 1},
    {"remesh.isotropic_3",
     "remesh.isotropic",
     {{"iterations", 3}},
     Input::Mesh,
     {30000, 300000, 1200000},
     1},
    {"subdivide.loop_1",
     "subdivide.loop",
     {{"levels", 1}},
     Input::Mesh,
     {30000, 300000, 1000000},
     1},
    {"points.normals", "points.normals", {}, Input::Points, kUpTo4M, 1},
    {"hull.convex", "hull.convex", {}, Input::Points, kUpTo4M, 1},
    {"delaunay.triangulate", "delaunay.triangulate", {}, Input::Points, kUpTo4M, 1},
    {"recon.alpha_shape", "recon.alpha_shape", {}, Input::Points, kUpTo1M, 1},
    {"register.icp",
     "register.icp",
     {{"target", "target"}, {"trim_fraction", 0.2}},
     Input::Points,
     {40000, 400000, 1600000},
     1},
    {"param.harmonic", "param.harmonic", {}, Input::Disc, kUpTo1M, 1.5},
    {"param.lscm", "param.lscm", {}, Input::Disc, kUpTo1M, 1.5},
};

// The input of one kind and size; one kept at a time (the largest take a gigabyte).
const Model& input(Input kind, size_t n) {
  static std::unique_ptr<Model> kept;
  static std::pair<Input, size_t> made{Input::Mesh, 0};
  if (kept && made == std::make_pair(kind, n)) return *kept;
  kept.reset();
  HalfedgeMesh mesh;
  if (kind == Input::Mesh) {
    const int b = std::max(4, int(std::lround(std::sqrt(double(n) / 4))));  // 2 a b = n, a = 2 b
    mesh = make_torus(1.0, 0.4, 2 * b, b);
    add_noise(mesh, {0.001, true, 3});
  } else if (kind == Input::Points) {
    SurfaceSampleParams sample;
    sample.count = n;
    mesh = sample_surface(make_torus(1.0, 0.4, 400, 200), sample);
  } else {
    const int side = std::max(4, int(std::lround(std::sqrt(double(n) / 2))));
    mesh = make_grid(side, side);
    for (Vec3& p : mesh.positions()) p.z() = 0.1 * std::sin(6 * p.x()) * std::cos(5 * p.y());
  }
  kept = std::make_unique<Model>(Model{std::move(mesh), {}});
  made = {kind, n};
  return *kept;
}

// ICP's target: the input moved by a few degrees and a few percent of its size.
const Model& moved_target(const Model& source) {
  static std::unique_ptr<Model> target;
  static const Model* made_from = nullptr;
  if (target && made_from == &source && target->mesh.n_vertices() == source.mesh.n_vertices())
    return *target;
  target = std::make_unique<Model>(source);
  RigidTransform motion;
  const double angle = 3 * M_PI / 180;
  motion.rotation << std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0, 0,
      0, 1;
  motion.translation = Vec3(0.02, -0.01, 0.01);
  transform_mesh(target->mesh, motion);
  made_from = &source;
  return *target;
}

std::string size_text(size_t n) {
  return n % 1000000 == 0 ? std::to_string(n / 1000000) + "M"
         : n >= 1000000   ? std::to_string(n / 100000 / 10.0).substr(0, 3) + "M"
                          : std::to_string(n / 1000) + "k";
}

Model model;
size_t current_size = 0;
nlohmann::json last_figures;

struct GrowthCases {
  GrowthCases() {
    for (const Kernel& k : kKernels)
      for (int s = 0; s < 3; ++s) {
        const size_t n = k.sizes[s];
        Case c;
        c.name = std::string("growth.") + k.name + "/" + size_text(n);
        c.items_unit = k.input == Input::Points ? "points" : "triangles";
        c.repeats = s == 0 ? 5 : s == 1 ? 3 : 2;  // the fit takes the fastest (below)
        c.cold = false;                           // first runs are measured by the fixed-size cases
        c.setup = [&k, n] {
          current_size = n;
          model = input(k.input, n);
        };
        c.run = [&k] {
          const Operation& op = polylab::registry().get(k.op);
          const Model& original = input(k.input, current_size);
          const ModelResolver resolver = [&](const std::string& name) -> const Model& {
            return name == "target" ? moved_target(original) : original;
          };
          const size_t items =
              k.input == Input::Points ? model.mesh.n_vertices() : model.mesh.n_faces();
          last_figures = run_operation(model, op, op.parse(k.params), quiet, &resolver).figures;
          return double(items);
        };
        c.check = [&k] {
          report_figure("expected_exponent", k.expected);
          // Iterative kernels: whether growth comes from each iteration or from more of them.
          if (last_figures.contains("iterations") && last_figures["iterations"].is_number())
            report_figure("iterations", last_figures["iterations"].get<double>());
        };
        registry().push_back(std::move(c));
      }
  }
} growth_cases;

}  // namespace
}  // namespace polylab::bench

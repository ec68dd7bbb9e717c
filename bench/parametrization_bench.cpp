// Each flattening on a 100k-triangle disc (a bumpy, irregular height field), with the flips
// and distortion of its result.
#include <cmath>

#include "bench.h"
#include "core/geometry/random.h"
#include "core/parametrization/arap.h"
#include "core/parametrization/distortion.h"
#include "core/parametrization/fixed_boundary.h"
#include "core/parametrization/lscm.h"
#include "core/samples/samples.h"

namespace polylab::bench {

namespace {

Progress quiet;
std::vector<Vec2> result;

// 224 x 224 cells, 100,352 triangles: jittered in the plane, then lifted onto smooth bumps.
const HalfedgeMesh& disc() {
  static const HalfedgeMesh mesh = [] {
    HalfedgeMesh m = make_grid(224, 224);
    // Polylab's own generator: the standard distributions differ between the native and the
    // WebAssembly standard libraries, which would give the two builds different inputs.
    Random rng(3);
    const double jitter = 0.3 / 224;
    for (VertexId v : m.vertices()) {
      Vec3& p = m.position(v);
      if (!m.is_boundary(v)) {
        const double dx = rng.uniform(-jitter, jitter);  // one by one: the order of a call's
        const double dy = rng.uniform(-jitter, jitter);  // arguments is the compiler's choice
        p += Vec3(dx, dy, 0);
      }
      p.z() = 0.15 * std::sin(7 * p.x()) * std::cos(5 * p.y()) + 0.1 * p.x() * p.y();
    }
    return m;
  }();
  return mesh;
}

void report_distortion() {
  HalfedgeMesh m = disc();
  auto t = m.vertex_property<Vec2>("v:texcoord");
  for (VertexId v : m.vertices()) t[v] = result[v.idx()];
  const DistortionReport d = measure_uv_distortion(m);
  report_figure("flipped", double(d.flipped));
  report_figure("angle_distortion_mean", d.angle_mean);
  report_figure("area_distortion_mean", d.area_mean);
}

Case flattening(const char* name, std::function<std::vector<Vec2>()> flatten) {
  return {name,
          "triangles",
          [flatten] {
            result = flatten();
            return double(disc().n_faces());
          },
          3,
          report_distortion,
          nullptr,
          [] { disc(); }};
}

const Registrar tutte(flattening("param.tutte_100k", [] {
  return flatten_fixed_boundary(disc(), {FlatteningWeights::Uniform, BoundaryShape::Circle}, quiet);
}));
const Registrar mean_value(flattening("param.mean_value_100k", [] {
  return flatten_fixed_boundary(disc(), {FlatteningWeights::MeanValue, BoundaryShape::Circle},
                                quiet);
}));
const Registrar harmonic(flattening("param.harmonic_100k", [] {
  return flatten_fixed_boundary(disc(), {FlatteningWeights::Cotangent, BoundaryShape::Circle},
                                quiet);
}));
const Registrar lscm(flattening("param.lscm_100k", [] { return flatten_lscm(disc(), quiet); }));
const Registrar arap(flattening("param.arap_20it_100k", [] {
  return flatten_arap(disc(), flatten_lscm(disc(), quiet), {20}, quiet);
}));

}  // namespace
}  // namespace polylab::bench

// Quadric simplification of a 1.3M-triangle mesh to 10% and 1% (issue 5's benchmark), with the
// symmetric Hausdorff and RMS error of each result against the input.
#include <cmath>

#include "bench.h"
#include "core/io/io.h"
#include "core/measures/distance.h"
#include "core/mesh/measures.h"
#include "core/samples/samples.h"
#include "core/simplification/qem_simplification.h"

namespace polylab::bench {

// An icosphere of 1,310,720 triangles displaced by smooth bumps: curved everywhere, with
// ridges and valleys at several scales, like a scanned organic shape.
const HalfedgeMesh& bumpy_sphere() {
  static const HalfedgeMesh mesh = [] {
    HalfedgeMesh m = make_icosphere(1.0, 8);
    for (Vec3& p : m.positions()) {
      const double bump = 0.08 * std::sin(6 * p.x()) * std::sin(5 * p.y()) * std::sin(4 * p.z()) +
                          0.02 * std::sin(17 * p.x() + 3 * p.z()) * std::cos(13 * p.y());
      p *= 1 + bump;
    }
    return m;
  }();
  return mesh;
}

// The bunny sample; `polylab_bench --write` also writes it for the npm peers.
const HalfedgeMesh& bunny_mesh() {
  static const HalfedgeMesh mesh = make_bunny();
  return mesh;
}

namespace {

Progress quiet;
HalfedgeMesh result;
const HalfedgeMesh* input = nullptr;

// The copy of the input is made untimed (setup), as the peers' timings exclude theirs.
void copy(const HalfedgeMesh& mesh) {
  input = &mesh;
  result = mesh;
}

void simplify_to(double ratio, DistanceTracking tracking) {
  QemParams params;
  params.target_faces = size_t(ratio * double(result.n_faces()));
  params.track_distance = tracking;
  simplify_qem(result, params, quiet);
  result.garbage_collection();
}

void measure() {
  const DistanceReport d = mesh_distance(result, *input, {200000, 1}, quiet);
  report_figure("faces", double(result.n_faces()));
  report_figure("hausdorff_ratio", d.hausdorff / d.diagonal);
  report_figure("rms_ratio", d.rms / d.diagonal);
}

// A case: `mesh` simplified to `ratio` of its faces, timed, then measured against it.
Case simplify_case(const char* name, const HalfedgeMesh& (*mesh)(), double ratio,
                   DistanceTracking tracking, int repeats) {
  return {name,
          "input triangles",
          [=] {
            simplify_to(ratio, tracking);
            return double(mesh().n_faces());
          },
          repeats,
          measure,
          [=] { copy(mesh()); },
          [=] { mesh(); }};
}

// The default (tracking is off at this size) on the 1M-class input.
const Registrar ten(simplify_case("simplify.qem_10pct_1.3M", bumpy_sphere, 0.1,
                                  DistanceTracking::Auto, 3));
const Registrar one(simplify_case("simplify.qem_1pct_1.3M", bumpy_sphere, 0.01,
                                  DistanceTracking::Auto, 3));

// The bunny at 10%, with the distance tracked (the default at its size) and without.
const Registrar bunny_tracked(simplify_case("simplify.qem_bunny_10pct_tracked", bunny_mesh, 0.1,
                                            DistanceTracking::Auto, 5));
const Registrar bunny_quadric(simplify_case("simplify.qem_bunny_10pct_quadric", bunny_mesh, 0.1,
                                            DistanceTracking::Off, 5));

// What tracking costs at the largest size where it is on by default: a 25,000-face bumpy torus
// to 10%, tracked and not.
const HalfedgeMesh& torus_25k() {
  static const HalfedgeMesh mesh = [] {
    HalfedgeMesh m = make_torus(1.0, 0.4, 125, 100);
    for (Vec3& p : m.positions()) p *= 1 + 0.03 * std::sin(9 * p.x()) * std::sin(7 * p.y());
    return m;
  }();
  return mesh;
}
const Registrar torus_tracked(simplify_case("simplify.qem_25k_10pct_tracked", torus_25k, 0.1,
                                            DistanceTracking::Auto, 3));
const Registrar torus_quadric(simplify_case("simplify.qem_25k_10pct_quadric", torus_25k, 0.1,
                                            DistanceTracking::Off, 3));

}  // namespace

}  // namespace polylab::bench

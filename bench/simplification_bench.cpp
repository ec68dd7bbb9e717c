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

namespace {

Progress quiet;
HalfedgeMesh result;

// The copy of the input is made untimed (setup), as the peers' timings exclude theirs.
void copy_input() {
  result = bumpy_sphere();
}

void simplify_to(double ratio) {
  QemParams params;
  params.target_faces = size_t(ratio * double(result.n_faces()));
  simplify_qem(result, params, quiet);
  result.garbage_collection();
}

void measure() {
  const DistanceReport d = mesh_distance(result, bumpy_sphere(), {200000, 1}, quiet);
  report_figure("faces", double(result.n_faces()));
  report_figure("hausdorff_ratio", d.hausdorff / d.diagonal);
  report_figure("rms_ratio", d.rms / d.diagonal);
}

const Registrar ten({"simplify.qem_10pct_1.3M", "input triangles",
                     [] {
                       simplify_to(0.1);
                       return double(bumpy_sphere().n_faces());
                     },
                     3, measure, copy_input});
const Registrar one({"simplify.qem_1pct_1.3M", "input triangles",
                     [] {
                       simplify_to(0.01);
                       return double(bumpy_sphere().n_faces());
                     },
                     3, measure, copy_input});

}  // namespace
}  // namespace polylab::bench

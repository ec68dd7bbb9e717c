// Smoothing and curvature on a generated 1M-triangle mesh (issue 4's benchmark).
#include "bench.h"
#include "core/curvature/gaussian_curvature.h"
#include "core/curvature/mean_curvature.h"
#include "core/curvature/principal_curvature.h"
#include "core/samples/samples.h"
#include "core/smoothing/implicit_smoothing.h"
#include "core/smoothing/laplacian_smoothing.h"

namespace polylab::bench {
namespace {

// A noisy torus of 1000 x 500 quads split into 1,000,000 triangles.
const HalfedgeMesh& noisy_million() {
  static const HalfedgeMesh mesh = [] {
    HalfedgeMesh m = make_torus(1.0, 0.4, 1000, 500);
    add_noise(m, {0.001, true, 3});
    return m;
  }();
  return mesh;
}

Progress quiet;

const Registrar taubin({"smooth.taubin_50_1M", "triangles",
                        [] {
                          HalfedgeMesh m = noisy_million();
                          smooth_taubin(m, {50, 0.5, -0.53, LaplacianWeights::Uniform, {}}, quiet);
                          return double(m.n_faces());
                        },
                        3},
                       [] { noisy_million(); });
const Registrar implicit({"smooth.implicit_1step_1M", "triangles",
                          [] {
                            HalfedgeMesh m = noisy_million();
                            smooth_implicit(m, {1.0, 1, true, {}}, quiet);
                            return double(m.n_faces());
                          },
                          3},
                         [] { noisy_million(); });
const Registrar curvature({"curvature.mean_gaussian_1M", "triangles",
                           [] {
                             const HalfedgeMesh& m = noisy_million();
                             const auto h = mean_curvature(m, quiet);
                             const auto k = gaussian_curvature(m, quiet);
                             return double(m.n_faces() + 0 * (h.size() + k.values.size()));
                           },
                           3},
                          [] { noisy_million(); });
const Registrar principal({"curvature.principal_1M", "triangles",
                           [] {
                             const HalfedgeMesh& m = noisy_million();
                             return double(m.n_faces() +
                                           0 * principal_curvatures(m, {2}, quiet).k_max.size());
                           },
                           3},
                          [] { noisy_million(); });

}  // namespace
}  // namespace polylab::bench

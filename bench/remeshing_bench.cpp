// Isotropic remeshing at a size a user meets (a 330k-triangle scan), with the quality figures
// of the result.
#include <cmath>

#include "bench.h"
#include "core/measures/quality.h"
#include "core/mesh/measures.h"
#include "core/remeshing/isotropic_remeshing.h"
#include "core/samples/samples.h"

namespace polylab::bench {

namespace {

Progress quiet;
HalfedgeMesh result;

// An icosphere of 327,680 triangles with smooth bumps (the simplification benchmark's shape).
const HalfedgeMesh& bumpy() {
  static const HalfedgeMesh mesh = [] {
    HalfedgeMesh m = make_icosphere(1.0, 7);
    for (Vec3& p : m.positions())
      p *= 1 + 0.08 * std::sin(6 * p.x()) * std::sin(5 * p.y()) * std::sin(4 * p.z());
    return m;
  }();
  return mesh;
}

const Registrar remesh({"remesh.isotropic_330k", "input triangles",
                        [] {
                          IsotropicRemeshParams p;
                          p.target_edge_length = 1.2 * edge_length_stats(result).mean;
                          p.iterations = 5;
                          remesh_isotropic(result, p, quiet);
                          return double(bumpy().n_faces());
                        },
                        1,
                        [] {
                          const QualityReport q = mesh_quality(result);
                          report_figure("faces", double(result.n_faces()));
                          report_figure("valence6", q.interior_valence6);
                          report_figure("min_angle", q.min_angle);
                        },
                        [] { result = bumpy(); }});

}  // namespace
}  // namespace polylab::bench

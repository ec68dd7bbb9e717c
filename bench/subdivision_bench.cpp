// Subdivision at the sizes the literature reports: Loop three times from a 70k-triangle mesh
// (to 4.5M triangles) and Catmull-Clark three times from 50k quads, with the memory the
// process holds afterwards.
#include <cmath>

#include "bench.h"
#include "core/samples/samples.h"
#include "core/subdivision/catmull_clark.h"
#include "core/subdivision/loop.h"

namespace polylab::bench {

namespace {

Progress quiet;
HalfedgeMesh result;

// A bumpy torus, so the schemes have shape to smooth.
HalfedgeMesh bumpy_torus(int major, int minor, bool quads) {
  HalfedgeMesh m = make_torus(1.0, 0.4, major, minor, quads);
  for (Vec3& p : m.positions()) p *= 1 + 0.03 * std::sin(9 * p.x()) * std::sin(7 * p.y());
  return m;
}

const HalfedgeMesh& triangles_70k() {
  static const HalfedgeMesh mesh = bumpy_torus(264, 132, false);  // 69,696 triangles
  return mesh;
}

const HalfedgeMesh& quads_50k() {
  static const HalfedgeMesh mesh = bumpy_torus(250, 200, true);  // 50,000 quads
  return mesh;
}

SubdivisionParams three_levels() {
  SubdivisionParams p;
  p.levels = 3;
  return p;
}

const Registrar loop({"subdivide.loop_70k_x3", "input triangles",
                      [] {
                        result = HalfedgeMesh();
                        result = subdivide_loop(triangles_70k(), three_levels(), quiet);
                        return double(triangles_70k().n_faces());
                      },
                      3,
                      [] {
                        report_figure("faces", double(result.n_faces()));
                        report_figure("memory_mb", memory_mb());
                      }},
                     [] { triangles_70k(); });

const Registrar catmull_clark({"subdivide.catmull_clark_50k_x3", "input quads",
                               [] {
                                 result = HalfedgeMesh();
                                 result =
                                     subdivide_catmull_clark(quads_50k(), three_levels(), quiet);
                                 return double(quads_50k().n_faces());
                               },
                               3,
                               [] {
                                 report_figure("faces", double(result.n_faces()));
                                 report_figure("memory_mb", memory_mb());
                               }},
                              [] { quads_50k(); });

}  // namespace
}  // namespace polylab::bench

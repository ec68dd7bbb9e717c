#include "core/isosurface/analytic_fields.h"

#include <cmath>

#include "core/error.h"

namespace polylab {

namespace {

BoundingBox cube(double half) {
  BoundingBox b;
  b.min = Vec3::Constant(-half);
  b.max = Vec3::Constant(half);
  return b;
}

const std::vector<AnalyticField>& fields() {
  static const std::vector<AnalyticField> all = {
      {"sphere", [](const Vec3& p) { return p.norm() - 1; }, cube(1.3), 2},
      {"torus",
       [](const Vec3& p) {
         // sqrt rather than hypot: IEEE rounds it the same in every libm (glibc's and the wasm
         // build's musl hypot may differ in the last bit), and no coordinate here overflows.
         const double q = std::sqrt(p.x() * p.x() + p.y() * p.y()) - 1;
         return std::sqrt(q * q + p.z() * p.z()) - 0.4;
       },
       cube(1.6), 0},
      // The union of two unit balls whose surfaces touch at the origin: distance-like min.
      {"two_spheres",
       [](const Vec3& p) {
         return std::min((p - Vec3(1, 0, 0)).norm(), (p + Vec3(1, 0, 0)).norm()) - 1;
       },
       [] {
         BoundingBox b;
         b.min = Vec3(-2.3, -1.3, -1.3);
         b.max = Vec3(2.3, 1.3, 1.3);
         return b;
       }(),
       -1},
      // A gyroid sheet (period 2 pi / 3) capped by a ball: max(gyroid, |p| - 2.2).
      {"gyroid",
       [](const Vec3& p) {
         const Vec3 q = 3 * p;
         const double g = std::sin(q.x()) * std::cos(q.y()) + std::sin(q.y()) * std::cos(q.z()) +
                          std::sin(q.z()) * std::cos(q.x());
         return std::max(g, p.norm() - 2.2);
       },
       cube(2.4), -1},
  };
  return all;
}

}  // namespace

const AnalyticField& analytic_field(const std::string& name) {
  for (const AnalyticField& f : fields())
    if (f.name == name) return f;
  throw InputError("unknown field '" + name + "'");
}

std::vector<std::string> analytic_field_names() {
  std::vector<std::string> names;
  for (const AnalyticField& f : fields()) names.push_back(f.name);
  return names;
}

}  // namespace polylab

#include "core/repair/normalize.h"

#include <cmath>

#include "core/mesh/measures.h"

namespace polylab {

NormalizeReport normalize_to_unit_box(HalfedgeMesh& mesh) {
  NormalizeReport report;
  const BoundingBox box = bounding_box(mesh);
  if (box.is_empty()) return report;
  // Halves first, so a box reaching the ends of double precision does not overflow.
  const Vec3 half_min = 0.5 * box.min, half_max = 0.5 * box.max;
  report.center = half_min + half_max;
  const double half_side = (half_max - half_min).maxCoeff();
  report.scale = half_side > 0 && std::isfinite(0.5 / half_side) ? 0.5 / half_side : 1.0;
  for (Vec3& p : mesh.positions()) p = (p - report.center) * report.scale;
  return report;
}

}  // namespace polylab

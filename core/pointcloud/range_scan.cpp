#include "core/pointcloud/range_scan.h"

#include <cmath>

#include "core/geometry/portable_math.h"
#include "core/geometry/random.h"
#include "core/mesh/measures.h"
#include "core/spatial/triangle_bvh.h"

namespace polylab {

HalfedgeMesh simulate_range_scan(const HalfedgeMesh& surface, const RangeScanParams& params,
                                 Progress& progress, RangeScanReport* report) {
  if (surface.n_faces() == 0)
    throw InputError("a range scan needs a surface to scan; this model has no faces");
  if (params.resolution < 2 || params.resolution > 4096)
    throw InputError("the scan resolution must be between 2 and 4096 rays per side");
  const BoundingBox box = bounding_box(surface);
  const Vec3 centre = box.center();
  const double radius = 0.5 * box.diagonal();
  const Vec3 to_centre = centre - params.viewpoint;
  const double distance = to_centre.norm();
  if (!(distance > radius * 1.0001))
    throw InputError(
        "the scanner's viewpoint is inside the model's bounding sphere; place it farther than " +
        std::to_string(radius) + " from the centre");
  // The camera looks at the centre; its square image just covers the bounding sphere.
  const Vec3 forward = to_centre / distance;
  const Vec3 helper = std::abs(forward.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitY();
  const Vec3 right = forward.cross(helper).normalized();
  const Vec3 up = right.cross(forward);
  const double half_extent = std::tan(std::asin(radius / distance));
  const double cos_limit = portable_cos(params.max_incidence_deg * M_PI / 180);

  const TriangleBvh bvh(surface);
  Random rng(params.seed);
  RangeScanReport r;
  HalfedgeMesh cloud;
  const int n = params.resolution;
  for (int row = 0; row < n; ++row) {
    progress.step(double(row) / n, "range scan");
    for (int column = 0; column < n; ++column) {
      ++r.rays;
      const double u = (2.0 * (column + 0.5) / n - 1) * half_extent;
      const double v = (2.0 * (row + 0.5) / n - 1) * half_extent;
      const Vec3 ray = (forward + u * right + v * up).normalized();
      const TriangleBvh::Hit hit = bvh.raycast(params.viewpoint, ray);
      // Draw the random numbers for every ray, hit or not, so that one ray's fate does not
      // depend on the others'.
      const double lost = rng.uniform(), error = rng.normal();
      if (hit.triangle == UINT32_MAX) continue;
      ++r.hits;
      if (std::abs(bvh.triangle_normal(hit.triangle).dot(ray)) < cos_limit) {
        ++r.grazing;
        continue;
      }
      if (lost < params.dropout) {
        ++r.dropped;
        continue;
      }
      cloud.new_vertex(params.viewpoint + (hit.distance + params.noise * error) * ray);
    }
  }
  progress.step(1.0, "range scan");
  if (report) *report = r;
  return cloud;
}

}  // namespace polylab

// ICP on two 40k-point scans of the bunny seen from directions 45 degrees apart (each keeps the
// points facing its scanner), the moving one displaced by 10 degrees and 3% of the size;
// reported with iterations, final RMS and the angle left to the true pose.
#include <Eigen/Geometry>
#include <cmath>

#include "bench.h"
#include "core/mesh/measures.h"
#include "core/pointcloud/point_cloud.h"
#include "core/registration/icp.h"
#include "core/samples/samples.h"

namespace polylab::bench {

namespace {

Progress quiet;

struct ScanPair {
  std::vector<Vec3> source, source_normals;
  std::unique_ptr<IcpTarget> target;
  RigidTransform truth;  // maps the displaced source back into place
  double size = 0;
};

// The points of a dense sample facing `view`, the first `count` of them.
void scan(const HalfedgeMesh& cloud, const Vec3& view, size_t count, std::vector<Vec3>& points,
          std::vector<Vec3>& normals) {
  const auto n = cloud.get_vertex_property<Vec3>("v:normal");
  for (VertexId v : cloud.vertices())
    if (n[v].dot(view) > 0.1 && points.size() < count) {
      points.push_back(cloud.position(v));
      normals.push_back(n[v]);
    }
}

const ScanPair& pair() {
  static const ScanPair p = [] {
    ScanPair s;
    SurfaceSampleParams sample;
    sample.count = 120000;
    const HalfedgeMesh a = sample_surface(make_bunny(), sample);
    sample.seed = 2;
    const HalfedgeMesh b = sample_surface(make_bunny(), sample);
    std::vector<Vec3> tp, tn;
    scan(a, Vec3(0, 0, 1), 40000, tp, tn);
    const double angle = 45 * M_PI / 180;
    scan(b, Vec3(std::sin(angle), 0, std::cos(angle)), 40000, s.source, s.source_normals);
    s.size = bounding_box(a).diagonal();
    RigidTransform motion;
    motion.rotation =
        Eigen::AngleAxisd(10 * M_PI / 180, Vec3(0.2, 1, 0.3).normalized()).toRotationMatrix();
    motion.translation = Vec3(0.03, -0.01, 0.02) * s.size;
    for (Vec3& q : s.source) q = motion.apply(q);
    for (Vec3& q : s.source_normals) q = motion.rotation * q;
    s.truth = motion.inverse();
    s.target = std::make_unique<IcpTarget>(std::move(tp), std::move(tn));
    return s;
  }();
  return p;
}

RigidTransform found;
IcpReport report;

Case icp_case(const char* name, IcpMetric metric) {
  return {name,
          "points",
          [metric] {
            IcpParams params;
            params.metric = metric;
            params.trim_fraction = 0.2;
            params.stopping.tolerance = 1e-5;
            found = icp(pair().source, pair().source_normals, *pair().target, {}, params, quiet,
                        &report);
            return double(pair().source.size());
          },
          5,
          [] {
            report_figure("iterations", report.iterations);
            report_figure("rms_ratio", report.final_rms / pair().size);
            report_figure("degrees_from_truth",
                          found.after(pair().truth.inverse()).rotation_angle_degrees());
          },
          [] { pair(); }};
}

const Registrar point_to_point(icp_case("register.icp_point_to_point_40k",
                                        IcpMetric::PointToPoint));
const Registrar point_to_plane(icp_case("register.icp_point_to_plane_40k",
                                        IcpMetric::PointToPlane));

}  // namespace
}  // namespace polylab::bench

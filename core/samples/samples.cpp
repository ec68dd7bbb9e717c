#include "core/samples/samples.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <unordered_map>

#include "core/error.h"
#include "core/geometry/portable_math.h"
#include "core/geometry/random.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/pointcloud/range_scan.h"
#include "core/samples/teapot.h"

namespace polylab {

namespace samples_data {
extern const size_t kBunnyVertexCount;
extern const size_t kBunnyFaceCount;
extern const float kBunnyPositions[];
extern const uint32_t kBunnyTriangles[];
}  // namespace samples_data

namespace {

constexpr double kPi = 3.14159265358979323846;

void add_quad(PolygonSoup& soup, uint32_t a, uint32_t b, uint32_t c, uint32_t d, bool quads) {
  if (quads) {
    soup.add_face({a, b, c, d});
  } else {
    soup.add_face({a, b, c});
    soup.add_face({a, c, d});
  }
}

HalfedgeMesh build_or_throw(const PolygonSoup& soup) {
  return build_mesh(soup, {NonManifoldPolicy::Reject}).mesh;
}

}  // namespace

HalfedgeMesh make_icosphere(double radius, int subdivisions) {
  if (subdivisions < 0 || subdivisions > 9)
    throw InputError("icosphere subdivisions must be between 0 and 9");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> p = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<uint32_t, 3>> tris = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& q : p) q.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::unordered_map<uint64_t, uint32_t> midpoint;
    auto mid = [&](uint32_t a, uint32_t b) {
      const uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      p.push_back((p[a] + p[b]).normalized());
      return midpoint[key] = uint32_t(p.size() - 1);
    };
    std::vector<std::array<uint32_t, 3>> finer;
    finer.reserve(tris.size() * 4);
    for (const auto& tr : tris) {
      const uint32_t ab = mid(tr[0], tr[1]), bc = mid(tr[1], tr[2]), ca = mid(tr[2], tr[0]);
      finer.push_back({tr[0], ab, ca});
      finer.push_back({tr[1], bc, ab});
      finer.push_back({tr[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    tris.swap(finer);
  }
  PolygonSoup soup;
  soup.positions.reserve(p.size());
  for (const auto& q : p) soup.positions.push_back(radius * q);
  for (const auto& tr : tris) soup.add_face({tr[0], tr[1], tr[2]});
  return build_or_throw(soup);
}

HalfedgeMesh make_torus(double major_radius, double minor_radius, int major_segments,
                        int minor_segments, bool quads) {
  if (major_segments < 3 || minor_segments < 3)
    throw InputError("a torus needs at least 3 segments each way");
  PolygonSoup soup;
  const int n = major_segments, m = minor_segments;
  for (int i = 0; i < n; ++i) {
    const double theta = 2 * kPi * i / n;
    for (int j = 0; j < m; ++j) {
      const double phi = 2 * kPi * j / m;
      const double ring = major_radius + minor_radius * portable_cos(phi);
      soup.positions.emplace_back(ring * portable_cos(theta), ring * portable_sin(theta),
                                  minor_radius * portable_sin(phi));
    }
  }
  auto id = [&](int i, int j) { return uint32_t(((i % n) * m) + (j % m)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j)
      add_quad(soup, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1), quads);
  return build_or_throw(soup);
}

HalfedgeMesh make_cube(double size, int segments, bool quads) {
  if (segments < 1) throw InputError("a cube needs at least 1 segment per side");
  const int n = segments;
  PolygonSoup soup;
  std::unordered_map<uint64_t, uint32_t> lattice;
  auto vertex = [&](int x, int y, int z) {
    const uint64_t key = (uint64_t(x) * (n + 1) + uint64_t(y)) * (n + 1) + uint64_t(z);
    auto it = lattice.find(key);
    if (it != lattice.end()) return it->second;
    soup.positions.emplace_back(size * (double(x) / n - 0.5), size * (double(y) / n - 0.5),
                                size * (double(z) / n - 0.5));
    return lattice[key] = uint32_t(soup.positions.size() - 1);
  };
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int side : {0, n}) {
      for (int u = 0; u < n; ++u)
        for (int v = 0; v < n; ++v) {
          auto corner = [&](int du, int dv) {
            int q[3];
            q[a] = side;
            q[b] = u + du;
            q[c] = v + dv;
            return vertex(q[0], q[1], q[2]);
          };
          // One by one, in this order: corner() numbers new vertices, and the order in which
          // a call's arguments are evaluated differs between compilers (GCC's native build
          // and clang's wasm build numbered the cube's vertices differently).
          const uint32_t c00 = corner(0, 0), c10 = corner(1, 0), c11 = corner(1, 1),
                         c01 = corner(0, 1);
          // (b, c) is counter-clockwise seen from +a; the side at 0 faces -a.
          if (side == n)
            add_quad(soup, c00, c10, c11, c01, quads);
          else
            add_quad(soup, c00, c01, c11, c10, quads);
        }
    }
  }
  return build_or_throw(soup);
}

HalfedgeMesh make_cylinder(double radius, double height, int segments, int rings, bool quads) {
  if (segments < 3 || rings < 1)
    throw InputError("a cylinder needs at least 3 segments and 1 ring");
  PolygonSoup soup;
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * kPi * i / segments;
      soup.positions.emplace_back(radius * portable_cos(a), radius * portable_sin(a),
                                  height * j / rings);
    }
  auto id = [&](int i, int j) { return uint32_t(j * segments + (i % segments)); };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i)
      add_quad(soup, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1), quads);
  return build_or_throw(soup);
}

HalfedgeMesh make_grid(int nx, int ny, double width, double height, bool quads) {
  if (nx < 1 || ny < 1) throw InputError("a grid needs at least one cell each way");
  PolygonSoup soup;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) soup.positions.emplace_back(width * i / nx, height * j / ny, 0.0);
  auto id = [&](int i, int j) { return uint32_t(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      add_quad(soup, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1), quads);
  return build_or_throw(soup);
}

HalfedgeMesh make_bunny() {
  PolygonSoup soup;
  soup.positions.reserve(samples_data::kBunnyVertexCount);
  for (size_t i = 0; i < samples_data::kBunnyVertexCount; ++i)
    soup.positions.emplace_back(samples_data::kBunnyPositions[3 * i],
                                samples_data::kBunnyPositions[3 * i + 1],
                                samples_data::kBunnyPositions[3 * i + 2]);
  for (size_t f = 0; f < samples_data::kBunnyFaceCount; ++f)
    soup.add_face({samples_data::kBunnyTriangles[3 * f], samples_data::kBunnyTriangles[3 * f + 1],
                   samples_data::kBunnyTriangles[3 * f + 2]});
  return build_mesh(soup).mesh;
}

void add_noise(HalfedgeMesh& mesh, const NoiseParams& params) {
  Random rng(params.seed);
  if (params.along_normal) {
    const std::vector<Vec3> normals = vertex_normals(mesh, NormalWeighting::Angle);
    for (VertexId v : mesh.vertices())
      mesh.position(v) += params.sigma * rng.normal() * normals[v.idx()];
  } else {
    for (VertexId v : mesh.vertices()) {
      const double x = rng.normal(), y = rng.normal(), z = rng.normal();
      mesh.position(v) += params.sigma * Vec3(x, y, z);
    }
  }
}

HalfedgeMesh sample_surface(const HalfedgeMesh& mesh, const SurfaceSampleParams& params) {
  // Fan-triangulate every face and sample triangles by area (inverse transform sampling).
  struct Triangle {
    Vec3 a, b, c;
  };
  std::vector<Triangle> tris;
  std::vector<double> cumulative;
  double total = 0;
  for (FaceId f : mesh.faces()) {
    const HalfedgeId h0 = mesh.halfedge(f);
    const Vec3& a = mesh.position(mesh.from_vertex(h0));
    for (HalfedgeId h = mesh.next(h0); mesh.next(h) != h0; h = mesh.next(h)) {
      Triangle t{a, mesh.position(mesh.from_vertex(h)), mesh.position(mesh.to_vertex(h))};
      total += 0.5 * (t.b - t.a).cross(t.c - t.a).norm();
      tris.push_back(t);
      cumulative.push_back(total);
    }
  }
  if (tris.empty() || !(total > 0)) throw InputError("cannot sample a surface with no area");
  HalfedgeMesh cloud;
  cloud.reserve(params.count, 0, 0);
  VertexProperty<Vec3> normals;
  if (params.with_normals) normals = cloud.add_vertex_property<Vec3>("v:normal");
  Random rng(params.seed);
  for (size_t i = 0; i < params.count; ++i) {
    const double pick = rng.uniform() * total;
    size_t t =
        size_t(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    t = std::min(t, tris.size() - 1);
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    const Triangle& tr = tris[t];
    const VertexId p = cloud.new_vertex(tr.a + u * (tr.b - tr.a) + v * (tr.c - tr.a));
    if (normals) normals[p] = (tr.b - tr.a).cross(tr.c - tr.a).normalized();
  }
  return cloud;
}

namespace {

struct SampleMaker {
  SampleInfo info;
  HalfedgeMesh (*make)();
};

HalfedgeMesh sample_sphere() {
  return make_icosphere(1.0, 5);
}
HalfedgeMesh sample_torus() {
  return make_torus(1.0, 0.4, 96, 48);
}
HalfedgeMesh sample_cube() {
  return make_cube(2.0, 20);
}

// A wavy 7 x 7 grid of quads: a control net for spline.surface (two bicubic Bézier patches
// each way, or a B-spline of any degree up to 6).
HalfedgeMesh sample_control_net() {
  HalfedgeMesh net = make_grid(6, 6, 2.0, 2.0, true);
  for (Vec3& p : net.positions()) {
    p -= Vec3(1, 1, 0);
    p.z() = 0.5 * portable_sin(2.2 * p.x()) * portable_cos(1.7 * p.y()) + 0.15 * p.x() * p.y();
  }
  return net;
}

// The Utah teapot's 32 Bézier patches, each its own 4 x 4 sheet of quads (patches that meet
// share border points, but each net is a separate grid for spline.surface), turned y up.
HalfedgeMesh sample_teapot_patches() {
  PolygonSoup soup;
  for (const auto& patch : kTeapotPatches) {
    const uint32_t base = uint32_t(soup.positions.size());
    for (uint16_t index : patch) {
      const auto& p = kTeapotPoints[index - 1];
      soup.positions.emplace_back(p[0], p[2], -p[1]);
    }
    for (uint32_t i = 0; i < 3; ++i)
      for (uint32_t j = 0; j < 3; ++j) {
        const uint32_t a = base + 4 * i + j;
        soup.add_face({a, a + 1, a + 5, a + 4});
      }
  }
  return build_mesh(soup, {NonManifoldPolicy::Reject}).mesh;
}

HalfedgeMesh noisy(HalfedgeMesh mesh) {
  add_noise(mesh, {0.25 * edge_length_stats(mesh).mean, true, 7});
  return mesh;
}
HalfedgeMesh points(const HalfedgeMesh& mesh) {
  return sample_surface(mesh, {20000, false, 11});
}
// One view of a simulated range scanner, 1.5 diagonals away along `direction`, with range noise
// of 0.1% of the diagonal: open, unevenly dense, noisy, without normals, like a real scan.
HalfedgeMesh scanned(const HalfedgeMesh& surface, const Vec3& direction, int resolution) {
  const BoundingBox box = bounding_box(surface);
  RangeScanParams p;
  p.viewpoint = box.center() + 1.5 * box.diagonal() * direction.normalized();
  p.resolution = resolution;
  p.noise = 0.001 * box.diagonal();
  p.seed = 5;
  Progress quiet;
  return simulate_range_scan(surface, p, quiet);
}

const std::vector<SampleMaker>& sample_makers() {
  static const std::vector<SampleMaker> makers = {
      {{"bunny", "Stanford bunny (npm package bunny), 3.7k triangles", false}, make_bunny},
      {{"sphere", "Unit icosphere, 20k triangles", false}, sample_sphere},
      {{"torus", "Torus R = 1, r = 0.4, 9k triangles", false}, sample_torus},
      {{"cube", "Cube with sharp edges, 4.8k triangles", false}, sample_cube},
      {{"control-net", "A wavy 7 x 7 grid of quads, a control net for spline.surface", false},
       sample_control_net},
      {{"teapot-patches",
        "The Utah teapot's 32 bicubic Bézier patches, control nets for spline.surface", false},
       sample_teapot_patches},
      {{"noisy-bunny", "Bunny with normal noise", false}, [] { return noisy(make_bunny()); }},
      {{"noisy-sphere", "Sphere with normal noise", false}, [] { return noisy(sample_sphere()); }},
      {{"noisy-torus", "Torus with normal noise", false}, [] { return noisy(sample_torus()); }},
      {{"noisy-cube", "Cube with normal noise", false}, [] { return noisy(sample_cube()); }},
      {{"points-bunny", "20k points sampled from the bunny", true},
       [] { return points(make_bunny()); }},
      {{"points-sphere", "20k points sampled from the sphere", true},
       [] { return points(sample_sphere()); }},
      {{"points-torus", "20k points sampled from the torus", true},
       [] { return points(sample_torus()); }},
      {{"points-cube", "20k points sampled from the cube", true},
       [] { return points(sample_cube()); }},
      {{"scan-bunny", "One simulated range scan of the bunny, 40k points, noisy, no normals", true},
       [] { return scanned(make_bunny(), Vec3(1, 0.6, 1.4), 440); }},
      {{"scan-torus", "One simulated range scan of the torus, 30k points, noisy, no normals", true},
       [] { return scanned(sample_torus(), Vec3(1, 0.2, 1.1), 360); }},
  };
  return makers;
}

}  // namespace

const std::vector<SampleInfo>& list_samples() {
  static const std::vector<SampleInfo> infos = [] {
    std::vector<SampleInfo> out;
    for (const auto& m : sample_makers()) out.push_back(m.info);
    return out;
  }();
  return infos;
}

HalfedgeMesh make_sample(const std::string& name) {
  for (const auto& m : sample_makers())
    if (m.info.name == name) return m.make();
  std::string known;
  for (const auto& m : sample_makers()) known += (known.empty() ? "" : ", ") + m.info.name;
  throw InputError("unknown sample '" + name + "'; the samples are: " + known);
}

nlohmann::ordered_json samples_json() {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const SampleInfo& s : list_samples())
    out.push_back(
        {{"name", s.name}, {"description", s.description}, {"pointCloud", s.point_cloud}});
  return out;
}

}  // namespace polylab

#include "core/hull/convex_hull_3d.h"

#include <cmath>
#include <tuple>
#include <unordered_map>

#include "core/geometry/predicates.h"

namespace polylab {

namespace {

struct Face {
  uint32_t v[3];
  uint32_t neighbour[3];  // across the edge v[i] -> v[i + 1]
  std::vector<uint32_t> outside;
  Vec3 normal;     // (b - a) x (c - a) in floating point
  Vec3 magnitude;  // its components' terms in absolute value, for the error bound
  bool alive = true;
};

class Quickhull {
 public:
  explicit Quickhull(const std::vector<Vec3>& p) : p_(p) {}

  // Whether point i is strictly above face f, exactly. Most points are decided by the face's
  // normal, computed once, and an error bound (a semi-static filter after Shewchuk's): with
  // u = b - a, v = c - a and w = p - a rounded, the computed normal is off by at most
  // 4.01 eps (|u_y v_z| + |u_z v_y|, ...) per component, and n . w by at most 8.04 eps
  // sum(magnitude_k |w_k|); the test allows 16 eps. What the bound cannot decide, or values so
  // small that rounding is not relative, goes to the exact orient3d.
  bool sees(const Face& f, uint32_t i) const {
    const Vec3 w = p_[i] - p_[f.v[0]];
    const double d = f.normal.dot(w);
    const double scale = f.magnitude.dot(w.cwiseAbs());
    if (scale > 1e-280) {
      const double bound = 1.7763568394002505e-15 * scale;  // 16 * 2^-53
      if (d > bound) return true;
      if (d < -bound) return false;
    }
    return orient3d(p_[f.v[0]], p_[f.v[1]], p_[f.v[2]], p_[i]) < 0;
  }
  double distance(const Face& f, uint32_t i) const { return f.normal.dot(p_[i] - p_[f.v[0]]); }

  uint32_t add_face(uint32_t a, uint32_t b, uint32_t c) {
    Face f;
    f.v[0] = a, f.v[1] = b, f.v[2] = c;
    f.neighbour[0] = f.neighbour[1] = f.neighbour[2] = kNone;
    const Vec3 u = p_[b] - p_[a], v = p_[c] - p_[a];
    f.normal = Vec3(u.y() * v.z() - u.z() * v.y(), u.z() * v.x() - u.x() * v.z(),
                    u.x() * v.y() - u.y() * v.x());
    f.magnitude = Vec3(std::abs(u.y() * v.z()) + std::abs(u.z() * v.y()),
                       std::abs(u.z() * v.x()) + std::abs(u.x() * v.z()),
                       std::abs(u.x() * v.y()) + std::abs(u.y() * v.x()));
    faces_.push_back(std::move(f));
    return uint32_t(faces_.size() - 1);
  }

  // Hands each point to the first of `candidates` that sees it; the others are inside.
  void assign(const std::vector<uint32_t>& points, const std::vector<uint32_t>& candidates) {
    for (uint32_t i : points)
      for (uint32_t f : candidates)
        if (sees(faces_[f], i)) {
          faces_[f].outside.push_back(i);
          break;
        }
  }

  ConvexHull3d run(Progress& progress) {
    ConvexHull3d out;
    const size_t n = p_.size();
    if (n < 4) return out.flat = true, out;
    // A first tetrahedron of extreme points: the lowest point, the one farthest from it, the
    // one farthest from their line, the one farthest from their plane (ties by index), each
    // checked exactly.
    uint32_t a = 0;
    for (uint32_t i = 1; i < n; ++i)
      if (std::tie(p_[i].x(), p_[i].y(), p_[i].z()) < std::tie(p_[a].x(), p_[a].y(), p_[a].z()))
        a = i;
    uint32_t b = kNone;
    double best = 0;
    for (uint32_t i = 0; i < n; ++i) {
      const double d = (p_[i] - p_[a]).squaredNorm();
      if (d > best) best = d, b = i;
    }
    if (b == kNone) return out.flat = true, out;
    auto collinear = [&](uint32_t i) {
      const Vec3 &x = p_[a], &y = p_[b], &z = p_[i];
      return orient2d({x.x(), x.y()}, {y.x(), y.y()}, {z.x(), z.y()}) == 0 &&
             orient2d({x.y(), x.z()}, {y.y(), y.z()}, {z.y(), z.z()}) == 0 &&
             orient2d({x.z(), x.x()}, {y.z(), y.x()}, {z.z(), z.x()}) == 0;
    };
    uint32_t c = kNone;
    best = -1;
    for (uint32_t i = 0; i < n; ++i) {
      const double d = (p_[i] - p_[a]).cross(p_[b] - p_[a]).squaredNorm();
      if (d > best && !collinear(i)) best = d, c = i;
    }
    if (c == kNone) return out.flat = true, out;
    uint32_t d = kNone;
    best = -1;
    const Vec3 normal = (p_[b] - p_[a]).cross(p_[c] - p_[a]);
    for (uint32_t i = 0; i < n; ++i) {
      const double h = std::abs(normal.dot(p_[i] - p_[a]));
      if (h > best && orient3d(p_[a], p_[b], p_[c], p_[i]) != 0) best = h, d = i;
    }
    if (d == kNone) return out.flat = true, out;
    // Faces outward: the fourth point below each.
    if (orient3d(p_[a], p_[b], p_[c], p_[d]) < 0) std::swap(b, c);
    const uint32_t f0 = add_face(a, b, c), f1 = add_face(a, d, b), f2 = add_face(b, d, c),
                   f3 = add_face(c, d, a);
    link_all({f0, f1, f2, f3});
    std::vector<uint32_t> all;
    all.reserve(n);
    for (uint32_t i = 0; i < n; ++i)
      if (i != a && i != b && i != c && i != d) all.push_back(i);
    assign(all, {f0, f1, f2, f3});

    std::vector<uint32_t> stack = {f0, f1, f2, f3}, visible, created, orphans;
    std::vector<std::pair<uint32_t, uint32_t>> horizon;  // (face, edge index) on the hidden side
    std::vector<uint32_t> mark(1024, 0);
    uint32_t round = 0, done = 0;
    while (!stack.empty()) {
      const uint32_t top = stack.back();
      stack.pop_back();
      if (!faces_[top].alive || faces_[top].outside.empty()) continue;
      progress.step(double(done) / double(n), "building the hull");
      // The farthest point outside this face (ties by index).
      uint32_t eye = kNone;
      double far = -1;
      for (uint32_t i : faces_[top].outside) {
        const double h = distance(faces_[top], i);
        if (h > far || (h == far && i < eye)) far = h, eye = i;
      }
      ++done;
      // The faces the eye sees, found from this one across edges; the horizon between them
      // and the rest.
      ++round;
      if (mark.size() < faces_.size()) mark.resize(2 * faces_.size(), 0);
      visible = {top};
      mark[top] = round;
      horizon.clear();
      for (size_t k = 0; k < visible.size(); ++k) {
        const uint32_t f = visible[k];
        for (int e = 0; e < 3; ++e) {
          const uint32_t g = faces_[f].neighbour[e];
          if (mark[g] == round) continue;
          if (sees(faces_[g], eye)) {
            mark[g] = round;
            visible.push_back(g);
          } else {
            horizon.emplace_back(f, uint32_t(e));
          }
        }
      }
      // A new face from every horizon edge to the eye, joined to the hidden face across it
      // and to its two new neighbours.
      created.clear();
      // New faces by the first and the last vertex of their horizon edge.
      std::unordered_map<uint32_t, uint32_t> starting_at, ending_at;
      for (const auto& [f, e] : horizon) {
        const uint32_t u = faces_[f].v[e], w = faces_[f].v[(e + 1) % 3];
        const uint32_t g = faces_[f].neighbour[e];
        const uint32_t h = add_face(u, w, eye);
        faces_[h].neighbour[0] = g;
        Face& hidden = faces_[g];
        for (int k = 0; k < 3; ++k)
          if (hidden.neighbour[k] == f) hidden.neighbour[k] = h;
        starting_at[u] = h;
        ending_at[w] = h;
        created.push_back(h);
      }
      for (uint32_t h : created) {
        Face& f = faces_[h];
        f.neighbour[1] = starting_at.at(f.v[1]);  // edge w -> eye: the face starting at w
        f.neighbour[2] = ending_at.at(f.v[0]);    // edge eye -> u: the face ending at u
      }
      // The removed faces' outside points go to the new faces, or are now inside.
      orphans.clear();
      for (uint32_t f : visible) {
        for (uint32_t i : faces_[f].outside)
          if (i != eye) orphans.push_back(i);
        faces_[f].outside.clear();
        faces_[f].outside.shrink_to_fit();
        faces_[f].alive = false;
      }
      assign(orphans, created);
      for (uint32_t h : created)
        if (!faces_[h].outside.empty()) stack.push_back(h);
    }
    for (const Face& f : faces_)
      if (f.alive) out.triangles.push_back({f.v[0], f.v[1], f.v[2]});
    return out;
  }

 private:
  // Neighbours of faces that share edges, by matching reversed edges.
  void link_all(const std::vector<uint32_t>& fs) {
    for (uint32_t f : fs)
      for (int e = 0; e < 3; ++e)
        for (uint32_t g : fs) {
          if (g == f) continue;
          for (int k = 0; k < 3; ++k)
            if (faces_[g].v[k] == faces_[f].v[(e + 1) % 3] &&
                faces_[g].v[(k + 1) % 3] == faces_[f].v[e])
              faces_[f].neighbour[e] = g;
        }
  }

  const std::vector<Vec3>& p_;
  std::vector<Face> faces_;
};

}  // namespace

ConvexHull3d convex_hull_3d(const std::vector<Vec3>& points, Progress& progress) {
  return Quickhull(points).run(progress);
}

}  // namespace polylab

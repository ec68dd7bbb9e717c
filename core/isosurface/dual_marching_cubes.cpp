#include "core/isosurface/dual_marching_cubes.h"

#include <cmath>
#include <unordered_map>

#include "core/isosurface/cube_contours.h"

namespace polylab {

namespace {

struct Ref {
  int depth;
  uint32_t node;
  int x, y, z;  // integer coordinates at this depth
};

// The two axes other than `a`, in increasing order.
constexpr int kOther[3][2] = {{1, 2}, {0, 2}, {0, 1}};

class DualContourer {
 public:
  DualContourer(const LeafOctree& tree, Progress& progress) : tree_(tree), progress_(progress) {
    const size_t depths = tree.first_child.size();
    offset_.assign(depths + 1, 0);
    for (size_t d = 0; d < depths; ++d) offset_[d + 1] = offset_[d] + tree.first_child[d].size();
    // Which signs occur among the leaves under each node: subtrees of one sign hold no part
    // of the surface, and the procedures skip them.
    signs_.resize(depths);
    for (size_t d = depths; d-- > 0;) {
      signs_[d].assign(tree.first_child[d].size(), 0);
      for (size_t n = 0; n < signs_[d].size(); ++n) {
        const uint32_t first = tree.first_child[d][n];
        if (first == kOctreeLeaf) {
          const float v = tree.value[d][n];
          signs_[d][n] = std::isnan(v) ? 0 : (v < 0 ? 1 : 2);
        } else if (d + 1 < depths) {
          for (uint32_t c = 0; c < 8; ++c) signs_[d][n] |= signs_[d + 1][first + c];
        }
      }
    }
  }

  void run() {
    if (tree_.first_child.empty() || tree_.first_child[0].empty()) return;
    cell(Ref{0, 0, 0, 0, 0});
  }

  PolygonSoup soup;
  size_t cells = 0;

 private:
  bool leaf(const Ref& r) const {
    return tree_.first_child[size_t(r.depth)][r.node] == kOctreeLeaf;
  }
  uint8_t sign(const Ref& r) const { return signs_[size_t(r.depth)][r.node]; }
  // Child c of r, or r itself for a leaf.
  Ref child(const Ref& r, int c) const {
    if (leaf(r)) return r;
    return Ref{r.depth + 1, tree_.first_child[size_t(r.depth)][r.node] + uint32_t(c),
               2 * r.x + (c & 1), 2 * r.y + ((c >> 1) & 1), 2 * r.z + (c >> 2)};
  }
  static int bits(int a, int va, int b, int vb, int c, int vc) {
    return va << a | vb << b | vc << c;
  }

  void cell(const Ref& n) {
    if (leaf(n) || sign(n) != 3) return;
    if (n.depth <= 3) progress_.step(double(n.node) / double(1 << (3 * n.depth)), "extraction");
    Ref c[8];
    for (int i = 0; i < 8; ++i) c[i] = child(n, i);
    for (int i = 0; i < 8; ++i) cell(c[i]);
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < 8; ++i)
        if (!((i >> a) & 1)) face(c[i], c[i | 1 << a], a);
    for (int e = 0; e < 3; ++e) {
      const int pa = kOther[e][0], qa = kOther[e][1];
      for (int s = 0; s < 2; ++s) {
        Ref m[4];
        for (int k = 0; k < 4; ++k) m[k] = c[bits(e, s, pa, k & 1, qa, k >> 1)];
        edge(m, e);
      }
    }
    vertex(c);
  }

  // n0 and n1 share a face perpendicular to axis a, n0 on the low side.
  void face(const Ref& n0, const Ref& n1, int a) {
    if ((leaf(n0) && leaf(n1)) || (sign(n0) | sign(n1)) != 3) return;
    const int ua = kOther[a][0], va = kOther[a][1];
    for (int u = 0; u < 2; ++u)
      for (int v = 0; v < 2; ++v)
        face(child(n0, bits(a, 1, ua, u, va, v)), child(n1, bits(a, 0, ua, u, va, v)), a);
    // The four edges inside the face: along e, at the middle of the other face axis o.
    for (int k = 0; k < 2; ++k) {
      const int e = k == 0 ? ua : va, o = k == 0 ? va : ua;
      const int pa = kOther[e][0];  // the first of the two axes across e (a and o)
      for (int s = 0; s < 2; ++s) {
        Ref m[4];
        for (int i = 0; i < 4; ++i) {
          const int p = i & 1, q = i >> 1;  // sides along pa and qa, which are a and o
          const int side_a = pa == a ? p : q, side_o = pa == a ? q : p;
          m[i] = child(side_a ? n1 : n0, bits(a, 1 - side_a, o, side_o, e, s));
        }
        edge(m, e);
      }
    }
    Ref m[8];
    for (int c = 0; c < 8; ++c) {
      const int side = (c >> a) & 1;
      m[c] = child(side ? n1 : n0, bits(a, 1 - side, ua, (c >> ua) & 1, va, (c >> va) & 1));
    }
    vertex(m);
  }

  // Four nodes around an edge along axis e; n[p + 2q] lies on side p of the first other axis
  // and side q of the second.
  void edge(const Ref n[4], int e) {
    if (leaf(n[0]) && leaf(n[1]) && leaf(n[2]) && leaf(n[3])) return;
    if ((sign(n[0]) | sign(n[1]) | sign(n[2]) | sign(n[3])) != 3) return;
    const int pa = kOther[e][0], qa = kOther[e][1];
    for (int s = 0; s < 2; ++s) {
      Ref m[4];
      for (int i = 0; i < 4; ++i) m[i] = child(n[i], bits(e, s, pa, 1 - (i & 1), qa, 1 - (i >> 1)));
      edge(m, e);
    }
    Ref m[8];
    for (int c = 0; c < 8; ++c) {
      const int p = (c >> pa) & 1, q = (c >> qa) & 1;
      m[c] = child(n[p + 2 * q], bits(e, (c >> e) & 1, pa, 1 - p, qa, 1 - q));
    }
    vertex(m);
  }

  // Eight nodes around a vertex of the octree; n[c] lies on the side c of it.
  void vertex(const Ref n[8]) {
    bool all_leaves = true;
    uint8_t signs = 0;
    for (int c = 0; c < 8; ++c) {
      all_leaves = all_leaves && leaf(n[c]);
      signs |= sign(n[c]);
    }
    if (signs != 3) return;
    if (!all_leaves) {
      Ref m[8];
      for (int c = 0; c < 8; ++c) m[c] = child(n[c], c ^ 7);
      vertex(m);
      return;
    }
    float v[8];
    int inside = 0;
    for (int c = 0; c < 8; ++c) {
      v[c] = tree_.value[size_t(n[c].depth)][n[c].node];
      if (std::isnan(v[c])) return;
      inside |= int(v[c] < 0) << c;
    }
    if (inside == 0 || inside == 255) return;
    ++cells;
    const CubeContour& contour = cube_contour(v, inside);
    uint32_t id[12];
    for (int k = 0; k < contour.count; ++k) {
      const int e = contour.edges[k];
      id[k] =
          crossing(n[kCubeEdge[e][0]], v[kCubeEdge[e][0]], n[kCubeEdge[e][1]], v[kCubeEdge[e][1]]);
    }
    add_contour_triangles(contour, id, soup);
  }

  Vec3 centre(const Ref& r) const {
    const double width = tree_.size / double(1 << r.depth);
    return tree_.origin + width * Vec3(r.x + 0.5, r.y + 0.5, r.z + 0.5);
  }

  // The vertex on the segment between two leaf centres, shared by every cell using it.
  uint32_t crossing(const Ref& a, float va, const Ref& b, float vb) {
    uint64_t ia = offset_[size_t(a.depth)] + a.node, ib = offset_[size_t(b.depth)] + b.node;
    const bool swap = ib < ia;
    if (swap) std::swap(ia, ib);
    auto [it, inserted] =
        vertices_.emplace(ia * offset_.back() + ib, uint32_t(soup.positions.size()));
    if (inserted) {
      // Interpolate from the lower id, so the position does not depend on the cell.
      const Ref& p = swap ? b : a;
      const Ref& q = swap ? a : b;
      const double fp = swap ? vb : va, fq = swap ? va : vb;
      const Vec3 a = centre(p), b = centre(q);
      double t = fp / (fp - fq);
      if (tree_.field) {
        // Regula falsi on the bracket [0, 1] of the segment: the exact field, not its linear
        // interpolation between the centres, decides where the surface crosses.
        double lo = 0, hi = 1, flo = fp, fhi = fq;
        for (int k = 0; k < tree_.refinements; ++k) {
          const double f = tree_.field(a + t * (b - a));
          if (f == 0) break;
          if ((f < 0) == (flo < 0))
            lo = t, flo = f;
          else
            hi = t, fhi = f;
          t = lo + (hi - lo) * flo / (flo - fhi);
        }
      }
      soup.positions.push_back(a + t * (b - a));
    }
    return it->second;
  }

  const LeafOctree& tree_;
  Progress& progress_;
  std::vector<uint64_t> offset_;
  std::vector<std::vector<uint8_t>> signs_;
  std::unordered_map<uint64_t, uint32_t> vertices_;
};

}  // namespace

HalfedgeMesh dual_marching_cubes(const LeafOctree& tree, Progress& progress,
                                 DualMarchingCubesReport* report) {
  if (tree.first_child.size() != tree.value.size())
    throw InputError("dual marching cubes: the octree's depths and values disagree");
  DualContourer contourer(tree, progress);
  contourer.run();
  progress.step(1.0, "extraction");
  BuildResult built = build_mesh(contourer.soup);
  if (report) {
    report->dual_cells = contourer.cells;
    report->build = built.report;
  }
  return std::move(built.mesh);
}

}  // namespace polylab

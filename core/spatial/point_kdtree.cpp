#include "core/spatial/point_kdtree.h"

#include <nanoflann.hpp>

#include "core/parallel/parallel_for.h"

namespace polylab {

// nanoflann's types are the Impl's own rather than in an anonymous namespace: a member of
// internal-linkage type is a warning (-Wsubobject-linkage) once files share a unity build.
struct PointKdTree::Impl {
  struct Cloud {
    std::vector<Vec3> pts;
    size_t kdtree_get_point_count() const { return pts.size(); }
    double kdtree_get_pt(size_t i, size_t d) const { return pts[i][int(d)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>,
                                                   Cloud, 3, uint32_t>;
  std::vector<Vec3> original;  // in the caller's order
  Cloud cloud;                 // the same points in the tree's leaf order
  Tree tree;
  std::vector<uint32_t> to_original;  // leaf order -> caller's index
  explicit Impl(std::vector<Vec3> points)
      : original(std::move(points)),
        cloud{original},
        tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(12)) {
    tree.buildIndex();
    // Store the points in the order the leaves list them, so that a leaf's points are
    // contiguous in memory: random-order queries on a million points ran 4x faster.
    to_original = tree.vAcc;
    for (size_t i = 0; i < to_original.size(); ++i) {
      cloud.pts[i] = original[to_original[i]];
      tree.vAcc[i] = uint32_t(i);
    }
  }
};

PointKdTree::PointKdTree(std::vector<Vec3> points)
    : impl_(std::make_unique<Impl>(std::move(points))) {}
PointKdTree::~PointKdTree() = default;
PointKdTree::PointKdTree(PointKdTree&&) noexcept = default;
PointKdTree& PointKdTree::operator=(PointKdTree&&) noexcept = default;

size_t PointKdTree::size() const {
  return impl_->original.size();
}
const std::vector<Vec3>& PointKdTree::points() const {
  return impl_->original;
}

size_t PointKdTree::knn(const Vec3& q, size_t k, uint32_t* indices,
                        double* squared_distances) const {
  if (k == 0 || size() == 0) return 0;
  const size_t found = impl_->tree.knnSearch(q.data(), k, indices, squared_distances);
  for (size_t i = 0; i < found; ++i) indices[i] = impl_->to_original[indices[i]];
  return found;
}

std::vector<uint32_t> PointKdTree::knn(const Vec3& q, size_t k) const {
  std::vector<uint32_t> indices(k);
  std::vector<double> d(k);
  indices.resize(knn(q, k, indices.data(), d.data()));
  return indices;
}

const std::vector<uint32_t>& PointKdTree::leaf_order() const {
  return impl_->to_original;
}

uint32_t PointKdTree::nearest(const Vec3& q, double* squared_distance) const {
  uint32_t index = 0;
  double d = 0;
  knn(q, 1, &index, &d);
  if (squared_distance) *squared_distance = d;
  return index;
}

namespace {
// nanoflann's result-set interface for one nearest point below a starting bound.
struct NearestBelow {
  double bound;
  uint32_t index = UINT32_MAX;  // in the tree's leaf order; none found below the bound
  bool full() const { return true; }
  double worstDist() const { return bound; }
  bool addPoint(double distance, uint32_t i) {
    if (distance < bound) {
      bound = distance;
      index = i;
    }
    return true;
  }
};
}  // namespace

uint32_t PointKdTree::nearest(const Vec3& q, uint32_t hint, double* squared_distance) const {
  const Vec3& p = impl_->original[hint];
  // Summed as the tree's metric sums, so the hint is never found again below its own value.
  const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
  NearestBelow result{dx * dx + dy * dy + dz * dz};
  impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  *squared_distance = result.bound;
  return result.index == UINT32_MAX ? hint : impl_->to_original[result.index];
}

void PointKdTree::radius(const Vec3& q, double radius, std::vector<uint32_t>& indices,
                         std::vector<double>* squared_distances) const {
  std::vector<std::pair<uint32_t, double>> matches;
  nanoflann::SearchParams params;
  params.sorted = false;
  impl_->tree.radiusSearch(q.data(), radius * radius, matches, params);
  indices.clear();
  for (const auto& m : matches) {
    indices.push_back(impl_->to_original[m.first]);
    if (squared_distances) squared_distances->push_back(m.second);
  }
}

std::vector<uint32_t> self_knn(const PointKdTree& tree, size_t k, Progress* progress) {
  const size_t n = tree.size();
  std::vector<uint32_t> out(n * k);
  // Queries in the tree's leaf order (neighbouring queries after each other: cache friendly),
  // chunks of it in parallel; each point's row is its own.
  parallel_for(
      n, 4096,
      [&](size_t first, size_t last) {
        std::vector<uint32_t> found(k + 1);
        std::vector<double> d(k + 1);
        for (size_t step = first; step < last; ++step) {
          const size_t i = tree.leaf_order()[step];
          const size_t m = tree.knn(tree.points()[i], k + 1, found.data(), d.data());
          size_t w = 0;
          for (size_t j = 0; j < m && w < k; ++j)
            if (found[j] != i) out[i * k + w++] = found[j];
          for (; w < k; ++w) out[i * k + w] = w > 0 ? out[i * k + w - 1] : uint32_t(i);
        }
      },
      progress, "neighbours");
  return out;
}

}  // namespace polylab

#include "core/spatial/point_kdtree.h"

#include <nanoflann.hpp>

namespace polylab {

namespace {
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
}  // namespace

struct PointKdTree::Impl {
  Cloud cloud;
  Tree tree;
  explicit Impl(std::vector<Vec3> points)
      : cloud{std::move(points)}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(12)) {
    tree.buildIndex();
  }
};

PointKdTree::PointKdTree(std::vector<Vec3> points)
    : impl_(std::make_unique<Impl>(std::move(points))) {}
PointKdTree::~PointKdTree() = default;
PointKdTree::PointKdTree(PointKdTree&&) noexcept = default;
PointKdTree& PointKdTree::operator=(PointKdTree&&) noexcept = default;

size_t PointKdTree::size() const { return impl_->cloud.pts.size(); }
const std::vector<Vec3>& PointKdTree::points() const { return impl_->cloud.pts; }

size_t PointKdTree::knn(const Vec3& q, size_t k, uint32_t* indices,
                        double* squared_distances) const {
  if (k == 0 || size() == 0) return 0;
  return impl_->tree.knnSearch(q.data(), k, indices, squared_distances);
}

std::vector<uint32_t> PointKdTree::knn(const Vec3& q, size_t k) const {
  std::vector<uint32_t> indices(k);
  std::vector<double> d(k);
  indices.resize(knn(q, k, indices.data(), d.data()));
  return indices;
}

uint32_t PointKdTree::nearest(const Vec3& q, double* squared_distance) const {
  uint32_t index = 0;
  double d = 0;
  knn(q, 1, &index, &d);
  if (squared_distance) *squared_distance = d;
  return index;
}

void PointKdTree::radius(const Vec3& q, double radius, std::vector<uint32_t>& indices,
                         std::vector<double>* squared_distances) const {
  std::vector<std::pair<uint32_t, double>> matches;
  nanoflann::SearchParams params;
  params.sorted = false;
  impl_->tree.radiusSearch(q.data(), radius * radius, matches, params);
  indices.clear();
  for (const auto& m : matches) {
    indices.push_back(m.first);
    if (squared_distances) squared_distances->push_back(m.second);
  }
}

std::vector<uint32_t> self_knn(const PointKdTree& tree, size_t k) {
  const size_t n = tree.size();
  std::vector<uint32_t> out(n * k);
  std::vector<uint32_t> found(k + 1);
  std::vector<double> d(k + 1);
  for (size_t i = 0; i < n; ++i) {
    const size_t m = tree.knn(tree.points()[i], k + 1, found.data(), d.data());
    size_t w = 0;
    for (size_t j = 0; j < m && w < k; ++j)
      if (found[j] != i) out[i * k + w++] = found[j];
    for (; w < k; ++w) out[i * k + w] = w > 0 ? out[i * k + w - 1] : uint32_t(i);
  }
  return out;
}

}  // namespace polylab

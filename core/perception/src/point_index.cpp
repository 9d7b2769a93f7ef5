#include "sortcell/perception/point_index.hpp"

#include <cmath>
#include <limits>
#include <nanoflann.hpp>

namespace sortcell::perception {

struct PointIndex::Impl {
  // nanoflann's view of the packed points.
  struct Points {
    std::vector<float> xyz;  // the finite points
    std::size_t kdtree_get_point_count() const { return xyz.size() / 3; }
    float kdtree_get_pt(std::size_t i, std::size_t d) const { return xyz[3 * i + d]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Points>,
                                                   Points, 3, std::uint32_t>;
  Points points;
  std::vector<int> cloud_index;  // the k-th packed point is the cloud's cloud_index[k]
  std::unique_ptr<Tree> tree;
};

PointIndex::PointIndex() : impl_(std::make_unique<Impl>()) {}
PointIndex::PointIndex(const Cloud& cloud) : PointIndex() { build(cloud); }
PointIndex::~PointIndex() = default;
PointIndex::PointIndex(PointIndex&&) noexcept = default;
PointIndex& PointIndex::operator=(PointIndex&&) noexcept = default;

void PointIndex::build(const Cloud& cloud) {
  Impl& m = *impl_;
  m.tree.reset();
  m.points.xyz.clear(), m.cloud_index.clear();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    m.points.xyz.insert(m.points.xyz.end(), {p.x, p.y, p.z});
    m.cloud_index.push_back(static_cast<int>(i));
  }
  if (m.cloud_index.empty()) return;
  m.tree = std::make_unique<Impl::Tree>(3, m.points, nanoflann::KDTreeSingleIndexAdaptorParams(10));
}

bool PointIndex::empty() const { return !impl_->tree; }

namespace {
// nanoflann's result set for the nearest point within a bound (inclusive): the bound
// prunes the search as a nearer point found would, so a query with nothing near it
// ends after a few nodes instead of searching the whole tree.
class NearestWithin {
 public:
  explicit NearestWithin(float max_d2)
      : worst_(std::nextafter(max_d2, std::numeric_limits<float>::infinity())) {}
  bool addPoint(float d2, std::uint32_t index) {
    if (d2 < worst_) worst_ = d2, index_ = index, found_ = true;
    return true;
  }
  float worstDist() const { return worst_; }
  bool full() const { return found_; }  // nanoflann's name: whether a point was found
  std::uint32_t index() const { return index_; }

 private:
  float worst_;
  std::uint32_t index_ = 0;
  bool found_ = false;
};
}  // namespace

void PointIndex::nearest(std::vector<float>& queries, std::vector<int>& index,
                         std::vector<float>& d2, float max_d2) const {
  const std::size_t n = queries.size() / 3;
  index.assign(n, -1);
  d2.assign(n, std::numeric_limits<float>::max());
  if (!impl_->tree) return;
  for (std::size_t k = 0; k < n; ++k) {
    NearestWithin nearest(max_d2);
    impl_->tree->findNeighbors(nearest, &queries[3 * k], nanoflann::SearchParams());
    if (nearest.full()) {
      index[k] = impl_->cloud_index[nearest.index()];
      d2[k] = nearest.worstDist();
    }
  }
}

}  // namespace sortcell::perception

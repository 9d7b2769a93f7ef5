#include "nearest_grid.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <limits>

#include "sortcell/scene/cache_file.hpp"

namespace sortcell::global {

namespace {

// Larger grids (a model of metres at millimetre cells) and clouds are left to the k-d tree.
constexpr std::size_t kMaxCells = std::size_t{1} << 22;
constexpr std::size_t kMaxPoints = std::numeric_limits<std::uint16_t>::max();
// Cells are stored in bricks of 4 x 4 x 4, so the cells near a query share cache lines.
constexpr int kBrick = 4;
constexpr std::size_t kBrickCells = std::size_t{kBrick} * kBrick * kBrick;

}  // namespace

NearestGrid::NearestGrid(const Cloud& cloud, float cell, float band) {
  if (cell <= 0) return;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    xyz_.insert(xyz_.end(), {p.x, p.y, p.z});
    cloud_index_.push_back(static_cast<int>(i));
    lo = lo.cwiseMin(p.getVector3fMap().cast<double>());
    hi = hi.cwiseMax(p.getVector3fMap().cast<double>());
  }
  const std::size_t points = cloud_index_.size();
  std::size_t cells = kBrickCells;
  for (int d = 0; d < 3; ++d) {
    origin_[d] = static_cast<float>(lo[d] - band);
    size_[d] = static_cast<int>(std::ceil((hi[d] - lo[d] + 2.0 * band) / cell)) + 1;
    bricks_[d] = (size_[d] + kBrick - 1) / kBrick;
    cells *= static_cast<std::size_t>(bricks_[d]);
  }
  if (points == 0 || cells > kMaxCells || points > kMaxPoints) {
    xyz_.clear(), cloud_index_.clear();
    return;
  }
  inv_cell_ = 1.0f / cell;
  // A cell gets a list when its centre lies within the band; outside the grid's box, a
  // query is farther than the band from the points' bounds. (Float binning moves a
  // query across a cell face by a hair: the slack below.)
  miss_distance_ =
      static_cast<float>(std::max(0.0, band - 0.5 * std::sqrt(3.0) * cell - 1e-3 * cell));
  const auto corner = [&](int d, int i) { return origin_[d] + static_cast<double>(i) * cell; };
  const auto point = [&](std::size_t n) {
    return Eigen::Vector3d(xyz_[3 * n], xyz_[3 * n + 1], xyz_[3 * n + 2]);
  };
  // Visits the nodes (x, y, z) < count at corner + offset cells within `radius` of point n,
  // with their squared distance: a ball, row by row.
  const auto ball = [&](std::size_t n, double radius, double offset, const int count[3],
                        auto&& visit) {
    const Eigen::Vector3d p = point(n);
    const auto range = [&](int d, double half, int& from, int& to) {
      from = std::max(0, static_cast<int>(std::ceil((p[d] - half - origin_[d]) / cell - offset)));
      to = std::min(count[d] - 1,
                    static_cast<int>(std::floor((p[d] + half - origin_[d]) / cell - offset)));
    };
    int z0, z1;
    range(2, radius, z0, z1);
    for (int z = z0; z <= z1; ++z) {
      const double dz = corner(2, z) + offset * cell - p[2], rz2 = radius * radius - dz * dz;
      if (rz2 < 0) continue;
      int y0, y1;
      range(1, std::sqrt(rz2), y0, y1);
      for (int y = y0; y <= y1; ++y) {
        const double dy = corner(1, y) + offset * cell - p[1], ry2 = rz2 - dy * dy;
        if (ry2 < 0) continue;
        int x0, x1;
        range(0, std::sqrt(ry2), x0, x1);
        for (int x = x0; x <= x1; ++x) {
          const double dx = corner(0, x) + offset * cell - p[0];
          visit(x, y, z, dx * dx + dy * dy + dz * dz);
        }
      }
    }
  };

  // The nearest points to the centres of the cells within the band and to their
  // vertices (each within the band plus half a diagonal of some point). A point that one
  // of them beats everywhere in a cell is never the nearest there.
  const double diagonal = std::sqrt(3.0) * cell, slack = 1e-3 * cell;
  const int vertex_count[3] = {size_[0] + 1, size_[1] + 1, size_[2] + 1};
  const auto vertex_at = [&](int x, int y, int z) {
    return (static_cast<std::size_t>(z) * vertex_count[1] + y) * vertex_count[0] + x;
  };
  std::vector<double> centre_d2(cells, INFINITY);
  std::vector<double> vertex_d2(vertex_at(0, 0, vertex_count[2]), INFINITY);
  std::vector<std::uint16_t> centre_nn(cells), vertex_nn(vertex_d2.size());
  for (std::size_t n = 0; n < points; ++n) {
    ball(n, band, 0.5, size_, [&](int x, int y, int z, double e) {
      const std::size_t k = cell_index(x, y, z);
      if (e < centre_d2[k]) centre_d2[k] = e, centre_nn[k] = static_cast<std::uint16_t>(n);
    });
    ball(n, band + 0.5 * diagonal + slack, 0.0, vertex_count, [&](int x, int y, int z, double e) {
      const std::size_t k = vertex_at(x, y, z);
      if (e < vertex_d2[k]) vertex_d2[k] = e, vertex_nn[k] = static_cast<std::uint16_t>(n);
    });
  }
  const auto competitors = [&](int x, int y, int z) {
    std::array<std::uint16_t, 9> o{centre_nn[cell_index(x, y, z)]};
    for (int v = 0; v < 8; ++v)
      o[v + 1] = vertex_nn[vertex_at(x + (v & 1), y + (v >> 1 & 1), z + (v >> 2))];
    return o;
  };

  // Cell k holds p when p is within its reach and no competitor is nearer on the whole
  // cell (its box as float queries are binned into it, slightly widened).
  // A candidate lies within the centre's distance plus the cell's diagonal of the centre
  // (triangle inequality), so within the band plus the diagonal.
  std::vector<double> reach2(cells, -1);
  for (std::size_t k = 0; k < cells; ++k)
    if (std::isfinite(centre_d2[k]))
      reach2[k] = std::pow(std::sqrt(centre_d2[k]) + diagonal + slack, 2);
  std::vector<std::pair<std::uint32_t, std::uint16_t>> pairs;
  for (std::size_t n = 0; n < points; ++n) {
    const Eigen::Vector3d p = point(n);
    ball(n, band + diagonal + slack, 0.5, size_, [&](int x, int y, int z, double e) {
      const std::size_t k = cell_index(x, y, z);
      if (e > reach2[k]) return;
      const Eigen::Vector3d box_lo(corner(0, x) - slack, corner(1, y) - slack,
                                   corner(2, z) - slack);
      const Eigen::Vector3d box_hi = box_lo + Eigen::Vector3d::Constant(cell + 2 * slack);
      for (std::uint16_t o : competitors(x, y, z)) {
        // min over the box of |q - p|^2 - |q - o|^2, linear in q.
        const Eigen::Vector3d po = point(o), w = p - po;
        double f = p.squaredNorm() - po.squaredNorm();
        for (int d = 0; d < 3; ++d) f -= 2 * w[d] * (w[d] > 0 ? box_hi[d] : box_lo[d]);
        if (f > 1e-12) return;
      }
      pairs.emplace_back(static_cast<std::uint32_t>(k), static_cast<std::uint16_t>(n));
    });
  }
  // Counting sort by cell; each list keeps the cloud's order.
  start_.assign(cells + 1, 0);
  for (const auto& [k, n] : pairs) ++start_[k + 1];
  for (std::size_t k = 0; k < cells; ++k) start_[k + 1] += start_[k];
  candidates_.resize(pairs.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (const auto& [k, n] : pairs) candidates_[fill[k]++] = n;
}

std::size_t NearestGrid::cell_index(int x, int y, int z) const {
  const std::size_t brick =
      (static_cast<std::size_t>(z / kBrick) * bricks_[1] + y / kBrick) * bricks_[0] + x / kBrick;
  return brick * kBrickCells +
         static_cast<std::size_t>(((z % kBrick) * kBrick + y % kBrick) * kBrick + x % kBrick);
}

std::ptrdiff_t NearestGrid::cell_of(const float* q) const {
  if (start_.empty()) return -1;
  int at[3];
  for (int d = 0; d < 3; ++d) {
    const float f = (q[d] - origin_[d]) * inv_cell_;
    if (!(f >= 0) || f >= static_cast<float>(size_[d])) return -1;
    at[d] = static_cast<int>(f);
  }
  return static_cast<std::ptrdiff_t>(cell_index(at[0], at[1], at[2]));
}

int NearestGrid::search(std::ptrdiff_t cell, const float* q, float& d2) const {
  if (cell < 0) return -1;
  const auto k = static_cast<std::size_t>(cell);
  int best = -1;
  for (std::uint32_t c = start_[k]; c < start_[k + 1]; ++c) {
    const float* p = &xyz_[3 * std::size_t{candidates_[c]}];
    const float dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
    const float e = dx * dx + dy * dy + dz * dz;
    if (best < 0 || e < d2) best = candidates_[c], d2 = e;
  }
  return best < 0 ? -1 : cloud_index_[best];
}

int NearestGrid::nearest(const float* q, float& d2) const { return search(cell_of(q), q, d2); }

void NearestGrid::nearest(const float* queries, std::size_t n, int* nn, float* d2) const {
  // Two stages ahead of the query answered: kAhead queries ahead its cell's start is
  // fetched, kAhead / 2 ahead its candidate list.
  constexpr std::size_t kAhead = 8, kRing = 16;
  std::array<std::ptrdiff_t, kRing> cells{};
  const auto fetch_start = [&](std::size_t i) {
    const std::ptrdiff_t k = cells[i % kRing] = cell_of(&queries[3 * i]);
    if (k >= 0) __builtin_prefetch(&start_[static_cast<std::size_t>(k)]);
  };
  const auto fetch_list = [&](std::size_t i) {
    const std::ptrdiff_t k = cells[i % kRing];
    if (k >= 0) __builtin_prefetch(candidates_.data() + start_[static_cast<std::size_t>(k)]);
  };
  for (std::size_t i = 0; i < std::min(n, kAhead); ++i) fetch_start(i);
  for (std::size_t i = 0; i < std::min(n, kAhead / 2); ++i) fetch_list(i);
  for (std::size_t i = 0; i < n; ++i) {
    if (i + kAhead < n) fetch_start(i + kAhead);
    if (i + kAhead / 2 < n) fetch_list(i + kAhead / 2);
    nn[i] = search(cells[i % kRing], &queries[3 * i], d2[i]);
  }
}

std::size_t NearestGrid::bytes() const {
  return xyz_.size() * sizeof(float) + cloud_index_.size() * sizeof(int) +
         start_.size() * sizeof(std::uint32_t) + candidates_.size() * sizeof(std::uint16_t);
}

void NearestGrid::save(std::ostream& out) const {
  using scene::cache::put;
  for (int d = 0; d < 3; ++d) put(out, origin_[d]), put(out, size_[d]), put(out, bricks_[d]);
  put(out, inv_cell_), put(out, miss_distance_);
  scene::cache::put_vector(out, xyz_);
  scene::cache::put_vector(out, cloud_index_);
  scene::cache::put_vector(out, start_);
  scene::cache::put_vector(out, candidates_);
}

bool NearestGrid::load(std::istream& in, std::size_t cloud_size) {
  using scene::cache::get;
  using scene::cache::get_vector;
  NearestGrid g;
  for (int d = 0; d < 3; ++d)
    if (!get(in, g.origin_[d]) || !get(in, g.size_[d]) || !get(in, g.bricks_[d])) return false;
  if (!get(in, g.inv_cell_) || !get(in, g.miss_distance_) ||
      !get_vector(in, g.xyz_, 3 * kMaxPoints) || !get_vector(in, g.cloud_index_, kMaxPoints) ||
      !get_vector(in, g.start_, kMaxCells + 1) ||
      !get_vector(in, g.candidates_, std::size_t{1} << 30))
    return false;
  if (g.start_.empty()) {  // a grid that answers nothing (a cloud too large for one)
    if (!g.xyz_.empty() || !g.cloud_index_.empty() || !g.candidates_.empty()) return false;
    *this = NearestGrid();
    return true;
  }
  std::size_t cells = kBrickCells;
  for (int d = 0; d < 3; ++d) {
    if (g.size_[d] < 1 || g.size_[d] > INT_MAX - kBrick ||
        g.bricks_[d] != (g.size_[d] + kBrick - 1) / kBrick ||
        static_cast<std::size_t>(g.bricks_[d]) > kMaxCells / cells)  // no overflow below
      return false;
    cells *= static_cast<std::size_t>(g.bricks_[d]);
  }
  if (!(g.inv_cell_ > 0) || !(g.miss_distance_ >= 0) ||
      g.xyz_.size() != 3 * g.cloud_index_.size() || g.start_.size() != cells + 1 ||
      g.start_.front() != 0 || g.start_.back() != g.candidates_.size() ||
      !std::is_sorted(g.start_.begin(), g.start_.end()))
    return false;
  for (int i : g.cloud_index_)
    if (i < 0 || static_cast<std::size_t>(i) >= cloud_size) return false;
  for (std::uint16_t c : g.candidates_)
    if (c >= g.cloud_index_.size()) return false;
  *this = std::move(g);
  return true;
}

}  // namespace sortcell::global

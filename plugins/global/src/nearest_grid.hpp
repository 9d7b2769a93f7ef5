// Exact nearest model point by table lookup, for the ICP's correspondences: a grid in
// model coordinates whose cells near the surface list the few model points that can be
// nearest to some point of the cell (a k-d tree search visits many more). Queries in
// cells farther from the surface, or outside the grid, are left to the caller (a coarser
// grid, the k-d tree), which miss_distance() tells how far they lie at least.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "sortcell/types.hpp"

namespace sortcell::global {

class NearestGrid {
 public:
  NearestGrid() = default;
  // Cells whose centre lies within `band` of the cloud get candidate lists; `cell` is
  // the cells' edge (m).
  NearestGrid(const Cloud& cloud, float cell, float band);

  // The cloud's index of the point nearest to q (x, y, z) and the squared distance to it,
  // exactly as the k-d tree would give them (ties aside); -1 when q lies outside the band.
  int nearest(const float* q, float& d2) const;
  // The same for n queries (x, y, z each) at once, into nn and d2: the cells of the next
  // queries are fetched while one is answered, so that their cache misses overlap.
  void nearest(const float* queries, std::size_t n, int* nn, float* d2) const;
  // Every point of the cloud lies at least this far from a query nearest() leaves (-1):
  // the band less half a cell's diagonal (0 for an empty grid).
  float miss_distance() const { return miss_distance_; }

  std::size_t bytes() const;

  // The grid as binary (for a cache file), and back: false, the grid unchanged, when the
  // stream does not hold a whole grid for a cloud of `cloud_size` points.
  void save(std::ostream& out) const;
  bool load(std::istream& in, std::size_t cloud_size);

 private:
  std::size_t cell_index(int x, int y, int z) const;  // (x, y, z) < size_
  std::ptrdiff_t cell_of(const float* q) const;       // -1: outside the grid
  int search(std::ptrdiff_t cell, const float* q, float& d2) const;

  float origin_[3] = {0, 0, 0};
  float inv_cell_ = 0;
  float miss_distance_ = 0;
  int size_[3] = {0, 0, 0};
  int bricks_[3] = {0, 0, 0};              // bricks of cells along each axis
  std::vector<float> xyz_;                 // the cloud's finite points, packed
  std::vector<int> cloud_index_;           // the k-th packed point is the cloud's cloud_index_[k]
  std::vector<std::uint32_t> start_;       // cell k lists candidates_[start_[k] .. start_[k + 1])
  std::vector<std::uint16_t> candidates_;  // packed points
};

}  // namespace sortcell::global

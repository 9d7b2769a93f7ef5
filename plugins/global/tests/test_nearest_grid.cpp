// The ICP's nearest-point grid against the exact k-d tree search, on the conformance
// test models: equal distances everywhere the grid answers, and no point nearer than the
// grid's miss distance where it does not; the batched lookup the same as one at a time.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <sstream>
#include <string>

#include "../src/nearest_grid.hpp"
#include "sortcell/conformance/test_models.hpp"
#include "sortcell/perception/point_index.hpp"

using sortcell::global::NearestGrid;

TEST_CASE("the grid's nearest point is the k-d tree's") {
  for (const auto& model :
       {sortcell::conformance::test_apple(), sortcell::conformance::test_banana()}) {
    const sortcell::perception::PointIndex index(*model);
    // Points on, near and away from the surface, and outside the grid.
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::size_t> pick(0, model->size() - 1);
    std::normal_distribution<float> offset(0.0f, 0.006f);
    std::vector<float> queries;
    for (int i = 0; i < 20000; ++i) {
      const auto& p = (*model)[pick(rng)];
      const float spread = i % 10 == 0 ? 5.0f : 1.0f;
      queries.insert(queries.end(), {p.x + spread * offset(rng), p.y + spread * offset(rng),
                                     p.z + spread * offset(rng)});
    }
    std::vector<int> nn;
    std::vector<float> d2;
    index.nearest(queries, nn, d2);
    // The ICP's fine and coarse grids.
    for (const auto& [cell, band] : {std::pair{0.002f, 0.008f}, std::pair{0.006f, 0.020f}}) {
      CAPTURE(cell);
      const NearestGrid grid(*model, cell, band);
      CHECK(grid.bytes() > 0);
      CHECK(grid.miss_distance() > 0.5f * band);
      int answered = 0, missed = 0;
      for (std::size_t i = 0; i < nn.size(); ++i) {
        float e = 0;
        const int k = grid.nearest(&queries[3 * i], e);
        if (k < 0) {
          ++missed;
          CHECK(d2[i] >= grid.miss_distance() * grid.miss_distance());
          continue;
        }
        ++answered;
        CHECK(e == d2[i]);  // ties may name another point at the same distance
        const auto& p = (*model)[static_cast<std::size_t>(k)];
        const float dx = queries[3 * i] - p.x, dy = queries[3 * i + 1] - p.y,
                    dz = queries[3 * i + 2] - p.z;
        CHECK(dx * dx + dy * dy + dz * dz == e);
      }
      CHECK(answered > 8000);  // most queries lie within the band
      CHECK(missed > 100);
      // The batched lookup answers as one query at a time does.
      std::vector<int> batch_nn(nn.size());
      std::vector<float> batch_d2(nn.size());
      grid.nearest(queries.data(), nn.size(), batch_nn.data(), batch_d2.data());
      int differ = 0;
      for (std::size_t i = 0; i < nn.size(); ++i) {
        float e = 0;
        const int k = grid.nearest(&queries[3 * i], e);
        differ += batch_nn[i] != k || (k >= 0 && batch_d2[i] != e);
      }
      CHECK(differ == 0);
    }
  }
}

TEST_CASE("a grid read back from its cache bytes answers as the grid written") {
  const auto model = sortcell::conformance::test_banana();
  const NearestGrid grid(*model, 0.002f, 0.008f);
  std::stringstream bytes;
  grid.save(bytes);
  const std::string saved = bytes.str();

  NearestGrid read;
  std::istringstream in(saved);
  REQUIRE(read.load(in, model->size()));
  CHECK(read.bytes() == grid.bytes());
  CHECK(read.miss_distance() == grid.miss_distance());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> near(-0.01f, 0.01f);
  int differ = 0;
  for (int i = 0; i < 2000; ++i) {
    const auto& p = (*model)[static_cast<std::size_t>(i) % model->size()];
    const float q[3] = {p.x + near(rng), p.y + near(rng), p.z + near(rng)};
    float a = 0, b = 0;
    const int ka = grid.nearest(q, a), kb = read.nearest(q, b);
    differ += ka != kb || (ka >= 0 && a != b);
  }
  CHECK(differ == 0);

  // Bytes that are not a whole grid for this cloud leave the grid as it was.
  NearestGrid refused = read;
  std::istringstream cut(saved.substr(0, saved.size() / 2));
  CHECK_FALSE(refused.load(cut, model->size()));
  std::istringstream smaller_cloud(saved);
  CHECK_FALSE(refused.load(smaller_cloud, 10));  // its points index past 10
  std::string flipped = saved;
  flipped[flipped.size() - 1] = static_cast<char>(0xff);  // a candidate past the points
  flipped[flipped.size() - 2] = static_cast<char>(0xff);
  std::istringstream bad(flipped);
  CHECK_FALSE(refused.load(bad, model->size()));
  std::string huge = saved;  // the first axis: 2^30 cells in 2^28 bricks, consistent but huge
  const std::int32_t size = 1 << 30, bricks = 1 << 28;
  std::memcpy(&huge[4], &size, 4);
  std::memcpy(&huge[8], &bricks, 4);
  std::istringstream too_large(huge);
  CHECK_FALSE(refused.load(too_large, model->size()));
  CHECK(refused.bytes() == grid.bytes());

  // A grid that answers nothing reads back as one.
  const NearestGrid empty(*model, 0.0f, 0.008f);
  std::stringstream empty_bytes;
  empty.save(empty_bytes);
  CHECK(refused.load(empty_bytes, model->size()));
  const auto& p0 = (*model)[0];
  const float on_surface[3] = {p0.x, p0.y, p0.z};
  float e = 0;
  CHECK(refused.nearest(on_surface, e) == -1);
  CHECK(refused.miss_distance() == 0.0f);
}

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>

#include "sortcell/perception/point_index.hpp"

using namespace sortcell;

TEST_CASE("the point index finds the exact nearest point and names it by its cloud index") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  Cloud cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 500; ++i) {
    pcl::PointXYZRGBA p;
    p.x = u(rng), p.y = u(rng), p.z = u(rng);
    if (i % 7 == 0) p.x = p.y = p.z = nan;  // holes of an organised cloud: never returned
    cloud.push_back(p);
  }
  perception::PointIndex index(cloud);
  REQUIRE_FALSE(index.empty());
  std::vector<float> queries;
  for (int k = 0; k < 200; ++k) queries.insert(queries.end(), {u(rng), u(rng), u(rng)});
  std::vector<int> nn;
  std::vector<float> d2;
  index.nearest(queries, nn, d2);
  REQUIRE(nn.size() == 200);
  for (std::size_t k = 0; k < nn.size(); ++k) {
    const Eigen::Vector3f q(queries[3 * k], queries[3 * k + 1], queries[3 * k + 2]);
    int best = -1;
    float best2 = std::numeric_limits<float>::max();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!std::isfinite(cloud[i].x)) continue;
      const float e2 = (cloud[i].getVector3fMap() - q).squaredNorm();
      if (e2 < best2) best2 = e2, best = static_cast<int>(i);
    }
    CHECK(nn[k] == best);
    CHECK(d2[k] == doctest::Approx(best2).epsilon(1e-5));
  }

  // A bound (inclusive) on the squared distance: the same answer where the nearest
  // point lies within it, none where it does not.
  std::vector<int> bounded_nn;
  std::vector<float> bounded_d2;
  int beyond = 0;
  for (std::size_t k = 0; k < nn.size(); ++k) {
    std::vector<float> q(queries.begin() + 3 * k, queries.begin() + 3 * k + 3);
    index.nearest(q, bounded_nn, bounded_d2, d2[k]);
    CHECK(bounded_nn[0] == nn[k]);
    CHECK(bounded_d2[0] == d2[k]);
    index.nearest(q, bounded_nn, bounded_d2, std::nextafter(d2[k], 0.0f));
    CHECK(bounded_nn[0] == -1);
    CHECK(bounded_d2[0] == std::numeric_limits<float>::max());
    beyond += d2[k] > 1e-4f;
  }
  index.nearest(queries, bounded_nn, bounded_d2, 1e-4f);  // within 1 cm
  int none_within = 0;
  for (std::size_t k = 0; k < nn.size(); ++k) {
    CHECK(bounded_nn[k] == (d2[k] <= 1e-4f ? nn[k] : -1));
    none_within += bounded_nn[k] < 0;
  }
  CHECK(none_within == beyond);
  CHECK(beyond > 0);
  CHECK(beyond < 200);

  perception::PointIndex none(Cloud{});
  CHECK(none.empty());
  none.nearest(queries, nn, d2);
  CHECK(nn[0] == -1);
}

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <unordered_set>

#include "scene_fixture.hpp"
#include "sortcell/perception/preprocess.hpp"

using namespace sortcell::perception;

namespace {
const Eigen::Isometry3d kCamera = fixture::looking_down({0.55, 0.0, 0.9});
std::vector<fixture::Sphere> two_fruit() {
  return {{{0.50, 0.10, 0.04}, 0.04, 200, 20, 20}, {{0.62, -0.12, 0.035}, 0.035, 30, 180, 30}};
}
}  // namespace

TEST_CASE("table plane, height filter and organised clusters find two spheres") {
  auto frame = fixture::render(two_fruit(), kCamera);
  auto cloud = to_robot_frame(*frame, kCamera);
  REQUIRE(cloud->height == frame->height);
  const Indices in_area = crop(*cloud, WorkArea{});
  REQUIRE(in_area.size() > 1000);
  auto plane = fit_plane(*cloud, in_area, PlaneOptions{});
  REQUIRE(plane.ok());
  CHECK(plane->coefficients[2] == doctest::Approx(1.0).epsilon(1e-3));
  CHECK(std::abs(plane->coefficients[3]) < 1e-3);
  const Indices objects = above_plane(*cloud, in_area, *plane, 0.005, 0.3);
  const Clusters clusters = organised_clusters(*cloud, objects, ClusterOptions{});
  REQUIRE(clusters.size() == 2);
  CHECK(clusters[0].size() >= clusters[1].size());
  const Clusters euclid = euclidean_clusters(*cloud, objects, ClusterOptions{});
  CHECK(euclid.size() == 2);
  CHECK(cluster(*cloud, objects, ClusterOptions{}).size() == 2);
}

TEST_CASE("overlapping spheres are one organised cluster") {
  std::vector<fixture::Sphere> touching{{{0.50, 0.0, 0.04}, 0.04, 200, 0, 0},
                                        {{0.57, 0.0, 0.04}, 0.04, 200, 0, 0}};
  auto cloud = to_robot_frame(*fixture::render(touching, kCamera), kCamera);
  auto plane = fit_plane(*cloud, finite_points(*cloud), PlaneOptions{});
  REQUIRE(plane.ok());
  const Indices objects = above_plane(*cloud, finite_points(*cloud), *plane, 0.005, 0.3);
  ClusterOptions options;
  options.tolerance = 0.02;  // the test camera's pixels are 7 mm apart on the steep seam
  CHECK(organised_clusters(*cloud, objects, options).size() == 1);
}

TEST_CASE("a far sphere's depth steps part it at a fixed tolerance, not at one grown by range") {
  // 1.5 m away, its depths rounded to 12 mm steps as a triangulating sensor's are there.
  const Eigen::Isometry3d far = fixture::looking_down({0.55, 0.0, 1.5});
  auto frame = fixture::render({{{0.55, 0.0, 0.05}, 0.05, 200, 20, 20}}, far, true, 640, 480, 525);
  for (auto& p : frame->points) {
    if (!std::isfinite(p.z)) continue;
    const float stepped = 0.012f * std::round(p.z / 0.012f);
    p.x *= stepped / p.z, p.y *= stepped / p.z, p.z = stepped;
  }
  auto cloud = to_robot_frame(*frame, far);
  const Indices objects = above_plane(*cloud, finite_points(*cloud), Plane{}, 0.005, 0.3);
  REQUIRE(objects.size() > 300);
  ClusterOptions options;
  options.min_size = 1;
  CHECK(organised_clusters(*cloud, objects, options).size() > 1);
  options.range_tolerance = 0.008;  // 18 mm at 1.5 m
  options.viewpoint = far.translation();
  CHECK(organised_clusters(*cloud, objects, options).size() == 1);
  options.viewpoint = Eigen::Vector3d(0.55, 0.0, 0.5);  // seen as if from 0.4 m: 8 mm again
  CHECK(organised_clusters(*cloud, objects, options).size() > 1);
}

TEST_CASE("overlapping spheres of different colours part by chromaticity, shaded or not") {
  // Red beside yellow; the yellow one half as bright (shading keeps its chromaticity).
  std::vector<fixture::Sphere> touching{{{0.50, 0.0, 0.04}, 0.04, 200, 20, 20},
                                        {{0.57, 0.0, 0.04}, 0.04, 110, 100, 10}};
  auto cloud = to_robot_frame(*fixture::render(touching, kCamera), kCamera);
  auto plane = fit_plane(*cloud, finite_points(*cloud), PlaneOptions{});
  REQUIRE(plane.ok());
  const Indices objects = above_plane(*cloud, finite_points(*cloud), *plane, 0.005, 0.3);
  ClusterOptions options;
  options.tolerance = 0.02;
  REQUIRE(organised_clusters(*cloud, objects, options).size() == 1);  // the test has teeth
  options.chromaticity_tolerance = 0.1;
  const Clusters parted = organised_clusters(*cloud, objects, options);
  REQUIRE(parted.size() == 2);
  for (const auto& part : parted) {
    const auto& first = (*cloud)[part.front()];
    for (int i : part) CHECK(chromaticity_distance((*cloud)[i], first) < 0.1);
  }
  // The same points without their image grid: the k-d tree path parts them too.
  const auto loose = extract(*cloud, objects);
  Indices all(loose->size());
  std::iota(all.begin(), all.end(), 0);
  CHECK(euclidean_clusters(*loose, all, options).size() == 2);
  options.chromaticity_tolerance = 0;
  CHECK(euclidean_clusters(*loose, all, options).size() == 1);
}

TEST_CASE("chromaticity ignores brightness, not hue") {
  pcl::PointXYZRGBA red, dark_red, yellow;
  red.r = 200, red.g = 20, red.b = 20;
  dark_red.r = 100, dark_red.g = 10, dark_red.b = 10;
  yellow.r = 200, yellow.g = 180, yellow.b = 20;
  CHECK(chromaticity_distance(red, dark_red) < 0.01);
  CHECK(chromaticity_distance(red, yellow) > 0.3);
  CHECK(chromaticity_distance(red, red) == 0.0);
}

TEST_CASE("no plane in a box of scattered points; empty input is an error, not a crash") {
  auto cloud = std::make_shared<sortcell::Cloud>();
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.f, 0.3f);
  for (int i = 0; i < 2000; ++i) {
    pcl::PointXYZRGBA p;
    p.x = u(rng), p.y = u(rng), p.z = u(rng);
    cloud->push_back(p);
  }
  PlaneOptions options;
  options.min_inlier_fraction = 0.3;
  CHECK_FALSE(fit_plane(*cloud, finite_points(*cloud), options).ok());
  CHECK_FALSE(fit_plane(*cloud, {}, options).ok());
  CHECK(organised_clusters(*cloud, {}, ClusterOptions{}).empty());
  CHECK(euclidean_clusters(*cloud, {}, ClusterOptions{}).empty());
}

TEST_CASE("voxel grid and outlier removal reduce the points") {
  auto cloud = to_robot_frame(*fixture::render(two_fruit(), kCamera), kCamera);
  const Indices all = finite_points(*cloud);
  auto down = voxel_grid(*cloud, all, 0.02);
  CHECK(down->size() < all.size() / 4);
  CHECK(down->size() > 100);
  auto noisy = extract(*cloud, all);
  pcl::PointXYZRGBA far;
  far.x = 5, far.y = 5, far.z = 5;
  noisy->push_back(far);
  const Indices kept = remove_outliers(*noisy, finite_points(*noisy), 8, 1.0);
  CHECK(std::find(kept.begin(), kept.end(), static_cast<int>(noisy->size() - 1)) == kept.end());
}

TEST_CASE("work area of a cell spans its table") {
  sortcell::CellGeometry cell;
  const WorkArea area = work_area(cell, 0.01, 0.2);
  CHECK(area.min.x() == doctest::Approx(0.25));
  CHECK(area.max.z() == doctest::Approx(0.2));
  CHECK(area.min.z() == doctest::Approx(-0.01));
}

TEST_CASE("to_robot_frame into a kept cloud equals the allocating form, frame after frame") {
  auto frame = fixture::render(two_fruit(), kCamera);
  const auto expected = to_robot_frame(*frame, kCamera);
  sortcell::Cloud kept;
  for (int round = 0; round < 2; ++round) {  // the second round reuses the storage
    to_robot_frame(*frame, kCamera, kept);
    REQUIRE(kept.size() == expected->size());
    CHECK(kept.width == frame->width);
    CHECK(kept.height == frame->height);
    int differ = 0;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      const auto &a = kept[i], &b = (*expected)[i];
      const bool both_nan = std::isnan(a.x) && std::isnan(b.x);
      if (!both_nan && (a.getVector3fMap() - b.getVector3fMap()).norm() > 1e-6f) ++differ;
    }
    CHECK(differ == 0);
  }
}

TEST_CASE(
    "to_robot_frame_and_crop equals to_robot_frame then crop, NaN elsewhere, frame after frame") {
  const WorkArea area{{0.45, -0.2, 0.01}, {0.7, 0.2, 0.3}};  // the fruit, not the whole table
  std::vector<fixture::Sphere> moved = two_fruit();
  moved[0].centre.x() -= 0.08;  // partly out of the area: its old pixels must become NaN
  moved.pop_back();
  CroppedFrame kept;
  for (const auto& spheres : {two_fruit(), moved, two_fruit()}) {
    auto frame = fixture::render(spheres, kCamera);
    const auto expected = to_robot_frame(*frame, kCamera);
    const Indices expected_inside = crop(*expected, area);
    REQUIRE(!expected_inside.empty());
    to_robot_frame_and_crop(*frame, kCamera, area, kept);
    CHECK(kept.inside == expected_inside);
    REQUIRE(kept.positions.size() == kept.inside.size());
    for (std::size_t k = 0; k < kept.inside.size(); ++k)
      CHECK(kept.positions[k] == kept.cloud[kept.inside[k]].getVector3fMap());
    REQUIRE(kept.cloud.size() == expected->size());
    CHECK(kept.cloud.height == frame->height);
    std::size_t next = 0, wrong = 0;
    for (std::size_t i = 0; i < kept.cloud.size(); ++i) {
      const auto& p = kept.cloud[i];
      const bool inside = next < expected_inside.size() && expected_inside[next] == int(i);
      if (inside) {
        ++next;
        if ((p.getVector3fMap() - (*expected)[i].getVector3fMap()).norm() > 1e-6f ||
            p.rgba != (*expected)[i].rgba)
          ++wrong;
      } else if (!std::isnan(p.x) || !std::isnan(p.y) || !std::isnan(p.z)) {
        ++wrong;
      }
    }
    CHECK(wrong == 0);
  }
}

TEST_CASE(
    "the whole-frame work area holds every finite point; plane and height filter agree on both "
    "forms") {
  auto frame = fixture::render(two_fruit(), kCamera);
  const auto moved = to_robot_frame(*frame, kCamera);
  CroppedFrame kept;
  to_robot_frame_and_crop(*frame, kCamera, WorkArea::all(), kept);
  CHECK(kept.inside == finite_points(*moved));
  auto from_cloud = fit_plane(*moved, kept.inside, PlaneOptions{});
  auto from_positions = fit_plane(kept.positions, PlaneOptions{});
  REQUIRE(from_cloud.ok());
  REQUIRE(from_positions.ok());
  CHECK(from_cloud->coefficients == from_positions->coefficients);
  CHECK(above_plane(kept, *from_positions, 0.005, 0.3) ==
        above_plane(*moved, kept.inside, *from_cloud, 0.005, 0.3));
}

namespace {
// A sphere on the grey table, clustered after its depth bled one or two pixels to the
// left and right over its outline, as a stereo camera's matching window bleeds it: those
// table pixels take the nearest sphere pixel's depth on their row and keep the table's
// colour.
struct Bled {
  sortcell::Cloud::Ptr frame;  // camera frame
  Indices cluster, bled;
};
Bled bled_sphere(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Bled out;
  out.frame = fixture::render({{{0.55, 0.0, 0.04}, 0.04, r, g, b}}, kCamera, true, 320, 240, 262.5);
  auto& f = *out.frame;
  const int w = static_cast<int>(f.width), n = static_cast<int>(f.size());
  // Looking straight down, the table lies at depth 0.9 m and the sphere above it.
  const auto sphere = [&](int i) { return i >= 0 && i < n && f[i].z < 0.897f; };
  std::vector<int> source(f.size(), -1);
  for (int i = 0; i < n; ++i)
    for (int shift : {1, 2})
      for (int side : {-1, 1})
        if (!sphere(i) && source[i] < 0 && sphere(i + side * shift) &&
            (i + side * shift) / w == i / w)
          source[i] = i + side * shift;
  for (int i = 0; i < n; ++i) {
    if (source[i] < 0) continue;
    const float scale = f[source[i]].z / f[i].z;
    f[i].x *= scale, f[i].y *= scale, f[i].z = f[source[i]].z;
    out.bled.push_back(i);
  }
  auto cloud = to_robot_frame(f, kCamera);
  const Indices objects = above_plane(*cloud, finite_points(*cloud), Plane{}, 0.005, 0.3);
  const Clusters clusters = organised_clusters(*cloud, objects, ClusterOptions{});
  REQUIRE(clusters.size() == 1);
  out.cluster = clusters.front();
  return out;
}

Indices sorted(Indices v) {
  std::sort(v.begin(), v.end());
  return v;
}
}  // namespace

TEST_CASE("depth bled over an outline is peeled by its colour; the object's own pixels stay") {
  const Bled red = bled_sphere(200, 20, 20);
  REQUIRE(red.bled.size() > 40);
  const std::unordered_set<int> in(red.cluster.begin(), red.cluster.end());
  for (int i : red.bled) REQUIRE(in.count(i));  // they joined the sphere's cluster
  CHECK(sorted(mixed_outline(*red.frame, red.cluster, MixedOutlineOptions{})) == red.bled);

  MixedOutlineOptions one_ring;
  one_ring.rings = 1;
  CHECK(mixed_outline(*red.frame, red.cluster, one_ring).size() < red.bled.size());
  // The table lies at most 8 cm (the sphere's height) behind the outline.
  MixedOutlineOptions deeper;
  deeper.min_step = 0.09;
  CHECK(mixed_outline(*red.frame, red.cluster, deeper).empty());

  // A sphere of the table's colour gives nothing to tell the bled pixels by.
  const Bled grey = bled_sphere(195, 195, 185);
  CHECK(mixed_outline(*grey.frame, grey.cluster, MixedOutlineOptions{}).empty());

  // Without the image grid there is no outline.
  const auto loose = extract(*red.frame, red.cluster);
  Indices all(loose->size());
  std::iota(all.begin(), all.end(), 0);
  CHECK(mixed_outline(*loose, all, MixedOutlineOptions{}).empty());
}

TEST_CASE("beyond an outline, a pixel without a return tells nothing of its colour") {
  // As a renderer writes them: no return, colour black. The outline's pixels darkened
  // to black as well would be nearer it than the sphere's inside in every measure.
  Bled red = bled_sphere(200, 20, 20);
  auto& f = *red.frame;
  const std::unordered_set<int> in(red.cluster.begin(), red.cluster.end());
  for (int i = 0; i < static_cast<int>(f.size()); ++i)
    if (!in.count(i)) {
      f[i].x = f[i].y = f[i].z = std::numeric_limits<float>::quiet_NaN();
      f[i].r = f[i].g = f[i].b = 0;
    }
  for (int i : red.bled) f[i].r = f[i].g = f[i].b = 0;
  CHECK(mixed_outline(f, red.cluster, MixedOutlineOptions{}).empty());
}

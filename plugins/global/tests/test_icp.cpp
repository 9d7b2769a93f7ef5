// The ICP of `global`: a free fit and one turning only about a given axis (an object
// resting on the table), on the conformance test banana; point to plane against point
// to point on a sparsely sampled model; the grids kept in and read from the cache folder;
// a model's missing underside filled.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>
#include <random>
#include <string>

#include "../src/icp.hpp"
#include "sortcell/conformance/test_models.hpp"

using namespace sortcell;
using sortcell::global::IcpOptions;
using sortcell::global::ModelAligner;
using sortcell::global::with_underside;

namespace {
// Every 7th point of the model (an ellipsoid, round about its x axis) moved by
// `moved`: a cluster seen at a pose off the model's.
Cloud cluster(const Cloud& model, const Eigen::Isometry3d& moved) {
  Cloud out;
  for (std::size_t i = 0; i < model.size(); i += 7) {
    auto p = model[i];
    p.getVector3fMap() = (moved * p.getVector3fMap().cast<double>()).cast<float>();
    out.push_back(p);
  }
  return out;
}

// A ball of radius 3 cm resting on the table (centre 3 cm up): its points at least
// `lowest` up, spread evenly over the sphere.
Cloud ball_above(double lowest) {
  Cloud out;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    // A Fibonacci sphere: even heights, each point turned by the golden angle.
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), a = i * 2.399963;
    pcl::PointXYZRGBA p;
    p.getVector3fMap() = Eigen::Vector3f(static_cast<float>(0.03 * r * std::cos(a)),
                                         static_cast<float>(0.03 * r * std::sin(a)),
                                         static_cast<float>(0.03 + 0.03 * z));
    if (p.z >= lowest) out.push_back(p);
  }
  return out;
}

double angle_deg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180 / M_PI; }
}  // namespace

TEST_CASE("turning about an axis: the yaw and shift are undone, nothing else turns") {
  const auto model = conformance::test_banana();
  const ModelAligner aligner(model);
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.linear() = Eigen::AngleAxisd(8 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  moved.translation() = Eigen::Vector3d(0.002, -0.001, 0.0015);
  for (bool point_to_plane : {false, true}) {
    CAPTURE(point_to_plane);
    IcpOptions about_z;
    about_z.iterations = 30;
    about_z.axis = Eigen::Vector3d::UnitZ();
    about_z.point_to_plane = point_to_plane;
    const auto r = aligner.align(cluster(*model, moved), about_z);
    const Eigen::Isometry3d residual = r.transform * moved;  // identity when undone
    CHECK(angle_deg(residual.linear()) < 0.2);
    CHECK(residual.translation().norm() < 3e-4);
    CHECK(r.inlier_fraction > 0.99);
    // The fit's rotation is about z only, to rounding.
    CHECK((r.transform.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm() <
          1e-9);
  }
}

TEST_CASE("a tilt is kept out of the axis fit and recovered by the free one") {
  const auto model = conformance::test_banana();
  const ModelAligner aligner(model);
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.linear() = (Eigen::AngleAxisd(6 * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitY()))
                       .toRotationMatrix();
  const Cloud seen = cluster(*model, moved);
  IcpOptions free;
  free.iterations = 30;
  IcpOptions about_z = free;
  about_z.axis = Eigen::Vector3d::UnitZ();
  const auto f = aligner.align(seen, free);
  const auto a = aligner.align(seen, about_z);
  CHECK(angle_deg((f.transform * moved).linear()) < 0.5);
  CHECK((a.transform.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm() < 1e-9);
  CHECK(a.rms > f.rms);  // the tilt it may not undo shows in its residual
}

TEST_CASE("point to plane: a sparsely sampled model does not hold the fit on its samples") {
  // The model keeps an eighth of the points, drawn at random (about 5 mm apart; every
  // 8th point of the lattice would lie on a few spiral lines); the cluster is the dense
  // surface's upper half, shifted by 3 mm and turned by 4 deg. Point to point snaps the
  // cluster onto the model's few samples; point to plane slides along their tangent
  // planes toward where the surfaces meet (measured: 2.1 mm and 4.6 deg left against
  // 0.7 mm and 2.0 deg after 8 iterations).
  const auto dense = conformance::test_banana();
  auto sparse = std::make_shared<Cloud>();
  std::vector<std::size_t> order(dense->size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(1));
  for (std::size_t k = 0; k < order.size() / 8; ++k) sparse->push_back((*dense)[order[k]]);
  const ModelAligner aligner(sparse);
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.linear() = Eigen::AngleAxisd(4 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  moved.translation() = Eigen::Vector3d(0.002, 0.002, 0.001);
  Cloud seen;
  for (std::size_t i = 3; i < dense->size(); i += 3)
    if ((*dense)[i].z > 0.02) {
      auto p = (*dense)[i];
      p.getVector3fMap() = (moved * p.getVector3fMap().cast<double>()).cast<float>();
      seen.push_back(p);
    }
  IcpOptions point;
  point.iterations = 8;
  IcpOptions plane = point;
  plane.point_to_plane = true;
  const auto p = aligner.align(seen, point), q = aligner.align(seen, plane);
  const double point_error = (p.transform * moved).translation().norm();
  const double plane_error = (q.transform * moved).translation().norm();
  MESSAGE("translation error: point to point ", point_error, " m, point to plane ", plane_error,
          " m");
  CHECK(plane_error < 1e-3);
  CHECK(plane_error < 0.5 * point_error);
  CHECK(angle_deg((q.transform * moved).linear()) < angle_deg((p.transform * moved).linear()));
  CHECK(q.inlier_fraction > 0.99);
}

TEST_CASE("the nearest-point grids are kept in the cache folder and read back") {
  const auto model = conformance::test_banana();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sortcell-grids-" + std::to_string(std::random_device{}()));
  std::filesystem::remove_all(dir);
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation() = Eigen::Vector3d(0.003, 0.002, -0.001);
  IcpOptions options;
  options.point_to_plane = true;
  const Cloud seen = cluster(*model, moved);
  const auto fit = [&] { return ModelAligner(model, dir).align(seen, options).transform; };
  const auto grid_files = [&] {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir / "global"))
      files.push_back(e.path());
    return files;
  };

  const Eigen::Isometry3d built = fit();
  const auto files = grid_files();
  REQUIRE(files.size() == 1);
  CHECK(files[0].filename().string().rfind("grids-", 0) == 0);
  const auto size = std::filesystem::file_size(files[0]);
  CHECK(fit().isApprox(built, 0));  // read from the file: the same fit, exactly

  // A file cut short, or with a byte changed, is not read: the grids are built and the
  // file written whole again.
  const auto contents = [&] {
    std::ifstream in(files[0], std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string whole = contents();
  std::filesystem::resize_file(files[0], size / 2);
  CHECK(fit().isApprox(built, 0));
  CHECK(grid_files().size() == 1);
  CHECK(contents() == whole);
  {
    std::fstream f(files[0], std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(static_cast<std::streamoff>(size / 3));
    f.put(static_cast<char>(whole[size / 3] ^ 0x10));
  }
  CHECK(contents() != whole);
  CHECK(fit().isApprox(built, 0));
  CHECK(contents() == whole);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a model without its underside: its top mirrored fills it, nothing else moves") {
  const Cloud seen = ball_above(0.02);  // as cameras above a table build it
  const auto whole = with_underside(seen, 0.0);
  REQUIRE(whole->size() > seen.size());
  CHECK(std::equal(seen.begin(), seen.end(), whole->begin(), [](const auto& a, const auto& b) {
    return a.getVector3fMap() == b.getVector3fMap();
  }));
  double lowest = 1, highest = 0, off_surface = 0;
  for (std::size_t i = seen.size(); i < whole->size(); ++i) {
    const Eigen::Vector3d p = (*whole)[i].getVector3fMap().cast<double>();
    lowest = std::min(lowest, p.z()), highest = std::max(highest, p.z());
    off_surface = std::max(off_surface, std::abs((p - Eigen::Vector3d(0, 0, 0.03)).norm() - 0.03));
  }
  CHECK(lowest < 0.001);      // down to the table
  CHECK(highest < 0.02);      // only where the model had nothing
  CHECK(off_surface < 1e-4);  // mirrored about the ball's middle: on it within 0.1 mm
  const Cloud full = ball_above(-1);
  CHECK(with_underside(full, 0.0)->size() == full.size());  // an underside already there stays
}

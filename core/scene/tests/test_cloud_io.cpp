#include <doctest/doctest.h>

#include <cmath>
#include <fstream>

#include <pcl/io/pcd_io.h>

#include "sortcell/scene/cloud_io.hpp"
#include "test_support.hpp"

using namespace sortcell;
using scene_test::shared_data;
using scene_test::TempDir;
using scene_test::write_text;

namespace {

Cloud small_organised() {
  Cloud c(4, 3);
  for (std::uint32_t v = 0; v < 3; ++v) {
    for (std::uint32_t u = 0; u < 4; ++u) {
      auto& p = c.at(u, v);
      p.x = 0.01f * u;
      p.y = 0.02f * v;
      p.z = 1.0f + 0.001f * (u + v);
      p.r = static_cast<std::uint8_t>(10 * u);
      p.g = static_cast<std::uint8_t>(20 * v);
      p.b = 200;
      p.a = 255;
    }
  }
  c.at(1, 1).x = c.at(1, 1).y = c.at(1, 1).z = std::numeric_limits<float>::quiet_NaN();
  c.is_dense = false;
  return c;
}

}  // namespace

TEST_CASE("clouds: binary save and load keeps organisation, NaN and colour") {
  TempDir dir;
  const Cloud c = small_organised();
  REQUIRE(scene::save_cloud_binary(dir / "c.pcd", c).ok());
  auto back = scene::load_cloud(dir / "c.pcd");
  REQUIRE_MESSAGE(back.ok(), back.message());
  const Cloud& b = **back;
  CHECK(b.width == 4);
  CHECK(b.height == 3);
  CHECK_FALSE(b.is_dense);
  CHECK(scene::count_finite(b) == 11);
  CHECK(std::isnan(b.at(1, 1).z));
  CHECK(b.at(3, 2).x == c.at(3, 2).x);
  CHECK(b.at(3, 2).z == c.at(3, 2).z);
  CHECK(b.at(3, 2).r == 30);
  CHECK(b.at(3, 2).g == 40);
  CHECK(b.at(3, 2).b == 200);
  const std::string head = scene_test::read_text(dir / "c.pcd").substr(0, 200);
  CHECK(head.find("FIELDS x y z rgba") != std::string::npos);
  CHECK(head.find("DATA binary") != std::string::npos);
}

TEST_CASE("clouds: ascii XYZ, XYZRGB (float rgb) and alpha 0 all load with colour") {
  TempDir dir;
  write_text(dir / "xyz.pcd",
             "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
             "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n0 0 1\n0.5 0 1\n");
  auto xyz = scene::load_cloud(dir / "xyz.pcd");
  REQUIRE_MESSAGE(xyz.ok(), xyz.message());
  CHECK((*xyz)->size() == 2);
  CHECK((*xyz)->points[1].x == 0.5f);
  // rgba as an integer with alpha 0: the colour must still come through.
  const std::uint32_t colour = (0u << 24) | (255u << 16) | (128u << 8) | 1u;  // a=0 r=255 g=128 b=1
  write_text(dir / "rgba.pcd",
             "VERSION 0.7\nFIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
             "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n0.1 0.2 0.3 " +
                 std::to_string(colour) + "\n");
  auto rgba = scene::load_cloud(dir / "rgba.pcd");
  REQUIRE_MESSAGE(rgba.ok(), rgba.message());
  const auto& p = (*rgba)->points[0];
  CHECK(p.r == 255);
  CHECK(p.g == 128);
  CHECK(p.b == 1);
  CHECK(p.a == 255);
  // PLY with uchar colour channels.
  write_text(dir / "c.ply",
             "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
             "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
             "end_header\n0 0 0 10 20 30\n1 2 3 40 50 60\n");
  auto ply = scene::load_cloud(dir / "c.ply");
  REQUIRE_MESSAGE(ply.ok(), ply.message());
  REQUIRE((*ply)->size() == 2);
  CHECK((*ply)->points[1].z == 3.0f);
  CHECK((*ply)->points[1].g == 50);
  CHECK((*ply)->points[1].a == 255);
}

TEST_CASE("clouds: bad files give one error naming the file") {
  TempDir dir;
  REQUIRE(scene::save_cloud_binary(dir / "good.pcd", small_organised()).ok());
  const std::string good = scene_test::read_text(dir / "good.pcd");
  write_text(dir / "truncated.pcd", good.substr(0, good.size() - 40));
  write_text(dir / "text.pcd", "hello, I am not a point cloud\n");
  write_text(dir / "empty.pcd", "");
  write_text(dir / "nofinite.pcd",
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
             "POINTS 1\nDATA ascii\nnan nan nan\n");
  write_text(dir / "noxyz.pcd",
             "VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
             "POINTS 1\nDATA ascii\n1 2 3\n");
  write_text(dir / "zero.pcd",
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
             "POINTS 0\nDATA binary\n");
  write_text(dir / "zero.ply",
             "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
             "property float z\nend_header\n");
  write_text(dir / "short_ascii.pcd",
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
             "POINTS 3\nDATA ascii\n1 2 3\n");
  struct Case {
    const char* file;
    const char* expect;
  } cases[] = {
      {"truncated.pcd", "truncated"}, {"text.pcd", "not a PCD or PLY file"},
      {"empty.pcd", "the file is empty"}, {"nofinite.pcd", "no finite point"},
      {"noxyz.pcd", "no usable x, y, z fields (fields: a b c)"},
      {"short_ascii.pcd", "truncated"}, {"missing.pcd", "no such file"},
      {"zero.pcd", "the cloud is empty"}, {"zero.ply", "empty"},
  };
  for (const auto& c : cases) {
    auto r = scene::load_cloud(dir / c.file);
    REQUIRE_FALSE(r.ok());
    CAPTURE(r.message());
    CHECK(r.message().rfind((dir / c.file).string() + ": error: ", 0) == 0);
    CHECK(r.message().find(c.expect) != std::string::npos);
    CHECK(r.message().find('\n') == std::string::npos);
  }
  CHECK_FALSE(scene::save_cloud_binary(dir / "e.pcd", Cloud()).ok());
}

TEST_CASE("clouds: the real PCL milk scene and OSD scenes load with the right counts") {
  const auto milk = shared_data() / "pcl" / "milk_cartoon_all_small_clorox.pcd";
  if (!std::filesystem::exists(milk)) {
    MESSAGE("shared data missing, skipped: " << milk);
    return;
  }
  auto scene_cloud = scene::load_cloud(milk);
  REQUIRE_MESSAGE(scene_cloud.ok(), scene_cloud.message());
  CHECK((*scene_cloud)->width == 640);
  CHECK((*scene_cloud)->height == 480);
  CHECK(scene::count_finite(**scene_cloud) == 241407);
  // Colour survives (the scene is not black).
  std::size_t coloured = 0;
  for (const auto& p : **scene_cloud) coloured += (p.r | p.g | p.b) != 0;
  CHECK(coloured > 200000);

  // OSD: FIELDS label x y z rgba, binary_compressed, most organised 640x480 (test43 is
  // not). The reference comes from PCL's own typed reader.
  for (const char* name : {"test31.pcd", "test43.pcd", "test60.pcd"}) {
    const auto file = shared_data() / "osd_mosd" / name;
    auto c = scene::load_cloud(file);
    REQUIRE_MESSAGE(c.ok(), c.message());
    pcl::PointCloud<pcl::PointXYZ> reference;
    REQUIRE(pcl::io::loadPCDFile(file.string(), reference) == 0);
    CHECK((*c)->width == reference.width);
    CHECK((*c)->height == reference.height);
    if (std::string(name) != "test43.pcd") CHECK((*c)->height == 480);
    std::size_t expected = 0;
    for (const auto& p : reference) expected += std::isfinite(p.z);
    CHECK(expected > 150000);
    CHECK(scene::count_finite(**c) == expected);
    MESSAGE(std::string(name) << ": " << expected << " finite points");
  }
}

TEST_CASE("clouds: to_robot_frame applies T_robot_camera and keeps NaN") {
  Camera camera;
  camera.T_robot_camera = Eigen::Translation3d(1, 2, 3) *
                          Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  const Cloud c = small_organised();
  auto r = scene::to_robot_frame(c, camera);
  CHECK(r->width == 4);
  CHECK(std::isnan(r->at(1, 1).x));
  const Eigen::Vector3d expect = camera.T_robot_camera * c.at(2, 1).getVector3fMap().cast<double>();
  CHECK(r->at(2, 1).getVector3fMap().cast<double>().isApprox(expect, 1e-6));
}

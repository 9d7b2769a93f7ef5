// The generic and the Recogniser contract on the `global` plugin, with a library
// of two procedural models written to a temporary folder.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "sortcell/conformance/plugin_contract.hpp"
#include "sortcell/conformance/recogniser_contract.hpp"
#include "sortcell/scene/model_library.hpp"

namespace {

// An ellipsoid with semi-axes a, b, c, bottom at z = 0, in one colour.
sortcell::Cloud::Ptr ellipsoid(double a, double b, double c, std::uint8_t r, std::uint8_t g,
                               std::uint8_t bl) {
  auto cloud = std::make_shared<sortcell::Cloud>();
  const int n = 6000;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, rr = std::sqrt(1 - z * z);
    pcl::PointXYZRGBA p;
    p.x = static_cast<float>(a * rr * std::cos(golden * i));
    p.y = static_cast<float>(b * rr * std::sin(golden * i));
    p.z = static_cast<float>(c * z + c);
    p.r = r, p.g = g, p.b = bl, p.a = 255;
    cloud->push_back(p);
  }
  return cloud;
}

std::filesystem::path library_dir() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("sortcell-global-contract-" + std::to_string(::getpid()));
    auto write = [&](const std::string& id, const std::string& name, const std::string& colour,
                     sortcell::Cloud::Ptr cloud, bool symmetric) {
      sortcell::scene::ObjectModel m;
      m.id = id, m.category = "fruit", m.name = name, m.colour = colour, m.shape = "sphere";
      m.symmetric = symmetric;
      m.cloud = cloud;
      const auto [extents, centre] = sortcell::scene::bounding_box(*cloud);
      m.extents = extents, m.box_centre = centre;
      REQUIRE(sortcell::scene::write_model(m, d / id).ok());
    };
    write("red_ball", "apple", "red", ellipsoid(0.04, 0.04, 0.036, 200, 30, 30), true);
    write("green_rod", "banana", "green", ellipsoid(0.09, 0.02, 0.02, 60, 180, 40), false);
    return d;
  }();
  return dir;
}

struct GlobalTraits {
  using Interface = sortcell::Recogniser;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static std::string recognition_params() {
    return "{models: '" + library_dir().string() + "', views: 24}";
  }
  static std::string valid_params() { return recognition_params(); }
  static std::vector<std::string> invalid_params() {
    return {"{}",  // models is required
            "{models: '/no/such/folder'}",
            "{models: '" + library_dir().string() + "', descriptor: shot}",
            "{models: '" + library_dir().string() + "', cluster_tolerance: -1}",
            "{models: '" + library_dir().string() + "', scales: []}"};
  }
  static bool exercise(sortcell::Recogniser& r, sortcell::conformance::TestEnvironment&) {
    sortcell::Frame frame = sortcell::conformance::make_frame(
        sortcell::conformance::render_frame(nullptr, {}, true), "table");
    return r.recognise(frame).ok();
  }
  static sortcell::Cloud::Ptr model_cloud() { return ellipsoid(0.04, 0.04, 0.036, 200, 30, 30); }
  static std::string model_name() { return "apple"; }
  static double position_tolerance() { return 0.005; }
};

}  // namespace

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, GlobalTraits);
TEST_CASE_TEMPLATE_INVOKE(sortcell_recogniser_contract, GlobalTraits);

TEST_CASE("the elongated model is told apart and its axis recovered, whatever its yaw") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto lib = open_library(GlobalTraits::library());
  TestEnvironment env;
  auto r = configured<Recogniser>(*lib, env, GlobalTraits::recognition_params());
  for (double yaw : {0.0, 0.5, 1.0, 1.5, 2.0, 2.5}) {
    CAPTURE(yaw);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(0.5, -0.1, 0.0);
    auto rod = ellipsoid(0.09, 0.02, 0.02, 60, 180, 40);
    auto result = r->recognise(make_frame(render_frame(rod.get(), pose, true), "rod"));
    REQUIRE(result.ok());
    const auto objects = named(*result);
    REQUIRE(objects.size() == 1);
    CHECK(objects[0].name == "banana");
    INFO("found at " << objects[0].pose.translation().transpose() << ", extents "
                     << objects[0].extents.transpose());
    // Seen end-on, an elongated model's centre is the hardest to place: 2 cm is the bound.
    CHECK((objects[0].pose.translation() - pose * Eigen::Vector3d(0, 0, 0.02)).norm() < 0.02);
    // The rod's long axis (model x) must lie along the true one, either way round.
    const Eigen::Vector3d axis = objects[0].pose.linear().col(0);
    CHECK(std::abs(axis.dot(pose.linear().col(0))) > std::cos(10 * M_PI / 180));
  }
}

TEST_CASE("a second start reads the model views from the cache") {
  using namespace sortcell::conformance;
  auto lib = open_library(GlobalTraits::library());
  TestEnvironment env;
  configured<sortcell::Recogniser>(*lib, env, GlobalTraits::recognition_params());
  CHECK(env.log_text().find("(cache)") == std::string::npos);
  configured<sortcell::Recogniser>(*lib, env, GlobalTraits::recognition_params());
  CHECK(env.log_text().find("(cache)") != std::string::npos);
}

TEST_CASE("two touching objects in one cluster are reported as two") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto lib = open_library(GlobalTraits::library());
  TestEnvironment env;
  auto r = configured<Recogniser>(*lib, env, GlobalTraits::recognition_params());
  // Two balls of 8 cm touching side by side, seen across the gap and along it.
  for (double angle : {0.0, 1.2}) {
    CAPTURE(angle);
    const Eigen::Vector3d centre(0.55, 0.0, 0.0);
    const Eigen::Vector3d half(0.04 * std::cos(angle), 0.04 * std::sin(angle), 0.0);
    Cloud both;
    for (const Eigen::Vector3d& at :
         {Eigen::Vector3d(centre - half), Eigen::Vector3d(centre + half)})
      for (auto p : *ellipsoid(0.04, 0.04, 0.036, 200, 30, 30)) {
        p.getVector3fMap() += at.cast<float>();
        both.push_back(p);
      }
    auto result =
        r->recognise(make_frame(render_frame(&both, Eigen::Isometry3d::Identity(), true), "two"));
    REQUIRE(result.ok());
    const auto objects = named(*result);
    REQUIRE(objects.size() == 2);
    for (const auto& o : objects) {
      CHECK(o.name == "apple");
      const Eigen::Vector3d box(0, 0, 0.036);  // the ball's box centre above its bottom
      const double d = std::min((o.pose.translation() - (centre - half + box)).norm(),
                                (o.pose.translation() - (centre + half + box)).norm());
      INFO("found at " << o.pose.translation().transpose());
      CHECK(d < 0.02);
    }
  }
}

// The generic and the Recogniser contract on the `global` plugin, with a library
// of two procedural models (conformance/test_models.hpp).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "sortcell/conformance/plugin_contract.hpp"
#include "sortcell/conformance/recogniser_contract.hpp"
#include "sortcell/conformance/temp_dir.hpp"
#include "sortcell/conformance/test_models.hpp"

namespace {

using sortcell::conformance::test_apple;
using sortcell::conformance::test_banana;
using sortcell::conformance::test_model_library;

// The parameters of `global` on the test library at 24 views, then `more` (flow-map
// entries); the map is left open for the caller to add to or close.
std::string open_params(const std::string& more = "") {
  return "{models: '" + test_model_library().string() + "', views: 24" +
         (more.empty() ? "" : ", " + more);
}

struct GlobalTraits {
  using Interface = sortcell::Recogniser;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static std::string recognition_params() { return open_params() + "}"; }
  static std::string valid_params() { return recognition_params(); }
  static std::vector<std::string> invalid_params() {
    return {"{}",  // models is required
            "{models: '/no/such/folder'}",
            "{models: '" + test_model_library().string() + "', descriptor: shot}",
            "{models: '" + test_model_library().string() + "', cluster_tolerance: -1}",
            "{models: '" + test_model_library().string() + "', scales: []}"};
  }
  static bool exercise(sortcell::Recogniser& r, sortcell::conformance::TestEnvironment&) {
    sortcell::Frame frame = sortcell::conformance::make_frame(
        sortcell::conformance::render_frame(nullptr, {}, true), "table");
    return r.recognise(frame).ok();
  }
  static sortcell::Cloud::Ptr model_cloud() { return test_apple(); }
  static std::string model_name() { return "apple"; }
  static double position_tolerance() { return 0.005; }
};

// `global` configured with `params` (the test library, 24 views, then `others`:
// the checks that are not under test turned off) names the object in `frame` an
// apple once `check_off` turns the check under test off too (the test has teeth);
// with that check on it reports the object only as unknown, and still names the red
// ball at `pose`.
void check_refused(const std::string& others, const std::string& check_off,
                   const sortcell::Frame& frame, const Eigen::Isometry3d& pose) {
  using namespace sortcell::conformance;
  auto lib = open_library(GlobalTraits::library());
  TestEnvironment env;
  const std::string params = open_params(others);
  auto unchecked = configured<sortcell::Recogniser>(*lib, env, params + ", " + check_off + "}");
  auto checked = configured<sortcell::Recogniser>(*lib, env, params + "}");
  auto without = unchecked->recognise(frame);
  REQUIRE(without.ok());
  REQUIRE(named(*without).size() == 1);
  CHECK(named(*without)[0].name == "apple");
  auto with = checked->recognise(frame);
  REQUIRE(with.ok());
  CHECK(named(*with).empty());
  CHECK(with->objects.size() == 1);  // still reported, as unknown
  auto ball = checked->recognise(make_frame(render_frame(test_apple().get(), pose, true), "ball"));
  REQUIRE(ball.ok());
  REQUIRE(named(*ball).size() == 1);
  CHECK(named(*ball)[0].name == "apple");
}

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
    auto rod = test_banana();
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

TEST_CASE("a changed model library is not read from the cache") {
  using namespace sortcell::conformance;
  auto lib = open_library(GlobalTraits::library());
  TestEnvironment env;
  TempDir models("sortcell-global-changed");
  std::filesystem::copy(test_model_library(), models.path,
                        std::filesystem::copy_options::recursive);
  const std::string params = "{models: '" + models.path.string() + "', views: 24}";
  configured<sortcell::Recogniser>(*lib, env, params);
  // The same ball, a little larger: the views change, so must the cache entry.
  auto bigger = ellipsoid(0.044, 0.044, 0.04, 200, 30, 30);
  sortcell::scene::ObjectModel m;
  m.id = "red_ball", m.category = "fruit", m.name = "apple", m.colour = "red";
  m.shape = "sphere", m.symmetric = true, m.cloud = bigger;
  const auto [extents, centre] = sortcell::scene::bounding_box(*bigger);
  m.extents = extents, m.box_centre = centre;
  REQUIRE(sortcell::scene::write_model(m, models.path / "red_ball").ok());
  const auto before = env.log_text().size();
  configured<sortcell::Recogniser>(*lib, env, params);
  CHECK(env.log_text().substr(before).find("(cache)") == std::string::npos);
  const auto again = env.log_text().size();
  configured<sortcell::Recogniser>(*lib, env, params);  // unchanged since: cached
  CHECK(env.log_text().substr(again).find("(cache)") != std::string::npos);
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
    const auto apple = test_apple();  // alive through the loops
    for (const Eigen::Vector3d& at :
         {Eigen::Vector3d(centre - half), Eigen::Vector3d(centre + half)})
      for (auto p : *apple) {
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

TEST_CASE("a flat object of the model's colour and footprint is unknown: free space") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  // Sizes nearly ignored (size_sigma 1) and no residual, inlier or flatness checks:
  // only the free-space check can tell a red disc 3 cm high from the 7.2 cm red ball,
  // whose fitted top would stand where the camera sees the table.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.55, 0.05, 0.0);
  auto disc = ellipsoid(0.04, 0.04, 0.015, 200, 30, 30);
  const Frame frame = make_frame(render_frame(disc.get(), pose, true), "disc");
  check_refused(
      "size_sigma: 1.0, icp_max_rms: 0, fallback_max_rmse: 0, min_flatness_ratio: 0, "
      "icp_min_inliers: 0",
      "max_free_space_violation: 0", frame, pose);  // size and colour alone say apple
}

TEST_CASE("a ball resting on another: the views name one at most, the fallback both") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto lib = open_library(GlobalTraits::library());
  TestEnvironment env;
  auto views_only = configured<Recogniser>(*lib, env, open_params("fallback: none") + "}");
  auto with_fallback = configured<Recogniser>(*lib, env, GlobalTraits::recognition_params());
  // The upper ball sits in the lower one's top, 2 cm beside its axis.
  const Eigen::Vector3d lower(0.55, 0.0, 0.0), upper(0.55, 0.02, 0.065);
  Cloud pile;
  const auto apple = test_apple();
  for (const Eigen::Vector3d& at : {lower, upper})
    for (auto p : *apple) {
      p.getVector3fMap() += at.cast<float>();
      pile.push_back(p);
    }
  const Frame frame = make_frame(render_frame(&pile, Eigen::Isometry3d::Identity(), true), "pile");
  auto alone = views_only->recognise(frame);
  REQUIRE(alone.ok());
  // The test has teeth: no view is the 14 cm of a ball on a ball.
  CHECK(named(*alone).size() < 2);
  auto both = with_fallback->recognise(frame);
  REQUIRE(both.ok());
  const auto objects = named(*both);
  REQUIRE(objects.size() == 2);
  int by_fallback = 0;
  for (const auto& o : objects) {
    CHECK(o.name == "apple");
    by_fallback += o.extra.count("recognised_by");
    const Eigen::Vector3d box(0, 0, 0.036);
    const double d = std::min((o.pose.translation() - (lower + box)).norm(),
                              (o.pose.translation() - (upper + box)).norm());
    INFO("found at " << o.pose.translation().transpose());
    CHECK(d < 0.01);
  }
  CHECK(by_fallback >= 1);
}

TEST_CASE("the fallback's sizes are chosen again by the fit and free space") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto lib = open_library(GlobalTraits::library());
  TestEnvironment env;
  // The views refuse every cluster (a tiny match distance), so the fallback names them.
  const std::string params = open_params("max_match_distance: 0.01");
  auto own = configured<Recogniser>(*lib, env, params + ", fallback_rescale: 0}");
  auto rescaled = configured<Recogniser>(*lib, env, params + "}");
  const Eigen::Vector3d at(0.55, 0.0, 0.0), box_centre(0, 0, 0.036);
  const double diameter = 0.08;  // the test apple's
  // The one object named in a frame of the ball at `size` times the model's: its
  // position and size errors (m).
  auto errors = [&](Recogniser& r, double size) {
    Cloud ball;
    const auto apple = test_apple();
    for (auto p : *apple) {
      p.getVector3fMap() = static_cast<float>(size) * p.getVector3fMap() + at.cast<float>();
      ball.push_back(p);
    }
    auto result =
        r.recognise(make_frame(render_frame(&ball, Eigen::Isometry3d::Identity(), true), "ball"));
    REQUIRE(result.ok());
    const auto objects = named(*result);
    REQUIRE(objects.size() == 1);
    const SceneObject& o = objects[0];
    CHECK(o.extra.at("recognised_by") == "fallback");
    return std::pair{(o.pose.translation() - (at + size * box_centre)).norm(),
                     std::abs(o.extents.maxCoeff() - size * diameter)};
  };
  // A ball 0.85 the model's size: the fallback's ICP leaves it near the size it
  // started from, 9 mm too large, its centre 7 mm off.
  const auto [own_position, own_size] = errors(*own, 0.85);
  CHECK(own_size > 0.005);  // the test has teeth
  CHECK(own_position > 0.004);
  const auto [position, size] = errors(*rescaled, 0.85);
  CHECK(size < 0.003);
  CHECK(position < 0.003);
  // A ball of the model's size stays within one 5 % step of it.
  const auto [whole_position, whole_size] = errors(*rescaled, 1.0);
  CHECK(whole_size < 0.05 * diameter + 0.001);
  CHECK(whole_position < 0.003);
}

TEST_CASE("a rod leaning 25 deg is fitted along its axis when nothing else names it") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto lib = open_library(GlobalTraits::library());
  TestEnvironment env;
  // The fallback runs but refuses what it finds (no colour agrees that well).
  const std::string params = open_params("fallback_min_colour: 1.0");
  auto without = configured<Recogniser>(*lib, env, params + ", axis_fit: false, seed_spacing: 0}");
  auto with = configured<Recogniser>(*lib, env, params + "}");
  // The rod's +x end raised by 25 deg, its lower end on the table.
  const double tilt = 25.0 * M_PI / 180.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d centre(
      0.55, 0.0, std::hypot(0.09 * std::sin(tilt), 0.02 * std::cos(tilt)));  // semi-axes 9, 2 cm
  pose.translation() = centre - pose.linear() * Eigen::Vector3d(0, 0, 0.02);
  const Frame frame = make_frame(render_frame(test_banana().get(), pose, true), "leaning rod");
  auto before = without->recognise(frame);
  auto after = with->recognise(frame);
  REQUIRE(before.ok());
  REQUIRE(after.ok());
  CHECK(named(*before).empty());  // the test has teeth: views and fallback name nothing (nor
                                  // the seeds, which run after the axis fit, turned off here)
  const auto objects = named(*after);
  REQUIRE(objects.size() == 1);
  const SceneObject& rod = objects[0];
  CHECK(rod.name == "banana");
  CHECK(rod.extra.at("recognised_by") == "axis");
  INFO("found at " << rod.pose.translation().transpose());
  CHECK((rod.pose.translation() - centre).norm() < 0.01);
  const double off_axis = std::acos(std::abs(rod.pose.linear().col(0).dot(pose.linear().col(0))));
  CHECK(off_axis < 5.0 * M_PI / 180.0);
}

namespace {

// The surface of a box (sides a x b x c, bottom at z = 0) in one colour, evenly sampled.
sortcell::Cloud::Ptr box(double a, double b, double c, std::uint8_t r, std::uint8_t g,
                         std::uint8_t bl) {
  auto cloud = std::make_shared<sortcell::Cloud>();
  const double step = 0.001;
  auto face = [&](const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                  const Eigen::Vector3d& v) {
    for (double s = 0; s <= u.norm(); s += step)
      for (double t = 0; t <= v.norm(); t += step) {
        pcl::PointXYZRGBA p;
        p.getVector3fMap() = (origin + s * u.normalized() + t * v.normalized()).cast<float>();
        p.r = r, p.g = g, p.b = bl, p.a = 255;
        cloud->push_back(p);
      }
  };
  const Eigen::Vector3d o(-a / 2, -b / 2, 0), x(a, 0, 0), y(0, b, 0), z(0, 0, c);
  face(o, x, y), face(o + z, x, y), face(o, x, z), face(o + y, x, z), face(o, y, z),
      face(o + x, y, z);
  return cloud;
}

}  // namespace

TEST_CASE("a box of the model's colour and size is not named: the fit's residual") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  // Sizes nearly ignored and no free-space check: only the residual of the fitted
  // ball (its inliers' RMS and share) tells a red box from the red ball.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.55, 0.05, 0.0);
  pose.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto red_box = box(0.065, 0.065, 0.065, 200, 30, 30);
  const Frame frame = make_frame(render_frame(red_box.get(), pose, true), "box");
  for (const char* fallback : {"none", "cshot"}) {
    CAPTURE(fallback);
    check_refused(
        std::string("size_sigma: 1.0, max_free_space_violation: 0, fallback: ") + fallback,
        "icp_max_rms: 0, icp_min_inliers: 0, fallback_max_rmse: 0", frame, pose);
  }
}

namespace {

// Ball, rod, ball in a row, touching: one cluster no view describes. The balls are
// red, the rod green.
struct Row {
  sortcell::Cloud::Ptr apple = sortcell::conformance::test_apple();
  sortcell::Cloud::Ptr banana = sortcell::conformance::test_banana();
  std::vector<std::pair<const sortcell::Cloud*, Eigen::Vector3d>> row{
      {apple.get(), {0.55, 0.0, 0}},
      {banana.get(), {0.55, 0.06, 0}},
      {apple.get(), {0.55, 0.12, 0}}};
  sortcell::Frame frame;

  Row() {
    sortcell::Cloud all;
    for (const auto& [model, at] : row)
      for (auto p : *model) {
        p.getVector3fMap() += at.cast<float>();
        all.push_back(p);
      }
    frame = sortcell::conformance::make_frame(
        sortcell::conformance::render_frame(&all, Eigen::Isometry3d::Identity(), true), "row");
  }

  // Two apples and a banana, each within 2 cm of one of the row's.
  void check(const std::vector<sortcell::SceneObject>& objects) const {
    REQUIRE(objects.size() == 3);
    int apples = 0;
    for (const auto& o : objects) {
      apples += o.name == "apple";
      const Eigen::Vector3d box =
          o.name == "apple" ? Eigen::Vector3d(0, 0, 0.036) : Eigen::Vector3d(0, 0, 0.02);
      double d = 1;
      for (const auto& [model, at] : row)
        if ((model == apple.get()) == (o.name == "apple"))
          d = std::min(d, (o.pose.translation() - (at + box)).norm());
      INFO(o.name << " found at " << o.pose.translation().transpose());
      CHECK(d < 0.02);
    }
    CHECK(apples == 2);
  }
};

}  // namespace

TEST_CASE("what the fallback's objects leave unexplained is recognised again") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto lib = open_library(GlobalTraits::library());
  TestEnvironment env;
  // No colour split: the row is one cluster of several colours, which the split
  // (next test) would part before the fallback sees it.
  const std::string params = open_params("colour_split: 0");
  auto once = configured<Recogniser>(*lib, env, params + ", explain_rounds: 0}");
  auto again = configured<Recogniser>(*lib, env, params + "}");
  const Row row;
  auto first = once->recognise(row.frame);
  REQUIRE(first.ok());
  CHECK(named(*first).size() < 3);  // the test has teeth: the fallback alone misses some
  auto result = again->recognise(row.frame);
  REQUIRE(result.ok());
  row.check(named(*result));
  int explained = 0;
  for (const auto& o : named(*result))
    explained += o.extra.count("recognised_by") && o.extra.at("recognised_by") == "explain";
  CHECK(explained >= 1);
}

TEST_CASE("touching objects of different colours are parted by colour before matching") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto lib = open_library(GlobalTraits::library());
  TestEnvironment env;
  // Views only: what names the three is the split, not the fallback. Where the parts
  // touch, each hides a little of the other, so the views match less closely than the
  // default distance (which leaves such parts to the fallback) asks.
  const std::string params = open_params("fallback: none, max_match_distance: 2.5");
  auto whole = configured<Recogniser>(*lib, env, params + ", colour_split: 0}");
  auto parted = configured<Recogniser>(*lib, env, params + "}");
  const Row row;
  auto unsplit = whole->recognise(row.frame);
  REQUIRE(unsplit.ok());
  CHECK(named(*unsplit).empty());  // the test has teeth: no view is the whole row
  auto result = parted->recognise(row.frame);
  REQUIRE(result.ok());
  row.check(named(*result));
}

TEST_CASE("a flat disc leaning on the table is not named: flatness") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  // Sizes nearly ignored and neither residual nor free-space checks: only its
  // flatness tells a red disc, tilted so that its face shows a ball's footprint,
  // from the red ball.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.55, 0.05, 0.0);
  Eigen::Isometry3d leaning = pose;
  leaning.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()).toRotationMatrix();
  leaning.translation().z() = 0.03;
  auto disc = ellipsoid(0.045, 0.045, 0.003, 200, 30, 30);
  const Frame frame = make_frame(render_frame(disc.get(), leaning, true), "leaning disc");
  check_refused(
      "size_sigma: 1.0, icp_max_rms: 0, fallback_max_rmse: 0, max_free_space_violation: 0, "
      "icp_min_inliers: 0",
      "min_flatness_ratio: 0", frame, pose);
}

TEST_CASE("a ball of another colour that the fallback fits is not named: colour") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  // The views refuse the blue ball (a short match distance), so the fallback sees
  // it; its shape is the apple's, and only its colour is not.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.55, 0.05, 0.0);
  auto blue = ellipsoid(0.04, 0.04, 0.036, 30, 40, 200);
  const Frame frame = make_frame(render_frame(blue.get(), pose, true), "blue ball");
  check_refused("max_match_distance: 1.0", "fallback_min_colour: 0", frame, pose);
}

TEST_CASE("a noisy frame's residual bound grows by the noise its table shows") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  // The red ball, every depth perturbed along its ray (4 mm RMS): its fit leaves more than
  // the fixed 2.7 mm bound, as would a noisier sensor's, and the table shows as much.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.55, 0.05, 0.0);
  Cloud::Ptr cloud = render_frame(test_apple().get(), pose, true);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.004f);
  for (auto& p : *cloud)
    if (std::isfinite(p.z)) p.getVector3fMap() *= 1.0f + noise(rng) / p.z;
  const Frame frame = make_frame(cloud, "noisy ball");
  auto lib = open_library(GlobalTraits::library());
  TestEnvironment env;
  const std::string params = open_params("max_free_space_violation: 0, fallback: none");
  auto fixed = configured<Recogniser>(*lib, env, params + ", icp_max_rms_noise: 0}");
  auto grown = configured<Recogniser>(*lib, env, params + "}");
  auto refused = fixed->recognise(frame);
  REQUIRE(refused.ok());
  CHECK(named(*refused).empty());
  auto named_ball = grown->recognise(frame);
  REQUIRE(named_ball.ok());
  REQUIRE(named(*named_ball).size() == 1);
  CHECK(named(*named_ball)[0].name == "apple");
}

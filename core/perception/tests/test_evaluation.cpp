#include <doctest/doctest.h>

#include "sortcell/perception/evaluation.hpp"

using namespace sortcell;
using namespace sortcell::perception;

namespace {
SceneObject object(const std::string& name, const std::string& colour, double x, double y,
                   const std::string& category = "fruit") {
  SceneObject o;
  o.category = category;
  o.name = name;
  o.colour = colour;
  o.pose.translation() = Eigen::Vector3d(x, y, 0.04);
  o.extents = Eigen::Vector3d(0.08, 0.08, 0.07);
  return o;
}
}  // namespace

TEST_CASE("accurate, missed, false and unknown are counted as defined") {
  SemanticMap truth, found;
  truth.objects = {object("apple", "red", 0.5, 0.0), object("apple", "green", 0.6, 0.1),
                   object("banana", "yellow", 0.4, -0.2),
                   object("basket", "", 0.35, 0.65, "container"),
                   object("mug", "white", 0.7, -0.3, "distractor")};
  found.objects = {object("apple", "red", 0.505, 0.0),      // accurate (5 mm)
                   object("apple", "red", 0.6, 0.1),        // wrong colour: false, truth missed
                   object("banana", "yellow", 0.45, -0.2),  // 5 cm away: false + missed
                   object("unknown", "white", 0.7, -0.3, "unknown"),
                   object("basket", "", 0.35, 0.65, "container")};
  const SceneScore s = score_scene(found, truth);
  CHECK(s.truth == 3);
  CHECK(s.distractors == 1);
  CHECK(s.accurate == 1);
  CHECK(s.missed == 2);
  CHECK(s.false_positives == 2);
  CHECK(s.unknown == 1);
  CHECK(s.distractors_named == 0);
  REQUIRE(s.errors.size() == 1);
  CHECK(s.errors[0].position_error.x() == doctest::Approx(0.005));
  CHECK_FALSE(s.errors[0].rotation_deg.has_value());  // apples are symmetric
}

TEST_CASE("fruit seen less than min_visible are hidden: not counted, never false when found") {
  SemanticMap truth, found;
  truth.objects = {object("apple", "red", 0.5, 0.0), object("apple", "red", 0.515, 0.0),
                   object("lemon", "yellow", 0.4, -0.2), object("plum", "purple", 0.6, 0.2)};
  truth.objects[1].extra["visible"] = "0.040";  // buried under the first apple
  truth.objects[2].extra["visible"] = "0.050";
  truth.objects[3].extra["visible"] = "0.950";
  // One apple between both truth apples (nearer the hidden one), the hidden lemon.
  found.objects = {object("apple", "red", 0.51, 0.0), object("lemon", "yellow", 0.4, -0.2)};
  EvalOptions options;
  const SceneScore all = score_scene(found, truth, options);
  CHECK(all.truth == 4);
  CHECK(all.hidden == 0);
  CHECK(all.accurate == 2);
  CHECK(all.missed == 2);

  options.min_visible = 0.1;
  const SceneScore seen = score_scene(found, truth, options);
  CHECK(seen.truth == 2);
  CHECK(seen.hidden == 2);
  CHECK(seen.accurate == 1);  // the apple goes to the counted apple, not the nearer hidden one
  REQUIRE(seen.errors.size() == 1);
  CHECK(seen.errors[0].position_error.x() == doctest::Approx(0.01));
  CHECK(seen.hidden_found == 1);  // the lemon
  CHECK(seen.missed == 1);        // the plum
  CHECK(seen.false_positives == 0);

  DatasetAccumulator acc("H");
  acc.add(seen, 1.0, {});
  const DatasetSummary summary = acc.summary();
  CHECK(summary.hidden == 2);
  CHECK(summary.hidden_found == 1);
  CHECK(summary.accurate_rate == doctest::Approx(0.5));
  CHECK(format_table({summary}).find("hidden found (not counted)") != std::string::npos);
}

TEST_CASE("size class is checked when the truth has one; banana rotation reported") {
  SemanticMap truth, found;
  truth.objects = {object("apple", "red", 0.5, 0.0), object("banana", "yellow", 0.4, -0.2)};
  truth.objects[0].size_class = "big";
  found.objects = {object("apple", "red", 0.5, 0.0), object("banana", "yellow", 0.4, -0.2)};
  found.objects[0].size_class = "small";
  found.objects[1].pose.linear() =
      Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const SceneScore s = score_scene(found, truth);
  CHECK(s.accurate == 1);
  REQUIRE(s.errors.size() == 1);
  REQUIRE(s.errors[0].rotation_deg.has_value());
  CHECK(*s.errors[0].rotation_deg == doctest::Approx(10.0));
}

TEST_CASE("a distractor named as fruit is false and counted") {
  SemanticMap truth, found;
  truth.objects = {object("mug", "white", 0.7, -0.3, "distractor")};
  found.objects = {object("apple", "red", 0.71, -0.3)};
  const SceneScore s = score_scene(found, truth);
  CHECK(s.false_positives == 1);
  CHECK(s.distractors_named == 1);
}

TEST_CASE("dataset summary: rates, RMSE, median time, table") {
  DatasetAccumulator acc("A");
  SemanticMap truth, found;
  truth.objects = {object("apple", "red", 0.5, 0.0), object("lemon", "yellow", 0.6, 0.0)};
  found.objects = {object("apple", "red", 0.503, 0.0), object("lemon", "yellow", 0.6, 0.004)};
  acc.add(score_scene(found, truth), 2.0, {{"preprocess", 1.0}, {"classify", 1.0}});
  acc.add(score_scene(found, truth), 4.0, {{"preprocess", 3.0}, {"classify", 1.0}});
  acc.add(score_scene(SemanticMap{}, truth), 9.0, {{"preprocess", 5.0}});
  const DatasetSummary d = acc.summary();
  CHECK(d.scenes == 3);
  CHECK(d.truth == 6);
  CHECK(d.accurate == 4);
  CHECK(d.missed_rate == doctest::Approx(2.0 / 6));
  CHECK(d.median_ms == doctest::Approx(4.0));
  CHECK(d.mean_ms == doctest::Approx(5.0));
  CHECK(d.rmse_x == doctest::Approx(std::sqrt(0.003 * 0.003 / 2)));
  CHECK(d.rmse_y == doctest::Approx(std::sqrt(0.004 * 0.004 / 2)));
  REQUIRE(d.median_stage_ms.size() == 2);
  CHECK(d.median_stage_ms[0].second == doctest::Approx(3.0));  // of 1, 3, 5
  CHECK(d.median_stage_ms[1].second == doctest::Approx(1.0));  // of the scenes that ran it
  const std::string table = format_table({d});
  CHECK(table.find("accurate (%)") != std::string::npos);
  CHECK(table.find("66.7") != std::string::npos);
}

TEST_CASE("CPU time rows appear only when CPU time was measured") {
  SemanticMap truth;
  truth.objects = {object("apple", "red", 0.5, 0.0)};
  DatasetAccumulator wall("W");
  wall.add(score_scene(truth, truth), 9.0, {});
  CHECK_FALSE(wall.summary().median_cpu_ms.has_value());
  CHECK(format_table({wall.summary()}).find("CPU") == std::string::npos);
  DatasetAccumulator cpu("C");
  for (double ms : {3.0, 1.0, 8.0}) cpu.add(score_scene(truth, truth), 20.0, {}, ms);
  const DatasetSummary d = cpu.summary();
  REQUIRE(d.median_cpu_ms.has_value());
  CHECK(*d.median_cpu_ms == doctest::Approx(3.0));
  CHECK(*d.mean_cpu_ms == doctest::Approx(4.0));
  CHECK(format_table({d}).find("median CPU (ms)") != std::string::npos);
}

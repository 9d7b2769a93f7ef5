// Recognition scored against ground truth (truth.xml), per scene and per dataset,
// the way DESIGN.md defines it: a recognised object is accurate when its name (and,
// for names in `colour_checked`, its colour; the size class when the truth has one)
// equals the truth's and its centre lies within `max_distance`.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "sortcell/types.hpp"

namespace sortcell::perception {

struct EvalOptions {
  double max_distance = 0.02;  // m, centre to centre
  // Truth objects seen less than this (their extra "visible": the fraction of their
  // pixels the camera sees, which `sortcell synth` writes) are hidden: not counted, so
  // missing one is no miss, and a recognition that finds one is not false. 0: every
  // object counts; truth without "visible" always counts.
  double min_visible = 0.0;
  std::set<std::string> colour_checked{"apple"};  // names whose colour must match
  // Models (ids or names) whose rotation is not reported: rotationally symmetric or
  // nearly so. Rotation errors are given for the others (banana, pear, milk carton...).
  std::set<std::string> symmetric{
      "apple",     "orange",     "lemon",     "peach",     "plum",     "strawberry",    "carambola",
      "013_apple", "017_orange", "014_lemon", "015_peach", "018_plum", "012_strawberry"};
};

// One truth object found accurately.
struct ObjectError {
  std::string name;
  Eigen::Vector3d position_error = Eigen::Vector3d::Zero();  // recognised - truth (m)
  double size_error = 0.0;                                   // RMS over the sorted extents (m)
  std::optional<double> rotation_deg;                        // non-symmetric models only
};

struct SceneScore {
  int truth = 0;        // truth objects that count (not containers, not distractors)
  int distractors = 0;  // truth objects of category "distractor"
  int accurate = 0;
  int missed = 0;             // truth objects without an accurate recognition
  int false_positives = 0;    // named recognitions that match no truth object accurately
  int unknown = 0;            // recognitions reported as "unknown"
  int distractors_named = 0;  // distractors reported with a fruit name (counted false too)
  int hidden = 0;             // truth objects seen less than min_visible (not in `truth`)
  int hidden_found = 0;       // of those, found accurately anyway
  std::vector<ObjectError> errors;
  std::vector<std::string> notes;  // one line per miss or false recognition, for --verbose
};

// Containers in either map are ignored. Each truth object takes the nearest
// unassigned recognition that agrees with it (greedy by distance).
SceneScore score_scene(const SemanticMap& recognised, const SemanticMap& truth,
                       const EvalOptions& options = {});

// Rotation between two orientations (degrees), 0..180.
double rotation_error_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

struct DatasetSummary {
  std::string name;
  int scenes = 0;
  int truth = 0, accurate = 0, missed = 0, false_positives = 0, unknown = 0;
  int distractors = 0, distractors_named = 0;
  int hidden = 0, hidden_found = 0;
  double accurate_rate = 0, missed_rate = 0, false_rate = 0;  // of truth objects, 0..1
  double rmse_x = 0, rmse_y = 0, rmse_z = 0, rmse_position = 0, rmse_size = 0;  // m
  std::optional<double> rmse_rotation_deg;  // when any non-symmetric object was found
  double mean_ms = 0, median_ms = 0, max_ms = 0;
  // Process CPU time per scene (all threads), when the caller measured it: on a
  // machine shared with other work, wall time mostly measures the others.
  std::optional<double> mean_cpu_ms, median_cpu_ms;
  // Median of each stage over the scenes that ran it, in pipeline order (a first
  // frame's one-off work, page faults and lazily built indices, would dominate a mean).
  std::vector<std::pair<std::string, double>> median_stage_ms;
};

// Collects the scenes of one dataset.
class DatasetAccumulator {
 public:
  explicit DatasetAccumulator(std::string name) : name_(std::move(name)) {}
  // cpu_ms < 0: not measured.
  void add(const SceneScore& score, double total_ms,
           const std::vector<std::pair<std::string, double>>& stage_ms, double cpu_ms = -1);
  DatasetSummary summary() const;

 private:
  std::string name_;
  std::vector<SceneScore> scores_;
  std::vector<double> times_, cpu_times_;
  std::vector<std::pair<std::string, std::vector<double>>> stage_times_;
};

// A Table-4-style text table, one column per dataset.
std::string format_table(const std::vector<DatasetSummary>& datasets);

}  // namespace sortcell::perception

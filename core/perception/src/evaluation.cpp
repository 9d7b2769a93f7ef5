#include "sortcell/perception/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <sstream>

namespace sortcell::perception {
namespace {

bool counts(const SceneObject& o) { return o.category != "container"; }

bool hidden(const SceneObject& o, const EvalOptions& options) {
  if (options.min_visible <= 0) return false;
  const auto it = o.extra.find("visible");
  if (it == o.extra.end()) return false;
  char* end = nullptr;
  const double visible = std::strtod(it->second.c_str(), &end);
  return end != it->second.c_str() && visible < options.min_visible;
}

bool agrees(const SceneObject& r, const SceneObject& t, const EvalOptions& options) {
  if (r.name != t.name) return false;
  if (options.colour_checked.count(t.name) && r.colour != t.colour) return false;
  if (!t.size_class.empty() && r.size_class != t.size_class) return false;
  return true;
}

double size_error(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  std::array<double, 3> sa{a.x(), a.y(), a.z()}, sb{b.x(), b.y(), b.z()};
  std::sort(sa.begin(), sa.end());
  std::sort(sb.begin(), sb.end());
  double s = 0;
  for (int i = 0; i < 3; ++i) s += (sa[i] - sb[i]) * (sa[i] - sb[i]);
  return std::sqrt(s / 3.0);
}

std::string describe(const SceneObject& o) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s%s%s%s at (%.3f, %.3f, %.3f)",
                o.colour.empty() ? "" : (o.colour + " ").c_str(),
                o.size_class.empty() ? "" : (o.size_class + " ").c_str(), o.name.c_str(),
                o.model.empty() ? "" : (" [" + o.model + "]").c_str(), o.pose.translation().x(),
                o.pose.translation().y(), o.pose.translation().z());
  return buf;
}

}  // namespace

double rotation_error_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double d = std::abs(a.normalized().dot(b.normalized()));
  return 2.0 * std::acos(std::min(1.0, d)) * 180.0 / M_PI;
}

SceneScore score_scene(const SemanticMap& recognised, const SemanticMap& truth,
                       const EvalOptions& options) {
  SceneScore score;
  std::vector<const SceneObject*> targets, distractors, found;
  for (const auto& t : truth.objects) {
    if (!counts(t)) continue;
    (t.category == "distractor" ? distractors : targets).push_back(&t);
  }
  for (const auto& r : recognised.objects)
    if (counts(r)) found.push_back(&r);
  // Hidden objects take part in the matching (finding one is no false recognition), but
  // only for the recognitions the counted ones leave.
  const std::size_t counted =
      std::stable_partition(targets.begin(), targets.end(),
                            [&](const SceneObject* t) { return !hidden(*t, options); }) -
      targets.begin();
  score.truth = static_cast<int>(counted);
  score.hidden = static_cast<int>(targets.size() - counted);
  score.distractors = static_cast<int>(distractors.size());

  struct Pair {
    double distance;
    std::size_t t, r;
  };
  std::vector<Pair> pairs;
  for (std::size_t t = 0; t < targets.size(); ++t)
    for (std::size_t r = 0; r < found.size(); ++r) {
      const double d = (found[r]->pose.translation() - targets[t]->pose.translation()).norm();
      if (d <= options.max_distance && agrees(*found[r], *targets[t], options))
        pairs.push_back({d, t, r});
    }
  std::sort(pairs.begin(), pairs.end(), [&](const Pair& a, const Pair& b) {
    return std::pair(a.t >= counted, a.distance) < std::pair(b.t >= counted, b.distance);
  });
  std::vector<bool> t_used(targets.size(), false), r_used(found.size(), false);
  for (const auto& p : pairs) {
    if (t_used[p.t] || r_used[p.r]) continue;
    t_used[p.t] = r_used[p.r] = true;
    if (p.t >= counted) {
      ++score.hidden_found;
      continue;
    }
    const SceneObject& t = *targets[p.t];
    const SceneObject& r = *found[p.r];
    ObjectError e;
    e.name = t.name;
    e.position_error = r.pose.translation() - t.pose.translation();
    e.size_error = size_error(r.extents, t.extents);
    if (!options.symmetric.count(t.name) && !options.symmetric.count(t.model))
      e.rotation_deg = rotation_error_deg(Eigen::Quaterniond(r.pose.rotation()),
                                          Eigen::Quaterniond(t.pose.rotation()));
    score.errors.push_back(e);
    ++score.accurate;
  }
  for (std::size_t t = 0; t < counted; ++t)
    if (!t_used[t]) {
      ++score.missed;
      score.notes.push_back("missed " + describe(*targets[t]));
    }
  for (std::size_t r = 0; r < found.size(); ++r) {
    if (r_used[r]) continue;
    if (found[r]->name == "unknown") {
      ++score.unknown;
      continue;
    }
    ++score.false_positives;
    score.notes.push_back("false " + describe(*found[r]));
    for (const SceneObject* d : distractors) {
      const double reach = 0.5 * d->extents.maxCoeff() + options.max_distance;
      if ((found[r]->pose.translation() - d->pose.translation()).norm() <= reach) {
        ++score.distractors_named;
        break;
      }
    }
  }
  return score;
}

void DatasetAccumulator::add(const SceneScore& score, double total_ms,
                             const std::vector<std::pair<std::string, double>>& stage_ms,
                             double cpu_ms) {
  scores_.push_back(score);
  times_.push_back(total_ms);
  if (cpu_ms >= 0) cpu_times_.push_back(cpu_ms);
  for (const auto& [stage, ms] : stage_ms) {
    auto it = std::find_if(stage_times_.begin(), stage_times_.end(),
                           [&](const auto& s) { return s.first == stage; });
    if (it == stage_times_.end())
      stage_times_.emplace_back(stage, std::vector<double>{ms});
    else
      it->second.push_back(ms);
  }
}

DatasetSummary DatasetAccumulator::summary() const {
  DatasetSummary s;
  s.name = name_;
  s.scenes = static_cast<int>(scores_.size());
  double sx = 0, sy = 0, sz = 0, ss = 0, sr = 0;
  int n = 0, nr = 0;
  for (const auto& score : scores_) {
    s.truth += score.truth;
    s.accurate += score.accurate;
    s.missed += score.missed;
    s.false_positives += score.false_positives;
    s.unknown += score.unknown;
    s.distractors += score.distractors;
    s.distractors_named += score.distractors_named;
    s.hidden += score.hidden;
    s.hidden_found += score.hidden_found;
    for (const auto& e : score.errors) {
      sx += e.position_error.x() * e.position_error.x();
      sy += e.position_error.y() * e.position_error.y();
      sz += e.position_error.z() * e.position_error.z();
      ss += e.size_error * e.size_error;
      ++n;
      if (e.rotation_deg) {
        sr += *e.rotation_deg * *e.rotation_deg;
        ++nr;
      }
    }
  }
  if (s.truth > 0) {
    s.accurate_rate = static_cast<double>(s.accurate) / s.truth;
    s.missed_rate = static_cast<double>(s.missed) / s.truth;
    s.false_rate = static_cast<double>(s.false_positives) / s.truth;
  }
  if (n > 0) {
    s.rmse_x = std::sqrt(sx / n);
    s.rmse_y = std::sqrt(sy / n);
    s.rmse_z = std::sqrt(sz / n);
    s.rmse_position = std::sqrt((sx + sy + sz) / n);
    s.rmse_size = std::sqrt(ss / n);
  }
  if (nr > 0) s.rmse_rotation_deg = std::sqrt(sr / nr);
  const auto median = [](std::vector<double> t) {
    std::sort(t.begin(), t.end());
    return t.size() % 2 ? t[t.size() / 2] : 0.5 * (t[t.size() / 2 - 1] + t[t.size() / 2]);
  };
  if (!cpu_times_.empty()) {
    s.mean_cpu_ms = std::accumulate(cpu_times_.begin(), cpu_times_.end(), 0.0) / cpu_times_.size();
    s.median_cpu_ms = median(cpu_times_);
  }
  if (!times_.empty()) {
    const std::vector<double>& t = times_;
    s.mean_ms = std::accumulate(t.begin(), t.end(), 0.0) / t.size();
    s.median_ms = median(t);
    s.max_ms = *std::max_element(t.begin(), t.end());
    for (const auto& [stage, ms] : stage_times_) s.median_stage_ms.emplace_back(stage, median(ms));
  }
  return s;
}

std::string format_table(const std::vector<DatasetSummary>& datasets) {
  std::vector<std::string> stages;
  for (const auto& d : datasets)
    for (const auto& [stage, ms] : d.median_stage_ms)
      if (std::find(stages.begin(), stages.end(), stage) == stages.end()) stages.push_back(stage);

  std::vector<std::pair<std::string, std::vector<std::string>>> rows;
  auto row = [&](const std::string& label, auto&& cell) {
    std::vector<std::string> cells;
    for (const auto& d : datasets) cells.push_back(cell(d));
    rows.emplace_back(label, std::move(cells));
  };
  auto fmt = [](const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return std::string(buf);
  };
  row("scenes", [](const DatasetSummary& d) { return std::to_string(d.scenes); });
  row("objects (truth)", [](const DatasetSummary& d) { return std::to_string(d.truth); });
  row("mean time (ms)", [&](const DatasetSummary& d) { return fmt("%.2f", d.mean_ms); });
  row("median time (ms)", [&](const DatasetSummary& d) { return fmt("%.2f", d.median_ms); });
  const bool cpu = std::any_of(datasets.begin(), datasets.end(),
                               [](const DatasetSummary& d) { return d.median_cpu_ms.has_value(); });
  if (cpu) {
    auto opt = [&](const std::optional<double>& v) {
      return v ? fmt("%.2f", *v) : std::string("-");
    };
    row("mean CPU (ms)", [&](const DatasetSummary& d) { return opt(d.mean_cpu_ms); });
    row("median CPU (ms)", [&](const DatasetSummary& d) { return opt(d.median_cpu_ms); });
  }
  row("accurate (%)", [&](const DatasetSummary& d) { return fmt("%.1f", 100 * d.accurate_rate); });
  row("missed (%)", [&](const DatasetSummary& d) { return fmt("%.1f", 100 * d.missed_rate); });
  row("false (%)", [&](const DatasetSummary& d) { return fmt("%.1f", 100 * d.false_rate); });
  row("unknown (count)", [](const DatasetSummary& d) { return std::to_string(d.unknown); });
  row("distractors named", [](const DatasetSummary& d) {
    return std::to_string(d.distractors_named) + "/" + std::to_string(d.distractors);
  });
  if (std::any_of(datasets.begin(), datasets.end(),
                  [](const DatasetSummary& d) { return d.hidden > 0; }))
    row("hidden found (not counted)", [](const DatasetSummary& d) {
      return std::to_string(d.hidden_found) + "/" + std::to_string(d.hidden);
    });
  row("RMSE x (mm)", [&](const DatasetSummary& d) { return fmt("%.2f", 1000 * d.rmse_x); });
  row("RMSE y (mm)", [&](const DatasetSummary& d) { return fmt("%.2f", 1000 * d.rmse_y); });
  row("RMSE z (mm)", [&](const DatasetSummary& d) { return fmt("%.2f", 1000 * d.rmse_z); });
  row("RMSE position (mm)",
      [&](const DatasetSummary& d) { return fmt("%.2f", 1000 * d.rmse_position); });
  row("RMSE size (mm)", [&](const DatasetSummary& d) { return fmt("%.2f", 1000 * d.rmse_size); });
  row("RMSE rotation (deg)", [&](const DatasetSummary& d) {
    return d.rmse_rotation_deg ? fmt("%.1f", *d.rmse_rotation_deg) : std::string("-");
  });
  for (const auto& stage : stages)
    row("  " + stage + ", median (ms)", [&](const DatasetSummary& d) {
      for (const auto& [s, ms] : d.median_stage_ms)
        if (s == stage) return fmt("%.2f", ms);
      return std::string("-");
    });

  std::size_t label_w = 7;
  for (const auto& r : rows) label_w = std::max(label_w, r.first.size());
  std::vector<std::size_t> col_w;
  for (const auto& d : datasets) col_w.push_back(std::max<std::size_t>(d.name.size(), 8));
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.second.size(); ++c)
      col_w[c] = std::max(col_w[c], r.second[c].size());

  std::ostringstream out;
  auto line = [&](const std::string& label, const std::vector<std::string>& cells) {
    out << label << std::string(label_w - label.size() + 2, ' ');
    for (std::size_t c = 0; c < cells.size(); ++c)
      out << std::string(col_w[c] - cells[c].size(), ' ') << cells[c] << "  ";
    out << '\n';
  };
  std::vector<std::string> names;
  for (const auto& d : datasets) names.push_back(d.name);
  line("dataset", names);
  for (const auto& r : rows) line(r.first, r.second);
  return out.str();
}

}  // namespace sortcell::perception

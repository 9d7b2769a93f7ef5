#include "sortcell/program/intention.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "sortcell/kinematics/arm.hpp"

namespace sortcell::program {
namespace {

constexpr double kDestinationMargin = 0.01;  // m: the least room beside a destination's walls

std::string at(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return buf;
}

// Half the extent of an oriented box along the robot's z, and its horizontal footprint.
struct Footprint {
  double half_height = 0.0;
  double length = 0.0, width = 0.0;  // horizontal extents along and across `yaw`
  double yaw = 0.0;                  // direction of the longer horizontal side
};

Footprint footprint(const SceneObject& o) {
  const Eigen::Matrix3d r = o.pose.linear();
  const Eigen::Vector3d e = o.extents.cwiseAbs();
  Footprint f;
  for (int j = 0; j < 3; ++j) f.half_height += 0.5 * e[j] * std::abs(r(2, j));
  // The model axis that reaches furthest horizontally sets the long direction.
  int best = 0;
  double reach = -1;
  for (int j = 0; j < 3; ++j) {
    const double h = e[j] * std::hypot(r(0, j), r(1, j));
    if (h > reach) reach = h, best = j;
  }
  Eigen::Vector2d along(r(0, best), r(1, best));
  if (along.norm() < 1e-9) along = Eigen::Vector2d::UnitX();
  along.normalize();
  const Eigen::Vector2d across(-along.y(), along.x());
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector2d h(r(0, j), r(1, j));
    f.length += e[j] * std::abs(h.dot(along));
    f.width += e[j] * std::abs(h.dot(across));
  }
  f.yaw = std::atan2(along.y(), along.x());
  return f;
}

// The gripper is symmetric: of yaw and yaw + pi, the one nearest the direction
// the arm points in (so the wrist turns least).
double symmetric_yaw(double yaw, const Eigen::Vector3d& p) {
  const double azimuth = std::atan2(p.y(), p.x());
  return azimuth + std::remainder(yaw - azimuth, M_PI);
}

std::optional<Eigen::Vector3d> slot_position(const CellGeometry& cell,
                                             const std::string& location) {
  for (const auto& s : cell.slots) {
    if (s.location == location) return s.position;
  }
  return std::nullopt;
}

}  // namespace

std::string describe_object(const SceneObject& o) {
  std::string out;
  for (const std::string* word : {&o.location, &o.size_class, &o.colour}) {
    if (!word->empty()) out += *word + " ";
  }
  return out + (o.name.empty() ? std::string("object") : o.name);
}

Result<IntentionOptions> read_intention_options(const YAML::Node& node, const std::string& file) {
  IntentionOptions o;
  if (!node || node.IsNull()) return o;
  auto where = [&](const YAML::Node& n) {
    return Diagnostic{file, n.Mark().line + 1, n.Mark().column + 1, ""};
  };
  if (!node.IsMap()) {
    Diagnostic d = where(node);
    d.message = "the programming options must be a map (approach_distance, finger_length, ...)";
    return make_error(d.format());
  }
  const std::map<std::string, std::pair<double*, std::pair<double, double>>> fields{
      {"approach_distance", {&o.approach_distance, {0.01, 0.5}}},
      {"finger_length", {&o.finger_length, {0.0, 0.3}}},
      {"table_clearance", {&o.table_clearance, {0.0, 0.2}}},
      {"release_clearance", {&o.release_clearance, {0.0, 0.3}}},
      {"gripper_opening", {&o.gripper_opening, {0.005, 1.0}}},
      {"container_height", {&o.container_height, {0.0, 1.0}}},
      {"speed", {&o.speed, {0.005, 2.0}}},
  };
  std::string errors;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>("");
    Diagnostic d = where(kv.first);
    auto it = fields.find(key);
    if (it == fields.end()) {
      d.message = "unknown programming option '" + key +
                  "' (expected approach_distance, finger_length, table_clearance, "
                  "release_clearance, gripper_opening, container_height or speed)";
    } else {
      double v = std::nan("");
      try {
        v = kv.second.as<double>();
      } catch (const YAML::Exception&) {
      }
      const auto [lo, hi] = it->second.second;
      if (!(v >= lo && v <= hi)) {
        d = where(kv.second);
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s: expected a number from %g to %g (metres, m/s)",
                      key.c_str(), lo, hi);
        d.message = buf;
      } else {
        *it->second.first = v;
        continue;
      }
    }
    errors += (errors.empty() ? "" : "\n") + d.format();
  }
  if (!errors.empty()) return make_error(errors);
  return o;
}

Result<IntentionOptions> read_cell_intention_options(const YAML::Node& root,
                                                     const std::string& file) {
  if (!root.IsMap() || !root["session"] || !root["session"].IsMap()) return IntentionOptions{};
  return read_intention_options(root["session"]["intention"], file);
}

Result<Intention> interpret(const std::vector<Coverage>& coverage, const SemanticMap& map,
                            const CellGeometry& cell, const Kinematics& arm,
                            const IntentionOptions& options, const MotionLimits& limits) {
  Intention intention;
  intention.home = cell.home;
  const double table_z = cell.table_min.z();
  intention.safe_height = table_z + cell.safe_height;
  intention.speed = options.speed;

  std::map<int, const SceneObject*> by_id;
  for (const auto& o : map.objects) by_id[o.id] = &o;

  // Every passing point must be reachable with the gripper down, before anything is written.
  std::vector<double> seed;
  for (const auto& j : arm.joints()) seed.push_back(0.5 * (j.lower + j.upper));
  auto home = arm.inverse(kinematics::tool_down(cell.home), seed);
  if (!home) return make_error("the home position " + at(cell.home) + " is out of reach");
  seed = *home;
  auto reachable = [&](const Eigen::Vector3d& p, double yaw, const std::string& what,
                       const Eigen::Vector3d& where) -> Status {
    auto q = arm.inverse(kinematics::tool_down(p, yaw), seed);
    if (!q) return make_error(what + " at " + at(where) + " is out of reach");
    return {};
  };

  std::map<int, std::string> taken;  // object id -> the rule that took it first
  for (const auto& cov : coverage) {
    const SceneObject& dest = cov.destination;
    const std::string dest_name = describe_object(dest);
    Eigen::Vector3d dest_pos = dest.pose.translation();
    double rim = 0.0;
    const bool from_map = dest.extents.norm() > 0;
    if (!from_map || dest_pos.norm() == 0.0) {
      auto slot = slot_position(cell, dest.location);
      if (dest_pos.norm() == 0.0) {
        if (!slot) {
          return make_error("the " + dest_name +
                            " has no position: the map gives none and the cell " + "has no '" +
                            dest.location + "' slot");
        }
        dest_pos = *slot;
      }
    }
    if (from_map) {
      rim = dest_pos.z() + footprint(dest).half_height;
    } else {
      rim = dest_pos.z() + options.container_height;
    }

    for (int id : cov.object_ids) {
      auto found = by_id.find(id);
      if (found == by_id.end()) {
        return make_error("rule " + std::to_string(cov.rule.id) + " covers object " +
                          std::to_string(id) + ", which is not in the map");
      }
      if (taken.count(id)) continue;  // an object goes where its first rule sends it
      taken[id] = std::to_string(cov.rule.id);
      const SceneObject& o = *found->second;
      const std::string label = describe_object(o);
      const Eigen::Vector3d c = o.pose.translation();
      if (!c.allFinite() || !o.extents.allFinite()) {
        return make_error("the " + label + " (object " + std::to_string(id) +
                          ") has no valid position");
      }
      const Footprint f = footprint(o);
      if (f.width > options.gripper_opening) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "the %s at %s is %.0f mm wide; the gripper opens to %.0f mm",
                      label.c_str(), at(c).c_str(), f.width * 1000, options.gripper_opening * 1000);
        return make_error(buf);
      }

      PickPlaceTask t;
      t.object_id = id;
      t.label = label;
      t.destination = dest_name;
      const double top = c.z() + f.half_height, bottom = c.z() - f.half_height;
      const double depth = std::min(f.half_height, options.finger_length);
      t.grasp =
          Eigen::Vector3d(c.x(), c.y(), std::max(top - depth, table_z + options.table_clearance));
      t.approach = t.grasp + Eigen::Vector3d(0, 0, options.approach_distance);
      // Round things: any yaw; long things: fingers across the long side.
      const double yaw = f.length > 1.2 * f.width ? f.yaw : 0.0;
      t.yaw = symmetric_yaw(yaw, t.grasp);
      const double hanging = t.grasp.z() - bottom;  // how far the object hangs below the tool point
      t.place =
          Eigen::Vector3d(dest_pos.x(), dest_pos.y(), rim + options.release_clearance + hanging);
      t.place_above = t.place + Eigen::Vector3d(0, 0, options.approach_distance);

      const double travel = std::max({intention.safe_height, t.approach.z(), t.place_above.z()});
      // The tool comes straight down to the grasp: not through a destination's walls,
      // nor so close that the arm's real path (which the motion check samples) grazes them.
      for (double z = t.grasp.z(); z < travel; z += 0.01) {
        if (const DestinationSlot* slot = destination_containing(
                cell, limits, {t.grasp.x(), t.grasp.y(), z}, kDestinationMargin)) {
          char buf[200];
          std::snprintf(buf, sizeof buf,
                        " destination's walls (a %.2f m square around %s, cell.limits): the "
                        "gripper cannot reach down to it",
                        limits.destination_size, at(slot->position).c_str());
          return make_error("the " + label + " at " + at(c) + " is within " +
                            std::to_string(static_cast<int>(kDestinationMargin * 100)) +
                            " cm of the " + slot->location + buf);
        }
      }
      for (const auto& [point, yaw_at] :
           {std::pair{t.grasp, t.yaw}, std::pair{t.approach, t.yaw},
            std::pair{Eigen::Vector3d(t.grasp.x(), t.grasp.y(), travel), t.yaw}}) {
        if (auto s = reachable(point, yaw_at, "the " + label, c); !s) return s.error();
      }
      // The backend places with the gripper turned as far as the arm turns (no wrist roll).
      const double place_yaw = std::remainder(
          t.yaw + std::atan2(t.place.y(), t.place.x()) - std::atan2(t.grasp.y(), t.grasp.x()),
          2 * M_PI);
      for (const auto& point :
           {t.place, t.place_above, Eigen::Vector3d(t.place.x(), t.place.y(), travel)}) {
        if (auto s = reachable(point, place_yaw, "the " + dest_name, dest_pos); !s)
          return s.error();
      }
      intention.tasks.push_back(std::move(t));
    }
  }
  return intention;
}

Runnable runnable(const std::vector<Coverage>& coverage, const SemanticMap& map,
                  const CellGeometry& cell, const Kinematics& arm, const IntentionOptions& options,
                  const MotionLimits& limits) {
  // The destination on its own, with a small probe object at the table's centre: a
  // failure then is the destination's (the rule could never run), not an object's.
  SemanticMap probed = map;
  SceneObject probe;
  probe.id = std::numeric_limits<int>::min();
  probe.pose.translation() = 0.5 * (cell.table_min + cell.table_max) + Eigen::Vector3d(0, 0, 0.02);
  probe.extents = Eigen::Vector3d::Constant(0.04);
  probed.objects.push_back(probe);

  Runnable out;
  auto note = [&](const std::string& reason) {
    if (std::find(out.reasons.begin(), out.reasons.end(), reason) == out.reasons.end())
      out.reasons.push_back(reason);
  };
  for (const auto& c : coverage) {
    if (c.object_ids.empty()) continue;
    Coverage kept = c;
    kept.object_ids = {probe.id};
    if (auto destination = interpret({kept}, probed, cell, arm, options, limits); !destination) {
      note(destination.message());
      out.dropped_rules.push_back(c.rule.id);
      continue;
    }
    kept.object_ids.clear();
    for (int id : c.object_ids) {
      Coverage one = c;
      one.object_ids = {id};
      if (auto alone = interpret({one}, map, cell, arm, options, limits); alone) {
        kept.object_ids.push_back(id);
      } else {
        out.left_out.push_back(id);
        note(alone.message());
      }
    }
    if (!kept.object_ids.empty()) out.coverage.push_back(std::move(kept));
  }
  return out;
}

}  // namespace sortcell::program

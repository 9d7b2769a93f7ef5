#include "sortcell/scene/world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "sortcell/scene/atomic_file.hpp"
#include "yaml_util.hpp"

namespace sortcell::scene {
namespace {

using detail::diag;

Status check_keys(const std::string& file, const YAML::Node& map,
                  std::initializer_list<const char*> keys, const std::string& what) {
  for (const auto& kv : map) {
    const auto key = kv.first.Scalar();
    if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; })) {
      std::string expected;
      for (const char* k : keys) expected += (expected.empty() ? "" : ", ") + std::string(k);
      return make_error(
          diag(file, kv.first, what + ": unknown key '" + key + "' (expected " + expected + ")"));
    }
  }
  return {};
}

Result<Eigen::Isometry3d> parse_pose(const std::string& file, const YAML::Node& node) {
  if (!node.IsMap()) {
    return make_error(diag(file, node, "pose: expected a map of x, y, z, roll, pitch, yaw"));
  }
  if (auto s = check_keys(file, node, {"x", "y", "z", "roll", "pitch", "yaw"}, "pose"); !s) {
    return s.error();
  }
  double v[6] = {0, 0, 0, 0, 0, 0};
  const char* keys[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int i = 0; i < 6; ++i) {
    if (!node[keys[i]]) continue;
    auto n = detail::get_number(file, node[keys[i]], std::string("pose ") + keys[i]);
    if (!n) return n.error();
    if (!std::isfinite(*n)) return make_error(diag(file, node[keys[i]], "pose: must be finite"));
    v[i] = *n;
  }
  return pose_from_xyz_rpy(v[0], v[1], v[2], v[3], v[4], v[5]);
}

Result<WorldObjectSpec> parse_object(const std::string& file, const YAML::Node& node) {
  if (!node.IsMap()) {
    return make_error(
        diag(file, node, "objects: each entry must be a map {name, colour, size, count}"));
  }
  if (auto s = check_keys(file, node, {"name", "colour", "size", "model", "count", "pose", "scale"},
                          "object");
      !s) {
    return s.error();
  }
  WorldObjectSpec o;
  o.line = node.Mark().line + 1;
  if (!node["name"]) return make_error(diag(file, node, "object: missing key 'name'"));
  for (auto [key, target] : {std::pair{"name", &o.name}, std::pair{"colour", &o.colour},
                             std::pair{"size", &o.size}, std::pair{"model", &o.model}}) {
    if (!node[key]) continue;
    auto s = detail::get_string(file, node[key], key);
    if (!s) return s.error();
    *target = *s;
  }
  if (o.name.empty()) return make_error(diag(file, node["name"], "object: 'name' is empty"));
  if (!o.size.empty() && o.size != "big" && o.size != "small") {
    return make_error(
        diag(file, node["size"], "size: expected big or small, found '" + o.size + "'"));
  }
  if (node["count"] && node["pose"]) {
    return make_error(diag(file, node["pose"], "object: give either 'count' or 'pose', not both"));
  }
  if (node["count"]) {
    auto n = detail::get_number(file, node["count"], "count");
    if (!n) return n.error();
    if (*n < 1 || *n > 1000 || std::floor(*n) != *n) {
      return make_error(diag(file, node["count"], "count: expected an integer from 1 to 1000"));
    }
    o.count = static_cast<int>(*n);
  }
  if (node["pose"]) {
    auto p = parse_pose(file, node["pose"]);
    if (!p) return p.error();
    o.pose = *p;
  }
  if (node["scale"]) {
    auto n = detail::get_number(file, node["scale"], "scale");
    if (!n) return n.error();
    if (!(*n > 0.05 && *n < 20)) {
      return make_error(diag(file, node["scale"], "scale: expected a number between 0.05 and 20"));
    }
    o.scale = *n;
  }
  return o;
}

Result<WorldBoardSpec> parse_board(const std::string& file, const YAML::Node& node) {
  if (!node.IsMap()) {
    return make_error(
        diag(file, node, "boards: each entry must be a map {rows, cols, square, pose}"));
  }
  if (auto s = check_keys(file, node, {"rows", "cols", "square", "pose"}, "board"); !s) {
    return s.error();
  }
  WorldBoardSpec b;
  for (auto [key, target] : {std::pair{"rows", &b.rows}, std::pair{"cols", &b.cols}}) {
    if (!node[key]) continue;
    auto n = detail::get_number(file, node[key], key);
    if (!n) return n.error();
    if (*n < 3 || *n > 60 || std::floor(*n) != *n) {
      return make_error(
          diag(file, node[key], std::string(key) + ": expected an integer from 3 to 60"));
    }
    *target = static_cast<int>(*n);
  }
  if (node["square"]) {
    auto n = detail::get_number(file, node["square"], "square");
    if (!n) return n.error();
    if (!(*n >= 0.002 && *n <= 0.5)) {
      return make_error(diag(file, node["square"], "square: expected 0.002 to 0.5 (m)"));
    }
    b.square = *n;
  }
  if (!node["pose"]) return make_error(diag(file, node, "board: missing key 'pose'"));
  auto p = parse_pose(file, node["pose"]);
  if (!p) return p.error();
  b.pose = *p;
  return b;
}

// ----- state file -----

std::string num(double v) { return fmt::format("{}", v); }

void emit_pose(YAML::Emitter& out, const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d t = pose.translation();
  const Eigen::Quaterniond q(pose.rotation());
  out << YAML::Flow << YAML::BeginSeq << num(t.x()) << num(t.y()) << num(t.z()) << num(q.x())
      << num(q.y()) << num(q.z()) << num(q.w()) << YAML::EndSeq;
}

void emit_point(YAML::Emitter& out, const Eigen::Vector3d& p) {
  out << YAML::Flow << YAML::BeginSeq << num(p.x()) << num(p.y()) << num(p.z()) << YAML::EndSeq;
}

Result<Eigen::Vector3d> read_point(const std::string& file, const YAML::Node& node,
                                   const std::string& key) {
  auto v = detail::get_numbers(file, node, key);
  if (!v) return v.error();
  if (v->size() != 3) return make_error(diag(file, node, "expected [x, y, z]"));
  return Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
}

Result<Eigen::Isometry3d> read_pose(const std::string& file, const YAML::Node& node) {
  auto v = detail::get_numbers(file, node, "pose");
  if (!v) return v.error();
  if (v->size() != 7)
    return make_error(diag(file, node, "pose: expected [x, y, z, qx, qy, qz, qw]"));
  const auto& a = *v;
  Eigen::Quaterniond q(a[6], a[3], a[4], a[5]);
  if (q.norm() < 1e-9) return make_error(diag(file, node, "pose: zero quaternion"));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(a[0], a[1], a[2]);
  return pose;
}

const char* where_name(WorldObject::Where w) {
  switch (w) {
    case WorldObject::Where::Table:
      return "table";
    case WorldObject::Where::Held:
      return "held";
    case WorldObject::Where::Destination:
      return "destination";
  }
  return "table";
}

double horizontal_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a.head<2>() - b.head<2>()).norm();
}

std::string describe(const WorldObject& o) {
  std::string label = o.colour.empty() ? o.name : o.colour + " " + o.name;
  return fmt::format("{} {}", label, o.id);
}

}  // namespace

Eigen::Isometry3d pose_from_xyz_rpy(double x, double y, double z, double roll_deg, double pitch_deg,
                                    double yaw_deg) {
  constexpr double kDeg = M_PI / 180.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

// ----- world spec -----

WorldSpec default_world_spec() {
  WorldSpec spec;
  spec.destinations = {{"basket", "left"}, {"basket", "right"}};
  return spec;
}

Result<WorldSpec> parse_world_spec(const YAML::Node& node, const std::string& file) {
  WorldSpec spec;
  spec.file = file;
  if (node.IsNull()) return make_error(diag(file, node, "world: the file is empty"));
  if (!node.IsMap()) {
    return make_error(diag(file, node, "world: expected a map with objects and destinations"));
  }
  if (auto s = check_keys(file, node, {"seed", "objects", "destinations", "boards"}, "world"); !s) {
    return s.error();
  }
  if (node["seed"]) {
    auto n = detail::get_number(file, node["seed"], "seed");
    if (!n) return n.error();
    if (*n < 0 || std::floor(*n) != *n || *n > 9.0e15) {
      return make_error(diag(file, node["seed"], "seed: expected a non-negative integer"));
    }
    spec.seed = static_cast<std::uint64_t>(*n);
  }
  if (const auto objects = node["objects"]) {
    if (!objects.IsSequence() && !objects.IsNull()) {
      return make_error(diag(file, objects, "objects: expected a list"));
    }
    for (const auto& item : objects) {
      auto o = parse_object(file, item);
      if (!o) return o.error();
      spec.objects.push_back(std::move(*o));
    }
  }
  if (const auto destinations = node["destinations"]) {
    if (!destinations.IsSequence()) {
      return make_error(diag(file, destinations, "destinations: expected a list"));
    }
    std::set<std::string> locations;
    for (const auto& item : destinations) {
      if (!item.IsMap()) {
        return make_error(diag(file, item, "destinations: each entry must be {name, location}"));
      }
      if (auto s = check_keys(file, item, {"name", "location"}, "destination"); !s)
        return s.error();
      if (!item["location"]) return make_error(diag(file, item, "destination: missing 'location'"));
      WorldDestinationSpec d;
      auto location = detail::get_string(file, item["location"], "location");
      if (!location) return location.error();
      d.location = *location;
      if (item["name"]) {
        auto name = detail::get_string(file, item["name"], "name");
        if (!name) return name.error();
        d.name = *name;
      }
      if (d.name.empty() || d.location.empty()) {
        return make_error(diag(file, item, "destination: name and location must not be empty"));
      }
      if (!locations.insert(d.location).second) {
        return make_error(diag(file, item["location"],
                               "destination: two containers in the '" + d.location + "' slot"));
      }
      spec.destinations.push_back(std::move(d));
    }
  } else {
    spec.destinations = default_world_spec().destinations;
  }
  if (const auto boards = node["boards"]) {
    if (!boards.IsSequence()) return make_error(diag(file, boards, "boards: expected a list"));
    for (const auto& item : boards) {
      auto b = parse_board(file, item);
      if (!b) return b.error();
      spec.boards.push_back(*b);
    }
  }
  return spec;
}

Result<WorldSpec> read_world_spec(const std::filesystem::path& path) {
  auto doc = detail::load_yaml_file(path.string());
  if (!doc) return doc.error();
  return parse_world_spec(*doc, path.string());
}

Result<std::vector<WorldDestination>> place_destinations(const WorldSpec& spec,
                                                         const CellGeometry& cell) {
  std::vector<WorldDestination> out;
  for (const auto& d : spec.destinations) {
    const auto slot =
        std::find_if(cell.slots.begin(), cell.slots.end(),
                     [&](const DestinationSlot& s) { return s.location == d.location; });
    if (slot == cell.slots.end()) {
      std::string known;
      for (const auto& s : cell.slots) known += (known.empty() ? "" : ", ") + s.location;
      return make_error(Diagnostic{spec.file.empty() ? "world" : spec.file.string(), 0, 0,
                                   "the cell has no '" + d.location + "' slot for the " + d.name +
                                       " (slots: " + (known.empty() ? "none" : known) + ")"}
                            .format());
    }
    out.push_back({d.name, d.location, slot->position});
  }
  return out;
}

// ----- SimWorld -----

SimWorld::SimWorld(std::filesystem::path file, CellGeometry cell)
    : file_(std::move(file)), cell_(std::move(cell)) {}

Result<std::unique_ptr<SimWorld>> SimWorld::open(const std::filesystem::path& state_dir,
                                                 const CellGeometry& cell) {
  std::unique_ptr<SimWorld> world(new SimWorld(state_dir / "world.yaml", cell));
  std::error_code ec;
  if (!std::filesystem::exists(world->file_, ec)) return world;
  if (auto loaded = world->load(); !loaded) {
    // Keep the evidence: move it aside under the first free name.
    std::filesystem::path aside;
    for (int n = 1;; ++n) {
      aside = world->file_;
      aside += ".corrupt-" + std::to_string(n);
      if (!std::filesystem::exists(aside, ec)) break;
    }
    std::filesystem::rename(world->file_, aside, ec);
    return make_error(loaded.message() + (ec ? " (could not move it aside: " + ec.message() + ")"
                                             : "; the file was kept as " + aside.string() +
                                                   " and the world starts empty"));
  }
  return world;
}

Status SimWorld::load() {
  const std::string file = file_.string();
  auto doc = detail::load_yaml_file(file);
  if (!doc) return doc.error();
  const YAML::Node& root = *doc;
  if (!root.IsMap() || !root["version"]) {
    return make_error(diag(file, root, "not a world state file (no 'version')"));
  }
  auto version = detail::get_number(file, root["version"], "version");
  if (!version) return version.error();
  if (*version != kFormatVersion) {
    return make_error(diag(file, root["version"],
                           fmt::format("world state version {} is not supported (expected {})",
                                       *version, kFormatVersion)));
  }
  std::vector<WorldObject> objects;
  std::vector<WorldDestination> destinations;
  for (const auto& d : root["destinations"]) {
    WorldDestination out;
    auto name = detail::get_string(file, d["name"], "name");
    auto location = detail::get_string(file, d["location"], "location");
    auto position = read_point(file, d["position"], "position");
    if (!name) return name.error();
    if (!location) return location.error();
    if (!position) return position.error();
    out.name = *name;
    out.location = *location;
    out.position = *position;
    destinations.push_back(std::move(out));
  }
  int held_count = 0;
  for (const auto& o : root["objects"]) {
    WorldObject out;
    auto id = detail::get_number(file, o["id"], "id");
    if (!id) return id.error();
    out.id = static_cast<int>(*id);
    for (auto [key, target] : {std::pair{"name", &out.name}, std::pair{"colour", &out.colour},
                               std::pair{"size", &out.size_class}, std::pair{"model", &out.model},
                               std::pair{"location", &out.location}}) {
      if (!o[key]) continue;
      auto s = detail::get_string(file, o[key], key);
      if (!s) return s.error();
      *target = *s;
    }
    auto scale = detail::get_number(file, o["scale"], "scale");
    if (!scale) return scale.error();
    out.scale = *scale;
    auto where = detail::get_string(file, o["where"], "where");
    if (!where) return where.error();
    if (*where == "table") {
      out.where = WorldObject::Where::Table;
    } else if (*where == "held") {
      out.where = WorldObject::Where::Held;
      ++held_count;
    } else if (*where == "destination") {
      out.where = WorldObject::Where::Destination;
    } else {
      return make_error(diag(file, o["where"], "where: expected table, held or destination"));
    }
    auto pose = read_pose(file, o["pose"]);
    if (!pose) return pose.error();
    out.pose = *pose;
    if (o["box_centre"]) {  // absent in state saved before it was kept: the origin
      auto c = read_point(file, o["box_centre"], "box_centre");
      if (!c) return c.error();
      out.box_centre = *c;
    }
    auto picked = read_pose(file, o["picked_from"]);
    if (!picked) return picked.error();
    out.picked_from = *picked;
    objects.push_back(std::move(out));
  }
  if (held_count > 1) return make_error(diag(file, root, "more than one object is held"));
  std::uint64_t revision = 0;
  if (root["revision"]) {
    auto r = detail::get_number(file, root["revision"], "revision");
    if (!r) return r.error();
    revision = static_cast<std::uint64_t>(*r);
  }
  objects_ = std::move(objects);
  destinations_ = std::move(destinations);
  revision_ = revision;
  return {};
}

Status SimWorld::save() const {
  YAML::Emitter out;
  out << YAML::Comment("sortcell simulated world; rewritten after every change");
  out << YAML::BeginMap;
  out << YAML::Key << "version" << YAML::Value << kFormatVersion;
  out << YAML::Key << "revision" << YAML::Value << revision_;
  out << YAML::Key << "destinations" << YAML::Value << YAML::BeginSeq;
  for (const auto& d : destinations_) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << d.name << YAML::Key
        << "location" << YAML::Value << d.location << YAML::Key << "position" << YAML::Value;
    emit_point(out, d.position);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : objects_) {
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << o.id;
    out << YAML::Key << "name" << YAML::Value << o.name;
    out << YAML::Key << "colour" << YAML::Value << o.colour;
    out << YAML::Key << "size" << YAML::Value << o.size_class;
    out << YAML::Key << "model" << YAML::Value << o.model;
    out << YAML::Key << "scale" << YAML::Value << num(o.scale);
    out << YAML::Key << "box_centre" << YAML::Value;
    emit_point(out, o.box_centre);
    out << YAML::Key << "where" << YAML::Value << where_name(o.where);
    out << YAML::Key << "location" << YAML::Value << o.location;
    out << YAML::Key << "pose" << YAML::Value;
    emit_pose(out, o.pose);
    out << YAML::Key << "picked_from" << YAML::Value;
    emit_pose(out, o.picked_from);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return write_file_atomic(file_, std::string(out.c_str()) + "\n");
}

Status SimWorld::reset(std::vector<WorldObject> objects,
                       std::vector<WorldDestination> destinations) {
  std::set<int> used;
  for (const auto& o : objects) {
    if (o.id > 0) used.insert(o.id);
  }
  if (used.size() != static_cast<std::size_t>(std::count_if(
                         objects.begin(), objects.end(), [](const auto& o) { return o.id > 0; }))) {
    used.clear();  // duplicates: renumber everything
    for (auto& o : objects) o.id = 0;
  }
  int next = 1;
  int held_count = 0;
  for (auto& o : objects) {
    if (o.id <= 0) {
      while (used.count(next)) ++next;
      o.id = next;
      used.insert(next);
    }
    held_count += o.where == WorldObject::Where::Held;
  }
  if (held_count > 1) return make_error("world: more than one object is held");
  objects_ = std::move(objects);
  destinations_ = std::move(destinations);
  ++revision_;
  return save();
}

Status SimWorld::restore_held() {
  for (auto& o : objects_) {
    if (o.where != WorldObject::Where::Held) continue;
    o.where = WorldObject::Where::Table;
    o.pose = o.picked_from;
    o.location.clear();
    ++revision_;
    return save();
  }
  return {};
}

std::vector<WorldObject> SimWorld::objects() const { return objects_; }
std::vector<WorldDestination> SimWorld::destinations() const { return destinations_; }

std::vector<WorldObject> SimWorld::on_table() const {
  std::vector<WorldObject> out;
  std::copy_if(objects_.begin(), objects_.end(), std::back_inserter(out),
               [](const WorldObject& o) { return o.where == WorldObject::Where::Table; });
  return out;
}

std::optional<int> SimWorld::held() const {
  for (const auto& o : objects_) {
    if (o.where == WorldObject::Where::Held) return o.id;
  }
  return std::nullopt;
}

Result<int> SimWorld::grasp_at(const Eigen::Vector3d& tool_point, double radius) {
  if (auto h = held()) {
    return make_error(fmt::format("the gripper already holds object {}", *h));
  }
  WorldObject* best = nullptr;
  double best_distance = 0;
  for (auto& o : objects_) {
    if (o.where != WorldObject::Where::Table) continue;
    const double d = horizontal_distance(o.centre(), tool_point);
    if (!best || d < best_distance) {
      best = &o;
      best_distance = d;
    }
  }
  if (!best || best_distance > radius) {
    return make_error(fmt::format("nothing to grasp within {:.3f} m of ({:.3f}, {:.3f}, {:.3f}){}",
                                  radius, tool_point.x(), tool_point.y(), tool_point.z(),
                                  best ? fmt::format("; the nearest object, {}, is {:.3f} m away",
                                                     describe(*best), best_distance)
                                       : std::string("; the table is empty")));
  }
  best->where = WorldObject::Where::Held;
  best->picked_from = best->pose;
  ++revision_;
  if (auto s = save(); !s) return s.error();
  return best->id;
}

Result<WorldObject> SimWorld::release_at(const Eigen::Vector3d& tool_point) {
  auto it = std::find_if(objects_.begin(), objects_.end(),
                         [](const WorldObject& o) { return o.where == WorldObject::Where::Held; });
  if (it == objects_.end()) return make_error("release: the gripper holds nothing");
  const WorldDestination* into = nullptr;
  for (const auto& d : destinations_) {
    if (horizontal_distance(d.position, tool_point) <= container_radius_ &&
        (!into || horizontal_distance(d.position, tool_point) <
                      horizontal_distance(into->position, tool_point))) {
      into = &d;
    }
  }
  it->pose = it->picked_from;
  // Set down with its box centre below the tool (or over the container).
  const Eigen::Vector2d offset = (it->centre() - it->pose.translation()).head<2>();
  if (into) {
    it->where = WorldObject::Where::Destination;
    it->location = into->location;
    it->pose.translation() =
        Eigen::Vector3d(into->position.x() - offset.x(), into->position.y() - offset.y(),
                        into->position.z() + it->picked_from.translation().z());
  } else {
    it->where = WorldObject::Where::Table;
    it->location.clear();
    it->pose.translation().head<2>() = tool_point.head<2>() - offset;
  }
  ++revision_;
  if (auto s = save(); !s) return s.error();
  return *it;
}

}  // namespace sortcell::scene

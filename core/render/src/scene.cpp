#include "sortcell/render/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "sortcell/render/procedural.hpp"
#include "sortcell/scene/atomic_file.hpp"
#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene/semantic_map_io.hpp"

namespace sortcell::render {
namespace fs = std::filesystem;

CellGeometry default_cell() {
  CellGeometry cell;
  cell.camera = look_at_camera({1.25, 0.0, 0.75}, {0.55, 0.0, 0.0});
  cell.slots = {{"left", {0.35, 0.65, 0.0}},
                {"right", {0.35, -0.65, 0.0}},
                {"back", {-0.45, 0.0, 0.0}},
                {"front", {0.95, 0.0, 0.0}}};
  return cell;
}

CellGeometry complete_cell(CellGeometry cell) {
  const CellGeometry d = default_cell();
  if (cell.camera.T_robot_camera.isApprox(Eigen::Isometry3d::Identity())) {
    cell.camera.T_robot_camera = d.camera.T_robot_camera;
  }
  if (cell.slots.empty()) cell.slots = d.slots;
  return cell;
}

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Points spread over a mesh's surface (vertices and face interiors), about `step` apart,
// in the model frame. Used for footprints and for resting objects on what lies below.
std::vector<Eigen::Vector3f> surface_samples(const Mesh& mesh, float step) {
  std::vector<Eigen::Vector3f> out = mesh.positions;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3f &a = mesh.positions[f[0]], &b = mesh.positions[f[1]],
                          &c = mesh.positions[f[2]];
    const float edge = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::min(64, static_cast<int>(std::ceil(edge / step)));
    for (int i = 1; i < n; ++i) {
      for (int j = 1; i + j < n; ++j) {
        const float u = static_cast<float>(i) / n, v = static_cast<float>(j) / n;
        out.push_back(a + u * (b - a) + v * (c - a));
      }
    }
  }
  return out;
}

// The highest surface below each cell of a grid over the table (piles rest on it).
class HeightField {
 public:
  HeightField(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double table_z, double cell)
      : min_(min), cell_(cell), table_z_(table_z) {
    nx_ = static_cast<int>(std::ceil((max.x() - min.x()) / cell)) + 1;
    ny_ = static_cast<int>(std::ceil((max.y() - min.y()) / cell)) + 1;
    h_.assign(static_cast<std::size_t>(nx_) * ny_, table_z);
  }
  double at(double x, double y) const {
    const int i = index(x, y);
    return i < 0 ? table_z_ : h_[i];
  }
  void raise(double x, double y, double z) {
    const int i = index(x, y);
    if (i >= 0) h_[i] = std::max(h_[i], z);
  }

 private:
  int index(double x, double y) const {
    const int i = static_cast<int>(std::floor((x - min_.x()) / cell_));
    const int j = static_cast<int>(std::floor((y - min_.y()) / cell_));
    if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return -1;
    return j * nx_ + i;
  }
  Eigen::Vector2d min_;
  double cell_, table_z_;
  int nx_ = 0, ny_ = 0;
  std::vector<double> h_;
};

struct Candidate {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  double scale = 1.0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // footprint centre
  double radius = 0.0;                               // footprint radius
};

// Rotation and scale drawn for an object; the footprint in the rotated frame.
Candidate orient(const std::vector<Eigen::Vector3f>& samples, double scale, Random& rng,
                 const PlacementOptions& options) {
  Candidate c;
  c.scale = scale;
  const double yaw = rng.uniform(-std::numbers::pi, std::numbers::pi);
  Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (options.max_tilt_deg > 0) {
    const double axis = rng.uniform(0, 2 * std::numbers::pi);
    const double tilt = rng.uniform(0, options.max_tilt_deg) * kDeg;
    r = Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(axis), std::sin(axis), 0)) * r;
  }
  c.pose.linear() = r;
  Eigen::AlignedBox2d box;
  for (const auto& s : samples) box.extend((r * (scale * s.cast<double>())).head<2>());
  c.centre = box.center();
  for (const auto& s : samples) {
    c.radius = std::max(c.radius, ((r * (scale * s.cast<double>())).head<2>() - c.centre).norm());
  }
  return c;
}

// Moves the candidate so its footprint centre is at xy and it rests on `heights`.
void settle(Candidate& c, const Eigen::Vector2d& xy, const std::vector<Eigen::Vector3f>& samples,
            const HeightField& heights) {
  c.pose.translation().head<2>() = xy - c.centre;
  c.pose.translation().z() = 0;
  double lift = -1e9;
  for (const auto& s : samples) {
    const Eigen::Vector3d p = c.pose * (c.scale * s.cast<double>());
    lift = std::max(lift, heights.at(p.x(), p.y()) - p.z());
  }
  c.pose.translation().z() = lift;
}

void imprint(const Candidate& c, const std::vector<Eigen::Vector3f>& samples,
             HeightField& heights) {
  for (const auto& s : samples) {
    const Eigen::Vector3d p = c.pose * (c.scale * s.cast<double>());
    heights.raise(p.x(), p.y(), p.z());
  }
}

double size_scale(const std::string& size) {
  if (size == "big") return kBigScale;
  if (size == "small") return kSmallScale;
  return 1.0;
}

scene::WorldObjectSpec object_spec(const ModelInfo& info, const std::string& colour) {
  scene::WorldObjectSpec o;
  o.name = info.name;
  o.colour = colour;
  o.model = info.model;
  return o;
}

std::string where(const scene::WorldSpec& spec, int line) {
  std::string file = spec.file.empty() ? std::string("world spec") : spec.file.string();
  return Diagnostic{file, line, 0, ""}.format();
}

}  // namespace

Result<std::vector<WorldObject>> place_objects(const scene::WorldSpec& spec,
                                               const CellGeometry& cell, std::uint64_t seed) {
  auto catalogue = ModelCatalogue::open_default();
  if (!catalogue) return catalogue.error();
  return place_objects(spec, cell, seed, **catalogue, PlacementOptions{});
}

Result<std::vector<WorldObject>> place_objects(const scene::WorldSpec& spec,
                                               const CellGeometry& cell, std::uint64_t seed,
                                               const ModelCatalogue& catalogue,
                                               const PlacementOptions& options) {
  Random rng(seed);
  const Eigen::Vector2d lo = cell.table_min.head<2>(), hi = cell.table_max.head<2>();
  const double table_z = cell.table_min.z();
  HeightField heights(lo - Eigen::Vector2d::Constant(0.3), hi + Eigen::Vector2d::Constant(0.3),
                      table_z, 0.004);
  struct Placed {
    Eigen::Vector2d xy;
    double radius;
    int pile;
  };
  std::vector<Placed> placed;
  std::vector<WorldObject> out;
  std::vector<std::size_t> pending;  // indices into out of objects without a pose
  std::vector<std::vector<Eigen::Vector3f>> samples;

  for (const auto& entry : spec.objects) {
    auto model = catalogue.resolve(entry.name, entry.colour, entry.model);
    if (!model) return make_error(where(spec, entry.line) + model.message());
    const ModelInfo& info = *catalogue.info(*model);
    auto mesh = catalogue.mesh(*model, entry.colour);
    if (!mesh) return make_error(where(spec, entry.line) + mesh.message());
    if (!entry.size.empty() && entry.size != "big" && entry.size != "small") {
      return make_error(where(spec, entry.line) + "size must be big or small, not '" + entry.size +
                        "'");
    }
    for (int k = 0; k < (entry.pose ? 1 : entry.count); ++k) {
      WorldObject o;
      o.id = static_cast<int>(out.size()) + 1;
      o.name = info.name;
      o.colour = entry.colour.empty() ? info.colour : entry.colour;
      o.size_class = entry.size;
      o.model = *model;
      o.scale = entry.scale * size_scale(entry.size);
      if (auto box = catalogue.box(*model)) o.box_centre = box->center().cast<double>();
      samples.push_back(surface_samples(**mesh, 0.006f));
      if (entry.pose) {
        o.pose = *entry.pose;
        Candidate c;
        c.pose = o.pose;
        c.scale = o.scale;
        imprint(c, samples.back(), heights);
        Eigen::AlignedBox2d box;
        for (const auto& s : samples.back())
          box.extend((o.pose * (o.scale * s.cast<double>())).head<2>());
        placed.push_back({box.center(), 0.5 * box.sizes().norm(), -1});
      } else {
        pending.push_back(out.size());
      }
      out.push_back(o);
    }
  }

  // Piles: a few objects each, at most four.
  int pile = -1, left_in_pile = 0;
  for (std::size_t idx : pending) {
    WorldObject& o = out[idx];
    const auto& s = samples[idx];
    if (options.size_jitter > 0)
      o.scale *= 1.0 + rng.uniform(-options.size_jitter, options.size_jitter);
    bool done = false;
    if (options.piles && left_in_pile == 0) {
      ++pile;
      left_in_pile = rng.integer(1, 4);
    }
    for (int attempt = 0; attempt < 2000 && !done; ++attempt) {
      Candidate c = orient(s, o.scale, rng, options);
      const double r = c.radius;
      if (hi.x() - lo.x() < 2 * r || hi.y() - lo.y() < 2 * r) break;
      Eigen::Vector2d xy;
      // Join the current pile: beside or partly on top of one of its members.
      std::vector<const Placed*> members;
      for (const auto& p : placed) {
        if (options.piles && p.pile == pile) members.push_back(&p);
      }
      if (!members.empty() && attempt < 1500) {
        const Placed& m = *members[rng.integer(0, static_cast<int>(members.size()) - 1)];
        const double a = rng.uniform(0, 2 * std::numbers::pi);
        const double d = (m.radius + r) * rng.uniform(0.45, 0.95);
        xy = m.xy + d * Eigen::Vector2d(std::cos(a), std::sin(a));
        if ((xy.array() - r < lo.array()).any() || (xy.array() + r > hi.array()).any()) continue;
        // Not into another pile.
        bool clear = true;
        for (const auto& p : placed) {
          if (p.pile != pile && (p.xy - xy).norm() < p.radius + r + options.gap) clear = false;
        }
        if (!clear) continue;
      } else {
        xy = Eigen::Vector2d(rng.uniform(lo.x() + r, hi.x() - r),
                             rng.uniform(lo.y() + r, hi.y() - r));
        bool clear = true;
        for (const auto& p : placed) {
          if ((p.xy - xy).norm() < p.radius + r + options.gap) clear = false;
        }
        if (!clear) continue;
      }
      settle(c, xy, s, heights);
      imprint(c, s, heights);
      o.pose = c.pose;
      placed.push_back({xy, r, options.piles ? pile : -1});
      done = true;
    }
    if (!done) {
      return make_error(where(spec, 0) + "no room on the table for object " + std::to_string(o.id) +
                        " (" + o.name + ") after 2000 tries: " + std::to_string(out.size()) +
                        " objects do not fit apart");
    }
    if (options.piles) --left_in_pile;
  }
  return out;
}

scene::WorldSpec random_fruit_spec(int count, std::uint64_t seed, const ModelCatalogue& catalogue) {
  Random rng(seed ^ 0x5eedf00dULL);
  const auto fruit = catalogue.fruit();
  scene::WorldSpec spec = scene::default_world_spec();
  spec.seed = seed;
  for (int i = 0; i < count; ++i) {
    const ModelInfo& info =
        *catalogue.info(fruit[rng.integer(0, static_cast<int>(fruit.size()) - 1)]);
    spec.objects.push_back(object_spec(info, info.colour));
  }
  return spec;
}

Result<scene::WorldSpec> dataset_spec(const std::string& set, std::uint64_t seed,
                                      const ModelCatalogue& catalogue) {
  if (set == "A") return random_fruit_spec(1, seed, catalogue);
  if (set == "B") return random_fruit_spec(3, seed, catalogue);
  if (set == "C") return random_fruit_spec(5, seed, catalogue);
  if (set == "D") return random_fruit_spec(7, seed, catalogue);
  if (set != "H") return make_error("unknown dataset '" + set + "' (expected A, B, C, D or H)");
  Random rng(seed ^ 0x4a5dULL);
  const int fruit = rng.integer(10, 15);
  scene::WorldSpec spec = random_fruit_spec(fruit - 2, seed, catalogue);
  // Red and green apples mixed, whatever else was drawn.
  for (const char* model : {"013_apple", "013_apple_green"}) {
    const ModelInfo& info = *catalogue.info(model);
    spec.objects.insert(
        spec.objects.begin() + rng.integer(0, static_cast<int>(spec.objects.size())),
        object_spec(info, info.colour));
  }
  // Distractors, some in fruit-like colours.
  static const char* colours[] = {"red", "orange", "yellow", "green", "blue", "white", "brown"};
  const auto kinds = catalogue.distractors();
  const int distractors = rng.integer(2, 4);
  for (int i = 0; i < distractors; ++i) {
    const ModelInfo& info =
        *catalogue.info(kinds[rng.integer(0, static_cast<int>(kinds.size()) - 1)]);
    spec.objects.push_back(object_spec(info, colours[rng.integer(0, 6)]));
  }
  return spec;
}

PlacementOptions dataset_placement(const std::string& set) {
  PlacementOptions options;
  if (set == "H") {
    options.piles = true;
    options.gap = 0.01;
    options.max_tilt_deg = 30.0;
    options.size_jitter = 0.15;
  }
  return options;
}

Result<std::vector<Instance>> world_instances(const std::vector<WorldObject>& objects,
                                              const std::vector<WorldDestination>& destinations,
                                              const CellGeometry& cell,
                                              const ModelCatalogue& catalogue) {
  std::vector<Instance> out;
  // The table top: a plane 4 m across, so it fills the view beyond the work area and slots.
  static const auto table = std::make_shared<Mesh>(
      make_table({-2.0f, -2.0f}, {2.0f, 2.0f}, {0.70f, 0.66f, 0.58f}, 0.05f));
  Instance t;
  t.mesh = table;
  t.pose.translation() = Eigen::Vector3d(0, 0, cell.table_min.z());
  t.label = 0;
  out.push_back(t);
  for (std::size_t i = 0; i < destinations.size(); ++i) {
    Instance c;
    c.mesh = catalogue.container(destinations[i].name);
    c.pose.translation() = destinations[i].position;
    c.label = 1000 + static_cast<int>(i);
    out.push_back(c);
  }
  for (const auto& o : objects) {
    if (o.where == WorldObject::Where::Held) continue;
    auto mesh = catalogue.mesh(o.model, o.colour);
    if (!mesh) return mesh.error();
    Instance inst;
    inst.mesh = *mesh;
    inst.pose = o.pose;
    inst.scale = o.scale;
    inst.label = o.id;
    out.push_back(inst);
  }
  return out;
}

SemanticMap truth_map(const std::vector<WorldObject>& objects,
                      const std::vector<WorldDestination>& destinations,
                      const ModelCatalogue& catalogue) {
  SemanticMap map;
  map.frame = "robot";
  int next_id = 1;
  for (const auto& o : objects) {
    if (o.where != WorldObject::Where::Table) continue;
    const ModelInfo* info = catalogue.info(o.model);
    auto box = catalogue.box(o.model);
    if (!info || !box) continue;
    SceneObject s;
    s.id = o.id;
    const bool distractor = info->category == "distractor";
    s.category = info->category;
    s.name = distractor ? "unknown" : info->name;
    s.colour = o.colour;
    s.shape = info->shape;
    s.size_class = o.size_class;
    s.model = o.model;
    s.pose = Eigen::Isometry3d::Identity();
    s.pose.linear() = o.pose.linear();
    s.pose.translation() = o.pose * (o.scale * box->center().cast<double>());
    s.extents = o.scale * box->sizes().cast<double>();
    s.confidence = 1.0;
    if (distractor) s.extra["kind"] = info->name;
    map.objects.push_back(s);
    next_id = std::max(next_id, o.id + 1);
  }
  for (const auto& d : destinations) {
    SceneObject s;
    s.id = next_id++;
    s.category = "container";
    s.name = d.name;
    s.location = d.location;
    s.shape = "box";
    const Eigen::Vector3f size = catalogue.container_size(d.name);
    s.pose.translation() = d.position + Eigen::Vector3d(0, 0, 0.5 * size.z());
    s.extents = size.cast<double>();
    s.confidence = 1.0;
    map.objects.push_back(s);
  }
  return map;
}

namespace {

int pixels_of(const Rendering& rendering, int label) {
  return static_cast<int>(std::count(rendering.labels.begin(), rendering.labels.end(), label));
}

}  // namespace

void mark_visible(SemanticMap& truth, const std::vector<Instance>& instances, const Rendering& seen,
                  const Camera& camera, const RenderOptions& options) {
  for (auto& o : truth.objects) {
    if (o.category == "container") continue;
    const auto inst = std::find_if(instances.begin(), instances.end(),
                                   [&](const Instance& i) { return i.label == o.id; });
    if (inst == instances.end()) continue;
    const int alone = pixels_of(render({*inst}, camera, options), o.id);
    const double visible =
        alone > 0 ? std::min(1.0, static_cast<double>(pixels_of(seen, o.id)) / alone) : 0.0;
    char text[16];
    std::snprintf(text, sizeof text, "%.3f", visible);
    o.extra["visible"] = text;
  }
}

Result<SyntheticScene> synthesise(const scene::WorldSpec& spec, const CellGeometry& cell,
                                  std::uint64_t seed, const ModelCatalogue& catalogue,
                                  const PlacementOptions& placement, RenderOptions render_options) {
  SyntheticScene out;
  auto objects = place_objects(spec, cell, seed, catalogue, placement);
  if (!objects) return objects.error();
  auto destinations = scene::place_destinations(spec, cell);
  if (!destinations) return destinations.error();
  out.objects = std::move(*objects);
  out.destinations = std::move(*destinations);
  out.camera = cell.camera;
  auto instances = world_instances(out.objects, out.destinations, cell, catalogue);
  if (!instances) return instances.error();
  out.boards = spec.boards;
  for (auto& b : board_instances(spec.boards)) instances->push_back(std::move(b));
  // The sensor noise draws from its own stream, so it does not depend on the placement's.
  render_options.seed = seed ^ 0x9e3779b97f4a7c15ULL;
  const Rendering seen = render(*instances, out.camera, render_options);
  out.cloud = seen.cloud;
  out.truth = truth_map(out.objects, out.destinations, catalogue);
  mark_visible(out.truth, *instances, seen, out.camera, render_options);
  return out;
}

Status write_scene(const fs::path& dir, const SyntheticScene& scene) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return make_error(dir.string() + ": error: cannot create folder: " + ec.message());
  if (auto s = scene::save_cloud_binary(dir / "scene.pcd", *scene.cloud); !s) return s;
  if (auto s = scene::write_semantic_map(dir / "truth.xml", scene.truth); !s) return s;
  if (!scene.boards.empty()) {
    YAML::Emitter out;
    out << YAML::BeginMap << YAML::Key << "boards" << YAML::Value << YAML::BeginSeq;
    for (const auto& b : scene.boards) {
      out << YAML::BeginMap << YAML::Key << "rows" << YAML::Value << b.rows << YAML::Key << "cols"
          << YAML::Value << b.cols << YAML::Key << "square" << YAML::Value << b.square << YAML::Key
          << "T_robot_board" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (int i = 0; i < 16; ++i) out << b.pose.matrix()(i / 4, i % 4);
      out << YAML::EndSeq << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
    if (auto s = scene::write_file_atomic(dir / "boards.yaml", std::string(out.c_str()) + "\n");
        !s) {
      return s;
    }
  }
  return scene::write_camera_yaml(dir / "camera.yaml", scene.camera);
}

std::vector<Instance> board_instances(const std::vector<scene::WorldBoardSpec>& boards) {
  std::vector<Instance> out;
  for (std::size_t i = 0; i < boards.size(); ++i) {
    const auto& b = boards[i];
    Instance inst;
    inst.mesh =
        std::make_shared<Mesh>(make_checkerboard(b.rows, b.cols, static_cast<float>(b.square)));
    inst.pose = b.pose;
    inst.label = 2000 + static_cast<int>(i);
    out.push_back(std::move(inst));
  }
  return out;
}

Result<std::vector<ModelView>> render_board_views(
    const ModelCatalogue& catalogue, const std::string& model, const std::string& colour,
    double scale, const scene::WorldBoardSpec& board, const Eigen::Vector2d& object_xy, int count,
    double distance, double elevation_deg, RenderOptions options) {
  auto mesh = catalogue.mesh(model, colour);
  if (!mesh) return mesh.error();
  auto box = catalogue.box(model);
  if (!box) return box.error();
  Instance object{*mesh, Eigen::Isometry3d::Identity(), scale, 1};
  object.pose.translation().head<2>() = object_xy;
  std::vector<Instance> scene = {
      {std::make_shared<Mesh>(make_table({-1.0f, -1.0f}, {1.0f, 1.0f}, {0.70f, 0.66f, 0.58f})),
       Eigen::Isometry3d::Identity(), 1.0, 0},
      object};
  for (auto& b : board_instances({board})) scene.push_back(std::move(b));
  const Eigen::Vector3d centre =
      0.5 * (object.pose * (scale * box->center().cast<double>()) + board.pose.translation());
  std::vector<ModelView> views;
  const std::uint64_t seed = options.seed;
  for (int i = 0; i < count; ++i) {
    const double azimuth = 2.0 * std::numbers::pi * i / count;
    const double e = (elevation_deg + (i % 2 ? 25.0 : 0.0)) * kDeg;
    const Eigen::Vector3d eye =
        centre + distance * Eigen::Vector3d(std::cos(e) * std::cos(azimuth),
                                            std::cos(e) * std::sin(azimuth), std::sin(e));
    ModelView view;
    view.camera = look_at_camera(eye, centre);
    options.seed = seed + static_cast<std::uint64_t>(i);
    view.cloud = render(scene, view.camera, options).cloud;
    views.push_back(std::move(view));
  }
  return views;
}

Result<std::vector<ModelView>> render_model_views(const ModelCatalogue& catalogue,
                                                  const std::string& model,
                                                  const std::string& colour, double scale,
                                                  int count, double distance, double elevation_deg,
                                                  RenderOptions options) {
  auto mesh = catalogue.mesh(model, colour);
  if (!mesh) return mesh.error();
  auto box = catalogue.box(model);
  if (!box) return box.error();
  const Eigen::Vector3d centre = scale * box->center().cast<double>();
  std::vector<Instance> scene = {
      {std::make_shared<Mesh>(make_table({-1.0f, -1.0f}, {1.0f, 1.0f}, {0.70f, 0.66f, 0.58f})),
       Eigen::Isometry3d::Identity(), 1.0, 0},
      {*mesh, Eigen::Isometry3d::Identity(), scale, 1}};
  std::vector<ModelView> views;
  const std::uint64_t seed = options.seed;
  for (int i = 0; i < count; ++i) {
    const double azimuth = 2.0 * std::numbers::pi * i / count;
    const double e = elevation_deg * kDeg;
    const Eigen::Vector3d eye =
        centre + distance * Eigen::Vector3d(std::cos(e) * std::cos(azimuth),
                                            std::cos(e) * std::sin(azimuth), std::sin(e));
    ModelView view;
    view.camera = look_at_camera(eye, centre);
    options.seed = seed + static_cast<std::uint64_t>(i);
    view.cloud = render(scene, view.camera, options).cloud;
    views.push_back(std::move(view));
  }
  return views;
}

Image colour_image(const Cloud& cloud) {
  Image image;
  image.width = static_cast<int>(cloud.width);
  image.height = static_cast<int>(cloud.height);
  image.rgb.assign(cloud.size() * 3, 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.z)) continue;
    image.rgb[3 * i] = p.r;
    image.rgb[3 * i + 1] = p.g;
    image.rgb[3 * i + 2] = p.b;
  }
  return image;
}

}  // namespace sortcell::render

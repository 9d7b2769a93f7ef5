#include "sortcell/render/catalogue.hpp"

#include <cstdlib>

#include "sortcell/render/procedural.hpp"

#ifndef SORTCELL_RENDER_SOURCE_ASSETS
#define SORTCELL_RENDER_SOURCE_ASSETS ""
#endif
#ifndef SORTCELL_RENDER_INSTALL_ASSETS
#define SORTCELL_RENDER_INSTALL_ASSETS ""
#endif

namespace sortcell::render {
namespace fs = std::filesystem;

std::optional<Eigen::Vector3f> colour_of(const std::string& word) {
  static const std::map<std::string, Eigen::Vector3f> palette = {
      {"red", {0.72f, 0.10f, 0.12f}},    {"green", {0.25f, 0.60f, 0.15f}},
      {"yellow", {0.85f, 0.75f, 0.12f}}, {"orange", {0.88f, 0.42f, 0.08f}},
      {"blue", {0.15f, 0.30f, 0.75f}},   {"purple", {0.35f, 0.12f, 0.35f}},
      {"white", {0.90f, 0.90f, 0.88f}},  {"black", {0.08f, 0.08f, 0.08f}},
      {"brown", {0.45f, 0.30f, 0.15f}},  {"grey", {0.50f, 0.50f, 0.50f}},
      {"pink", {0.90f, 0.50f, 0.60f}}};
  auto it = palette.find(word);
  if (it == palette.end()) return std::nullopt;
  return it->second;
}

namespace {

struct YcbEntry {
  const char* id;
  const char* name;
  const char* colour;
  const char* shape;
};
constexpr YcbEntry kYcb[] = {
    {"013_apple", "apple", "red", "sphere"},       {"011_banana", "banana", "yellow", "elongated"},
    {"014_lemon", "lemon", "yellow", "ellipsoid"}, {"017_orange", "orange", "orange", "sphere"},
    {"015_peach", "peach", "orange", "sphere"},    {"016_pear", "pear", "green", "pear"},
    {"018_plum", "plum", "purple", "sphere"},      {"012_strawberry", "strawberry", "red", "cone"}};

struct DistractorEntry {
  const char* kind;
  const char* colour;
  const char* shape;
};
constexpr DistractorEntry kDistractors[] = {{"box", "blue", "box"},
                                            {"can", "red", "cylinder"},
                                            {"disc", "yellow", "cylinder"},
                                            {"mug", "white", "mug"}};

// Vertex colours with a little deterministic variation (an untextured scan).
void paint(Mesh& mesh, const Eigen::Vector3f& colour) {
  mesh.colours.resize(mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const float v = 0.92f + 0.08f * static_cast<float>((i * 2654435761u) % 1000) / 1000.0f;
    mesh.colours[i] = (colour * v).cwiseMin(1.0f);
  }
}

Mesh distractor_mesh(const std::string& kind, const Eigen::Vector3f& colour) {
  if (kind == "box") return make_box({0.09f, 0.06f, 0.05f}, colour);
  if (kind == "can") return make_cylinder(0.033f, 0.115f, colour);
  if (kind == "disc") return make_cylinder(0.04f, 0.012f, colour);
  return make_mug(0.04f, 0.095f, colour);
}

}  // namespace

fs::path ModelCatalogue::default_assets_dir() {
  if (const char* env = std::getenv("SORTCELL_ASSETS"); env && *env) return env;
  for (const char* dir : {SORTCELL_RENDER_SOURCE_ASSETS, SORTCELL_RENDER_INSTALL_ASSETS}) {
    if (*dir && fs::exists(fs::path(dir) / "ycb")) return dir;
  }
  return SORTCELL_RENDER_SOURCE_ASSETS;
}

Result<std::shared_ptr<const ModelCatalogue>> ModelCatalogue::open_default() {
  static std::mutex mutex;
  static std::shared_ptr<const ModelCatalogue> cached;
  std::lock_guard lock(mutex);
  if (cached) return cached;
  auto opened = open(default_assets_dir());
  if (opened) cached = *opened;
  return opened;
}

Result<std::shared_ptr<const ModelCatalogue>> ModelCatalogue::open(const fs::path& assets_dir) {
  std::shared_ptr<ModelCatalogue> cat(new ModelCatalogue());
  for (const auto& e : kYcb) {
    const fs::path dir = assets_dir / "ycb" / e.id;
    auto mesh = read_ply(dir / "mesh.ply");
    if (!mesh) return mesh.error();
    if (fs::exists(dir / "texture.png")) {
      auto image = read_png(dir / "texture.png");
      if (!image) return image.error();
      mesh->texture = std::make_shared<Image>(std::move(*image));
    } else {
      mesh->uv.clear();
      paint(*mesh, *colour_of(e.colour));
    }
    if (std::string(e.id) == "013_apple") {
      // The green apple: the red apple with red and green swapped (texture and vertices).
      Mesh green = *mesh;
      auto image = std::make_shared<Image>(*mesh->texture);
      for (std::size_t i = 0; i + 2 < image->rgb.size(); i += 3) {
        std::swap(image->rgb[i], image->rgb[i + 1]);
      }
      green.texture = image;
      for (auto& c : green.colours) std::swap(c.x(), c.y());
      cat->base_["013_apple_green"] = std::make_shared<Mesh>(std::move(green));
    }
    cat->models_.push_back({e.id, "fruit", e.name, e.colour, e.shape});
    cat->base_[e.id] = std::make_shared<Mesh>(std::move(*mesh));
  }
  cat->models_.insert(cat->models_.begin() + 1,
                      {"013_apple_green", "fruit", "apple", "green", "sphere"});
  cat->models_.push_back({"carambola", "fruit", "carambola", "yellow", "star"});
  cat->base_["carambola"] =
      std::make_shared<Mesh>(make_carambola(0.11f, 0.032f, {0.80f, 0.78f, 0.20f}));
  for (const auto& d : kDistractors) {
    const std::string id = std::string("distractor_") + d.kind;
    cat->models_.push_back({id, "distractor", d.kind, d.colour, d.shape});
    cat->base_[id] = std::make_shared<Mesh>(distractor_mesh(d.kind, *colour_of(d.colour)));
  }
  return std::shared_ptr<const ModelCatalogue>(cat);
}

const ModelInfo* ModelCatalogue::info(const std::string& model) const {
  for (const auto& m : models_) {
    if (m.model == model) return &m;
  }
  return nullptr;
}

Result<std::string> ModelCatalogue::resolve(const std::string& name, const std::string& colour,
                                            const std::string& model) const {
  if (!model.empty()) {
    if (!info(model)) return make_error("unknown model '" + model + "'");
    return model;
  }
  const ModelInfo* first = nullptr;
  for (const auto& m : models_) {
    if (m.name != name) continue;
    if (colour.empty() || m.colour == colour) return m.model;
    if (!first) first = &m;
  }
  // A distractor can take any colour; a fruit only its models' colours.
  if (first && first->category == "distractor") {
    if (!colour_of(colour)) return make_error("unknown colour '" + colour + "'");
    return first->model;
  }
  if (first) {
    return make_error("there is no " + colour + " " + name + " model (" + name + " comes in " +
                      first->colour + ")");
  }
  std::string known;
  for (const auto& m : models_) {
    if (known.find(m.name) == std::string::npos) known += (known.empty() ? "" : ", ") + m.name;
  }
  return make_error("unknown object '" + name + "' (known: " + known + ")");
}

std::vector<std::string> ModelCatalogue::fruit() const {
  std::vector<std::string> out;
  for (const auto& m : models_) {
    if (m.category == "fruit") out.push_back(m.model);
  }
  return out;
}

std::vector<std::string> ModelCatalogue::distractors() const {
  std::vector<std::string> out;
  for (const auto& m : models_) {
    if (m.category == "distractor") out.push_back(m.model);
  }
  return out;
}

Result<std::shared_ptr<const Mesh>> ModelCatalogue::mesh(const std::string& model,
                                                         const std::string& colour) const {
  const ModelInfo* m = info(model);
  if (!m) return make_error("unknown model '" + model + "'");
  const auto& base = base_.at(model);
  if (m->category != "distractor" || colour.empty() || colour == m->colour) return base;
  const auto rgb = colour_of(colour);
  if (!rgb) return make_error("unknown colour '" + colour + "' for " + model);
  std::lock_guard lock(mutex_);
  auto& painted = painted_[model + "/" + colour];
  if (!painted) painted = std::make_shared<Mesh>(distractor_mesh(m->name, *rgb));
  return painted;
}

Result<Eigen::AlignedBox3f> ModelCatalogue::box(const std::string& model) const {
  auto it = base_.find(model);
  if (it == base_.end()) return make_error("unknown model '" + model + "'");
  return it->second->bounds();
}

Eigen::Vector3f ModelCatalogue::container_size(const std::string& name) const {
  if (name == "tray") return {0.30f, 0.22f, 0.03f};
  if (name == "bin") return {0.24f, 0.24f, 0.20f};
  if (name == "box") return {0.26f, 0.20f, 0.10f};
  return {0.28f, 0.22f, 0.09f};  // basket
}

std::shared_ptr<const Mesh> ModelCatalogue::container(const std::string& name) const {
  std::lock_guard lock(mutex_);
  auto& mesh = painted_["container/" + name];
  if (!mesh) {
    const Eigen::Vector3f colour = name == "box"    ? Eigen::Vector3f(0.62f, 0.48f, 0.30f)
                                   : name == "bin"  ? Eigen::Vector3f(0.30f, 0.35f, 0.40f)
                                   : name == "tray" ? Eigen::Vector3f(0.25f, 0.25f, 0.28f)
                                                    : Eigen::Vector3f(0.55f, 0.38f, 0.20f);
    mesh = std::make_shared<Mesh>(make_open_box(container_size(name), 0.008f, colour));
  }
  return mesh;
}

}  // namespace sortcell::render

#include "sortcell/render/catalogue.hpp"

#include <cmath>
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

// A red apple's colour (0..1) as a Granny Smith's: its hue turned from red to 87 deg (its
// streaks keep their spread), paler and brighter, as real green apples are (the channel
// swap of 013_apple_green gives an emerald 123 deg).
Eigen::Vector3f granny(const Eigen::Vector3f& c) {
  const float hi = c.maxCoeff(), lo = c.minCoeff();
  if (hi <= 0.f) return c;
  float hue = 0.f;  // degrees, -180..180 about red
  if (hi > lo) {
    if (hi == c.x())
      hue = 60.f * (c.y() - c.z()) / (hi - lo);
    else if (hi == c.y())
      hue = 60.f * (2.f + (c.z() - c.x()) / (hi - lo));
    else
      hue = 60.f * (4.f + (c.x() - c.y()) / (hi - lo));
    if (hue > 180.f) hue -= 360.f;
  }
  const float h = std::fmod(hue + 87.f + 360.f, 360.f) / 60.f;
  const float v = std::min(1.f, hi * 1.5f), sat = 0.7f * (hi - lo) / hi;
  const float f = h - std::floor(h), p = v * (1 - sat), q = v * (1 - sat * f),
              t = v * (1 - sat * (1 - f));
  switch (static_cast<int>(h) % 6) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

// The mesh with every texel's and vertex's colour (0..1) mapped by `f`.
template <typename F>
Mesh recoloured(const Mesh& mesh, F f) {
  Mesh out = mesh;
  if (mesh.texture) {
    auto image = std::make_shared<Image>(*mesh.texture);
    for (std::size_t i = 0; i + 2 < image->rgb.size(); i += 3) {
      const Eigen::Vector3f c =
          f(Eigen::Vector3f(image->rgb[i], image->rgb[i + 1], image->rgb[i + 2]) / 255.f);
      for (int k = 0; k < 3; ++k)
        image->rgb[i + k] = static_cast<std::uint8_t>(std::lround(255.f * c[k]));
    }
    out.texture = image;
  }
  for (auto& c : out.colours) c = f(c);
  return out;
}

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
      cat->base_["013_apple_green"] =
          std::make_shared<Mesh>(recoloured(*mesh, [](Eigen::Vector3f c) {
            std::swap(c.x(), c.y());
            return c;
          }));
      cat->base_["granny_apple"] = std::make_shared<Mesh>(recoloured(*mesh, granny));
    }
    cat->models_.push_back({e.id, "fruit", e.name, e.colour, e.shape});
    cat->base_[e.id] = std::make_shared<Mesh>(std::move(*mesh));
  }
  cat->models_.insert(cat->models_.begin() + 1,
                      {"013_apple_green", "fruit", "apple", "green", "sphere"});
  // Modelled, not drawn into datasets (their draws stay as they were).
  cat->models_.push_back({"granny_apple", "fruit", "apple", "green", "sphere", false});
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
    if (m.category == "fruit" && m.drawn) out.push_back(m.model);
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

// What the synthetic camera can draw: the bundled YCB fruit, their procedural and
// recoloured companions, distractors, containers and the table, by model id.
//
// Model ids: the YCB ids (011_banana, 012_strawberry, 013_apple, 014_lemon, 015_peach,
// 016_pear, 017_orange, 018_plum), 013_apple_green (the YCB apple with its red and green
// channels swapped), granny_apple (the YCB apple turned a Granny Smith's pale green,
// not drawn into random scenes), carambola (procedural), and the distractors distractor_box,
// distractor_can, distractor_disc, distractor_mug (painted in the object's colour word).
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "sortcell/render/mesh.hpp"
#include "sortcell/result.hpp"

namespace sortcell::render {

struct ModelInfo {
  std::string model;     // id
  std::string category;  // fruit | distractor
  std::string name;      // canonical lemma (apple) or, for a distractor, its kind (can)
  std::string colour;    // the default colour word
  std::string shape;     // sphere, cylinder, box, star, elongated, ...
  bool drawn = true;     // drawn into random scenes (fruit()); else only asked for by id
};

// Scale factors of the size classes the scene spec may ask for.
inline constexpr double kBigScale = 1.2;
inline constexpr double kSmallScale = 0.8;

// RGB (0..1) of a colour word, nullopt when the word is not known.
std::optional<Eigen::Vector3f> colour_of(const std::string& word);

class ModelCatalogue {
 public:
  // Loads `<assets_dir>/ycb/<id>/{mesh.ply, texture.png}`; a missing or broken file is an
  // error naming it.
  static Result<std::shared_ptr<const ModelCatalogue>> open(
      const std::filesystem::path& assets_dir);
  // The bundled assets: $SORTCELL_ASSETS, else the source tree's or the install's configs/assets.
  static std::filesystem::path default_assets_dir();
  // open(default_assets_dir()), opened once per process.
  static Result<std::shared_ptr<const ModelCatalogue>> open_default();

  const std::vector<ModelInfo>& models() const { return models_; }
  const ModelInfo* info(const std::string& model) const;
  // The model of a world-spec entry: `model` when given, else by name and colour
  // ("apple" + "green" -> 013_apple_green; "can" -> distractor_can). Unknown names are errors
  // that list the known ones.
  Result<std::string> resolve(const std::string& name, const std::string& colour,
                              const std::string& model = "") const;
  std::vector<std::string> fruit() const;
  std::vector<std::string> distractors() const;

  // The mesh of a model; a distractor is painted in `colour` (default: its own colour).
  Result<std::shared_ptr<const Mesh>> mesh(const std::string& model,
                                           const std::string& colour = "") const;
  // The model-frame bounding box of a model (unscaled).
  Result<Eigen::AlignedBox3f> box(const std::string& model) const;
  // basket, box, bin, tray: open containers, origin at the centre of their floor.
  std::shared_ptr<const Mesh> container(const std::string& name) const;
  Eigen::Vector3f container_size(const std::string& name) const;

 private:
  ModelCatalogue() = default;
  std::vector<ModelInfo> models_;
  std::map<std::string, std::shared_ptr<const Mesh>> base_;  // by model id
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::shared_ptr<const Mesh>> painted_;  // model/colour
};

}  // namespace sortcell::render

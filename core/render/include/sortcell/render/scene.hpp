// Scene generation: world specs become objects placed on the table, then a rendered
// frame with its ground truth (truth.xml, camera.yaml), as `sortcell synth` and the
// synthetic SceneSource produce them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sortcell/render/catalogue.hpp"
#include "sortcell/render/rasteriser.hpp"
#include "sortcell/result.hpp"
#include "sortcell/scene/world.hpp"
#include "sortcell/services.hpp"
#include "sortcell/types.hpp"

namespace sortcell::render {

// How objects without an explicit pose are laid out.
struct PlacementOptions {
  bool piles = false;         // false: upright and apart; true: touching, in small piles
  double gap = 0.015;         // m between footprints when apart
  double max_tilt_deg = 0.0;  // random tilt about a horizontal axis, up to this
  double size_jitter = 0.0;   // scale varied uniformly by +- this fraction
};

// The default cell of DESIGN.md ("Default cell geometry"): table, slots, camera at
// (1.25, 0, 0.75) looking at (0.55, 0, 0).
CellGeometry default_cell();
// `cell` with what it leaves unset taken from default_cell(): the camera (when its pose is
// the identity) and the destination slots (when there are none).
CellGeometry complete_cell(CellGeometry cell);

// World objects for a spec. Explicit poses are kept as written; the other objects get
// a random yaw (and, with options, tilt, size and piles) on the table's work area,
// resting on the table or on the objects below. Deterministic for a seed. Errors name
// the spec file and line (unknown names, no room left on the table).
Result<std::vector<WorldObject>> place_objects(const scene::WorldSpec& spec,
                                               const CellGeometry& cell, std::uint64_t seed);
Result<std::vector<WorldObject>> place_objects(const scene::WorldSpec& spec,
                                               const CellGeometry& cell, std::uint64_t seed,
                                               const ModelCatalogue& catalogue,
                                               const PlacementOptions& options);

// `count` fruit drawn (with replacement) from the catalogue's fruit models.
scene::WorldSpec random_fruit_spec(int count, std::uint64_t seed, const ModelCatalogue& catalogue);
// The datasets: A, B, C, D = 1, 3, 5, 7 fruit apart and upright; H = the hard set
// (10-15 fruit with red and green apples, 2-4 distractors, piles, tilt <= 30 deg, size +-15 %).
Result<scene::WorldSpec> dataset_spec(const std::string& set, std::uint64_t seed,
                                      const ModelCatalogue& catalogue);
PlacementOptions dataset_placement(const std::string& set);

// What to draw for a world: the table, the containers in their slots, and every object
// that is not held by the gripper. Labels: 0 table, 1000 + i containers, object ids.
Result<std::vector<Instance>> world_instances(const std::vector<WorldObject>& objects,
                                              const std::vector<WorldDestination>& destinations,
                                              const CellGeometry& cell,
                                              const ModelCatalogue& catalogue);

// The ground truth of a world in semantic-map form: objects on the table (fruit with
// their names; distractors as category="distractor" name="unknown"), then the containers
// (category="container", with their location). Centres and extents are the models' own
// bounding boxes moved by the poses and scaled.
SemanticMap truth_map(const std::vector<WorldObject>& objects,
                      const std::vector<WorldDestination>& destinations,
                      const ModelCatalogue& catalogue);

// Writes extra["visible"] into each truth object that is not a container: the pixels
// where the camera sees it in `seen` (the rendering of `instances`) over the pixels it
// returns when rendered alone, 0..1. A fruit buried in a pile shows 0: the evaluation
// can tell the fruit no camera could see from the ones a recogniser missed.
void mark_visible(SemanticMap& truth, const std::vector<Instance>& instances, const Rendering& seen,
                  const Camera& camera, const RenderOptions& options);

struct SyntheticScene {
  Camera camera;
  Cloud::Ptr cloud;   // camera frame, organised
  SemanticMap truth;  // robot frame
  std::vector<WorldObject> objects;
  std::vector<WorldDestination> destinations;
  std::vector<scene::WorldBoardSpec> boards;  // calibration boards drawn, with their true poses
};

// The instances of a world spec's checkerboards (labels 2000 + i).
std::vector<Instance> board_instances(const std::vector<scene::WorldBoardSpec>& boards);

// Places a spec's objects and destinations in the cell and renders them.
Result<SyntheticScene> synthesise(const scene::WorldSpec& spec, const CellGeometry& cell,
                                  std::uint64_t seed, const ModelCatalogue& catalogue,
                                  const PlacementOptions& placement, RenderOptions render_options);

// DIR/scene.pcd (binary organised XYZRGBA), DIR/truth.xml, DIR/camera.yaml, and with
// boards DIR/boards.yaml (their true poses: `boards: [{rows, cols, square, T_robot_board}]`).
Status write_scene(const std::filesystem::path& dir, const SyntheticScene& scene);

// Views for object modelling (`sortcell model build`): the model stands on a table
// (z = 0) with its model frame at the origin of the common frame; `count` cameras circle
// it at `distance` m, `elevation_deg` above the table, looking at the model's box centre.
// Each view's camera.T_robot_camera is its T_common_camera.
struct ModelView {
  Cloud::Ptr cloud;
  Camera camera;
};
Result<std::vector<ModelView>> render_model_views(const ModelCatalogue& catalogue,
                                                  const std::string& model,
                                                  const std::string& colour, double scale,
                                                  int count, double distance, double elevation_deg,
                                                  RenderOptions options = {});

// Views for modelling as the paper takes them: the model stands on the table (z = 0) at
// `object_xy` beside a checkerboard lying at `board.pose`; `count` cameras circle the point
// between the two at `distance` m, alternating between `elevation_deg` and a steeper
// `elevation_deg + 25`. Each view's camera.T_robot_camera is its true pose in the table frame;
// the views' poses in the board frame come from calibrating each view on the board.
Result<std::vector<ModelView>> render_board_views(
    const ModelCatalogue& catalogue, const std::string& model, const std::string& colour,
    double scale, const scene::WorldBoardSpec& board, const Eigen::Vector2d& object_xy, int count,
    double distance, double elevation_deg, RenderOptions options = {});

// The colour image of an organised cloud (black where there is no return).
Image colour_image(const Cloud& cloud);

}  // namespace sortcell::render

// The world spec (the scene spec of `sortcell synth` and the `--world` file of
// `sortcell run`) and the simulated world that the synthetic camera renders and
// the simulator's gripper changes.
//
// World spec (YAML):
//   seed: 7                       # optional
//   objects:
//     - {name: apple, colour: red, size: big, count: 2}     # placed by the renderer
//     - {name: banana, pose: {x: 0.5, y: 0.1, z: 0.0, yaw: 30}, scale: 1.0}
//   destinations:
//     - {name: basket, location: left}
//     - {name: box, location: right}
//   boards:                       # optional: calibration checkerboards (drawn, not objects)
//     - {rows: 7, cols: 10, square: 0.025, pose: {x: 0.55, y: 0.1, z: 0.0005, yaw: 20}}
//
// pose: x, y, z in metres (robot frame; z = 0 is the table top, the model frame's
// origin is put there), roll, pitch, yaw in degrees (R = Rz(yaw) Ry(pitch) Rx(roll)),
// every key optional (0). `count` and `pose` exclude each other; count defaults
// to 1. Without `destinations` the world holds baskets left and right (the paper).
// A board's pose is its printed face (calibration::BoardSpec's board frame: origin at the
// pattern's centre, z out of the face); a sheet on the table needs z a little above 0
// (0.0005) so the table does not show through it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sortcell/result.hpp"
#include "sortcell/services.hpp"
#include "sortcell/types.hpp"

namespace sortcell::scene {

struct WorldObjectSpec {
  std::string name;    // apple, banana, carambola, ...
  std::string colour;  // empty = the model's own
  std::string size;    // big, small or empty
  std::string model;   // explicit model id, empty = by name/colour
  int count = 1;
  std::optional<Eigen::Isometry3d> pose;  // explicit pose (then count == 1)
  double scale = 1.0;
  int line = 0;  // where it was written, for messages
};

struct WorldDestinationSpec {
  std::string name = "basket";  // basket, box, bin, tray
  std::string location;         // left, right, back, front
};

// A printed checkerboard of rows x cols squares (render::make_checkerboard).
struct WorldBoardSpec {
  int rows = 7;
  int cols = 10;
  double square = 0.025;                                   // m
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // board frame -> robot frame
};

struct WorldSpec {
  std::vector<WorldObjectSpec> objects;
  std::vector<WorldDestinationSpec> destinations;
  std::vector<WorldBoardSpec> boards;
  std::optional<std::uint64_t> seed;
  std::filesystem::path file;  // empty when built in code
};

// Errors read `FILE:LINE:COL: error: message`.
Result<WorldSpec> read_world_spec(const std::filesystem::path& path);
Result<WorldSpec> parse_world_spec(const YAML::Node& node, const std::string& file);
// Baskets left and right, no objects.
WorldSpec default_world_spec();

// The destinations of a spec, each at its slot of the cell. A location the cell
// has no slot for is an error naming it.
Result<std::vector<WorldDestination>> place_destinations(const WorldSpec& spec,
                                                         const CellGeometry& cell);

// The simulated table. State lives in `<state_dir>/world.yaml`, rewritten
// atomically after every change (so a restarted process sees the table as it
// was). A file that cannot be read is moved aside as `world.yaml.corrupt-<n>`
// and open() reports it; it is never silently replaced.
class SimWorld final : public World {
 public:
  static constexpr int kFormatVersion = 1;
  static constexpr double kDefaultContainerRadius = 0.15;  // m, a basket's opening

  // Loads the saved state when there is one; an empty world otherwise.
  static Result<std::unique_ptr<SimWorld>> open(const std::filesystem::path& state_dir,
                                                const CellGeometry& cell);

  // Replaces everything. Object ids are kept when non-zero and unique, else assigned.
  Status reset(std::vector<WorldObject> objects, std::vector<WorldDestination> destinations);
  // Puts a held object back where it was picked (after a crash mid-move).
  Status restore_held();

  std::vector<WorldObject> objects() const override;
  std::vector<WorldDestination> destinations() const override;
  // The nearest object on the table whose origin lies within `radius` of the tool
  // point horizontally (the gripper comes from above); it becomes Held.
  Result<int> grasp_at(const Eigen::Vector3d& tool_point, double radius) override;
  // Into the destination whose position is within the container radius of the
  // tool point horizontally; else onto the table below the tool point, keeping
  // the height and rotation it had when picked.
  Result<WorldObject> release_at(const Eigen::Vector3d& tool_point) override;
  std::optional<int> held() const override;
  std::uint64_t revision() const override { return revision_; }

  // Objects still on the table (not held, not in a destination).
  std::vector<WorldObject> on_table() const;
  bool empty() const { return objects_.empty() && destinations_.empty(); }
  const std::filesystem::path& file() const { return file_; }
  void set_container_radius(double radius) { container_radius_ = radius; }

 private:
  SimWorld(std::filesystem::path file, CellGeometry cell);
  Status save() const;
  Status load();

  std::filesystem::path file_;
  CellGeometry cell_;
  std::vector<WorldObject> objects_;
  std::vector<WorldDestination> destinations_;
  std::uint64_t revision_ = 0;
  double container_radius_ = kDefaultContainerRadius;
};

// Pose helpers shared with the renderer: z-up Euler angles in degrees.
Eigen::Isometry3d pose_from_xyz_rpy(double x, double y, double z, double roll_deg, double pitch_deg,
                                    double yaw_deg);

}  // namespace sortcell::scene

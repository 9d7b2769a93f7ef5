// Kernel services a plugin may use through its Context. Their implementations
// live in public support libraries (core/kinematics, core/scene).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "sortcell/result.hpp"
#include "sortcell/types.hpp"

namespace sortcell {

// Forward and inverse kinematics of the configured arm (tool frame = gripper).
class Kinematics {
 public:
  virtual ~Kinematics();
  virtual std::vector<JointLimit> joints() const = 0;
  virtual Eigen::Isometry3d forward(const std::vector<double>& q) const = 0;
  // The solution within joint limits nearest to `seed`, or an error that names the target.
  virtual Result<std::vector<double>> inverse(const Eigen::Isometry3d& target,
                                              const std::vector<double>& seed) const = 0;
};

// An object of the simulated world.
struct WorldObject {
  int id = 0;
  std::string name, colour, size_class, model;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model frame in the robot frame
  double scale = 1.0;
  // The centre of the model's box in the model frame, unscaled (a mesh's origin can lie
  // centimetres from its middle): what the gripper closes around.
  Eigen::Vector3d box_centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre() const { return pose * (scale * box_centre); }
  enum class Where { Table, Held, Destination } where = Where::Table;
  std::string location;                                           // Destination: slot location word
  Eigen::Isometry3d picked_from = Eigen::Isometry3d::Identity();  // where it was when grasped
};

struct WorldDestination {
  std::string name;      // basket, box, bin, tray
  std::string location;  // slot: left, right, back, front
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// The simulated table: what the synthetic camera renders and the simulator's
// gripper picks. Every change is saved to the state folder before it returns.
class World {
 public:
  virtual ~World();
  virtual std::vector<WorldObject> objects() const = 0;
  virtual std::vector<WorldDestination> destinations() const = 0;
  // Attaches the object nearest to the gripper's tool point, within `radius` m.
  virtual Result<int> grasp_at(const Eigen::Vector3d& tool_point, double radius) = 0;
  // Drops the held object: into a destination under the tool point, else onto the table.
  virtual Result<WorldObject> release_at(const Eigen::Vector3d& tool_point) = 0;
  virtual std::optional<int> held() const = 0;
  // Counts changes, so a renderer knows when to draw again.
  virtual std::uint64_t revision() const = 0;
};

}  // namespace sortcell

// Data types that cross plugin boundaries.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace sortcell {

using Cloud = pcl::PointCloud<pcl::PointXYZRGBA>;

// Pin-hole intrinsics of the camera that took a frame.
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;
};

// camera.yaml: intrinsics + T_robot_camera (camera optical frame -> robot frame).
struct Camera {
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d T_robot_camera = Eigen::Isometry3d::Identity();
};

// One frame from a SceneSource: an (ideally organised) cloud in the camera
// optical frame (x right, y down, z forward), NaN where there was no return.
struct Frame {
  Cloud::ConstPtr cloud;
  Camera camera;
  double stamp = 0.0;        // seconds, on the kernel's clock
  std::string origin;        // file path or source description, for messages
};

// An object of the semantic map, or a recognition result. Robot frame, metres.
// pose: the centre and rotation of the model's own bounding box;
// extents: that box's length, width, height (model x, y, z), as measured.
struct SceneObject {
  int id = 0;
  std::string category;      // fruit, container, distractor, unknown, ...
  std::string name;          // canonical lemma: apple, basket, unknown, ...
  std::string colour;        // measured colour word, empty when unknown
  std::string shape;         // sphere, cylinder, box, ...
  std::string size_class;    // big, small or empty
  std::string location;      // containers: left, right, back, front
  std::string model;         // model id, e.g. 013_apple
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();
  double confidence = 0.0;   // 0..1
  std::map<std::string, std::string> extra;  // further attributes, kept on round trips
};

struct SemanticMap {
  std::string frame = "robot";
  double stamp = 0.0;
  std::vector<SceneObject> objects;
};

// A cell's fixed geometry, shared by every plugin (from the cell config).
struct DestinationSlot {
  std::string location;              // left, right, back, front
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre of the slot on the floor/table
};

struct CellGeometry {
  Camera camera;                             // default camera (a scene's camera.yaml wins)
  Eigen::Vector3d table_min{0.25, -0.45, 0.0};  // work area on the table (z = table top)
  Eigen::Vector3d table_max{0.85, 0.45, 0.0};
  std::vector<DestinationSlot> slots;
  std::string viewpoint = "robot";           // robot | operator: whose left and right
  std::string arm_description;               // absolute path of the URDF
  std::string robot_name = "WUSTER";
  Eigen::Vector3d home{0.3, 0.0, 0.6};
  double safe_height = 0.30;                 // travel height above the table
};

// ----- understanding and rules -----

enum class Intent { Sort, Stop, Status, Unknown, ListRules, ForgetRules };
const char* to_string(Intent intent);

// quantity: nullopt = unstated, -1 = all, 1 = one, n >= 2 = that many.
inline constexpr int kQuantityAll = -1;

struct ObjectSpec {
  std::optional<std::string> name, colour, size;
  std::optional<int> quantity;
};

struct DestinationSpec {
  std::optional<std::string> name, location;
};

// What a command said, after lexical, syntax and semantic analysis.
struct Command {
  Intent intent = Intent::Unknown;
  ObjectSpec object;
  DestinationSpec destination;
  bool complete = false;          // object name and destination location both known
  std::string language = "en";    // en | zh
  std::string text;               // the original text
  std::optional<int> rule_index;  // ForgetRules: which rule (1-based), nullopt = all
};

// ----- automatic programming -----

// The passing points of one pick-and-place, robot frame, gripper pointing down.
struct PickPlaceTask {
  int object_id = 0;
  std::string label;                 // "red apple", for comments and messages
  std::string destination;           // "left basket"
  Eigen::Vector3d approach, grasp, place_above, place;
  double yaw = 0.0;                  // gripper rotation about z at the grasp
};

struct Intention {
  std::vector<PickPlaceTask> tasks;  // all objects of one round
  Eigen::Vector3d home = Eigen::Vector3d::Zero();
  double safe_height = 0.3;          // absolute z of travel moves
  double speed = 0.2;                // m/s for Cartesian moves
};

// A row of the execution matrix. The executor dispatches on check_code and
// refuses codes it does not know before the row runs.
enum CheckCode : int {
  kCheckInit = 1,
  kCheckBegin = 2,
  kCheckEnd = 3,
  kCheckMove = 4,     // joints: target joint positions reached after `duration`
  kCheckHand = 5,     // value: 1 close, 0 open
  kCheckTimer = 6,    // duration: wait
  kCheckPause = 7,    // wait for the operator (or the stop flag)
};

struct MatrixRow {
  int check_code = 0;
  std::vector<double> joints;  // kCheckMove: radians (or metres for prismatic joints)
  double duration = 0.0;       // seconds
  double value = 0.0;          // kCheckHand
  int source_line = 0;         // program line it came from
  std::string note;
};

struct ExecutionMatrix {
  std::vector<MatrixRow> rows;
};

// ----- joints -----

struct JointLimit {
  std::string name;
  double lower = 0.0, upper = 0.0;  // rad or m
  double velocity = 1.0;            // rad/s
  double acceleration = 2.0;        // rad/s^2
};

struct Fault {
  std::string joint;   // joint name, or empty for the whole bus
  std::string reason;  // user-readable
  double time = 0.0;   // kernel clock
};

struct JointState {
  std::vector<double> positions;
  std::vector<double> velocities;
  bool enabled = false;
  bool moving = false;
  bool gripper_closed = false;
  bool holding = false;           // the gripper reports it holds something
  std::vector<Fault> faults;      // active faults; motion is refused while any
};

}  // namespace sortcell

// A deterministic software triangle z-buffer renderer that produces what a Kinect v1
// would see: an organised XYZRGBA cloud in the camera optical frame (x right, y down,
// z forward), NaN where there is no return.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "sortcell/render/mesh.hpp"
#include "sortcell/types.hpp"

namespace sortcell::render {

// One mesh placed in the robot frame.
struct Instance {
  std::shared_ptr<const Mesh> mesh;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model frame -> robot frame
  double scale = 1.0;                                      // uniform, about the model origin
  int label = 0;  // written to Rendering::labels where this instance is seen
};

// The sensor model (DESIGN.md, shared/data/README.md: Kinect v1). All lengths in metres.
struct NoiseModel {
  bool enabled = true;
  double axial_a = 0.0012;  // sigma_z = axial_a + axial_b (z - axial_z0)^2
  double axial_b = 0.0019;
  double axial_z0 = 0.4;
  double baseline = 0.075;        // depth from disparity: z = f b / d
  double disparity_step = 0.125;  // pixels
  double lateral_sigma = 0.5;     // pixels; each pixel takes the return of a jittered neighbour
  double colour_sigma = 4.0;      // levels per channel
  double edge_jump = 0.02;        // a neighbour this much nearer/farther (x depth) marks an edge
  int edge_radius = 2;            // pixels: how far from a discontinuity a pixel counts as on it
  double edge_dropout = 0.6;      // probability that a pixel on an edge returns nothing
  double min_range = 0.4;         // no return nearer or farther than these
  double max_range = 4.0;
};

struct Lighting {
  Eigen::Vector3d towards_light = Eigen::Vector3d(0.3, 0.2, 1.0).normalized();  // robot frame
  double ambient = 0.45;
  double diffuse = 0.55;
};

struct RenderOptions {
  NoiseModel noise;
  Lighting lighting;
  std::uint64_t seed = 1;
};

struct Rendering {
  Cloud::Ptr cloud;          // width x height, organised
  std::vector<int> labels;   // per pixel: Instance::label of the return, -1 where none
  std::vector<float> depth;  // per pixel: noise-free z (camera frame), +inf where no surface
};

Rendering render(const std::vector<Instance>& scene, const Camera& camera,
                 const RenderOptions& options = {});

// A camera at `eye` looking at `target` (robot frame), image x to the right of the view
// and image y downwards, with the world's z up.
Camera look_at_camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                      const CameraIntrinsics& intrinsics = {});

// A 64-bit generator with hand-written distributions, so a seed gives the same numbers
// with every standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed);
  std::uint64_t next();
  double uniform();  // [0, 1)
  double uniform(double lo, double hi);
  int integer(int lo, int hi);  // [lo, hi]
  double normal();              // N(0, 1), Box-Muller

 private:
  std::uint64_t state_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace sortcell::render

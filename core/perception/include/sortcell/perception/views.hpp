// Partial views of a model cloud as a depth camera would see them: the points of
// the model visible from a viewpoint (z-buffer over a virtual pin-hole image). The
// recognisers describe models by such views, since a sensor only sees one side.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "sortcell/types.hpp"

namespace sortcell::perception {

struct ViewOptions {
  double distance = 1.2;           // camera distance from the model's centre (m)
  double focal = 525.0;            // pixels (Kinect v1)
  int image_size = 160;            // square virtual image (pixels)
  double depth_tolerance = 0.004;  // points this far behind the z-buffer count as visible (m)
};

// Camera poses (camera optical frame in the model frame) looking at `centre` from
// directions spread evenly on a sphere (Fibonacci lattice), restricted to elevations
// >= min_elevation_deg above the model's x-y plane (-90 = the whole sphere).
std::vector<Eigen::Isometry3d> view_poses(const Eigen::Vector3d& centre, int count, double distance,
                                          double min_elevation_deg = -90.0);

// The model points visible from the camera pose, in the MODEL frame.
Cloud::Ptr render_view(const Cloud& model, const Eigen::Isometry3d& T_model_camera,
                       const ViewOptions& options = {});

}  // namespace sortcell::perception

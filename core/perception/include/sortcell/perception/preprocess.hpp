// Pre-processing shared by the recognisers: frame change, work-area crop, table
// plane removal, down-sampling, outlier removal and clustering. Functions take a
// cloud plus the indices of the points that take part, so an organised frame keeps
// its image grid until the last step that needs it.
#pragma once

#include <pcl/types.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

#include "sortcell/result.hpp"
#include "sortcell/types.hpp"

namespace sortcell::perception {

using Indices = pcl::Indices;
using Clusters = std::vector<Indices>;
using Positions = std::vector<Eigen::Vector3f>;

// An axis-aligned box in the robot frame (the table's work area, with heights).
struct WorkArea {
  Eigen::Vector3d min{0.25, -0.45, -0.02};
  Eigen::Vector3d max{0.85, 0.45, 0.30};
  static WorkArea all() {  // holds every finite point
    const double inf = std::numeric_limits<double>::infinity();
    return {Eigen::Vector3d::Constant(-inf), Eigen::Vector3d::Constant(inf)};
  }
};

// The work area above a cell's table: its footprint, from `below` under the top to
// `above` over it.
WorkArea work_area(const CellGeometry& cell, double below = 0.02, double above = 0.30);

// The frame's cloud moved into the robot frame. Width, height and NaN points are
// kept, so the result is still organised when the input was.
Cloud::Ptr to_robot_frame(const Cloud& camera_cloud, const Eigen::Isometry3d& T_robot_camera);
// The same into `out`, reusing its storage: a recogniser that keeps `out` between
// frames saves allocating (and page-faulting in) a full frame every time.
void to_robot_frame(const Cloud& camera_cloud, const Eigen::Isometry3d& T_robot_camera, Cloud& out);

// A frame moved into the robot frame and cropped to a work area, kept from frame
// to frame so its storage is reused. Only the points inside the area are written
// (about a third of a Kinect frame on the default cell); every other point of
// `cloud` is NaN.
struct CroppedFrame {
  Cloud cloud;          // organised as the camera's frame
  Indices inside;       // the points inside the area, ascending
  Positions positions;  // of the points `inside`, side by side: passes over all
                        // of them read 12 bytes a point, not a 32-byte point each
  Indices before;       // the last frame's `inside` (its storage is reused too)
};

// to_robot_frame and crop in one pass over the frame: `frame.inside` holds the
// indices crop(to_robot_frame(camera_cloud), area) would return, `frame.cloud`
// to_robot_frame's points there.
void to_robot_frame_and_crop(const Cloud& camera_cloud, const Eigen::Isometry3d& T_robot_camera,
                             const WorkArea& area, CroppedFrame& frame);

// Indices of the finite points (x, y, z all finite).
Indices finite_points(const Cloud& cloud);

// Indices of the finite points inside the box.
Indices crop(const Cloud& cloud, const WorkArea& area);

struct PlaneOptions {
  double distance = 0.008;                          // inlier distance to the plane (m)
  int max_iterations = 200;                         // RANSAC iterations
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // expected normal (robot up)
  double max_tilt_deg = 15.0;         // allowed angle between normal and axis; <=0: any plane
  double min_inlier_fraction = 0.10;  // of the given points, else "no plane"
  std::uint32_t seed = 42;            // RANSAC seed: deterministic results
  // RANSAC stops once a better plane would have been drawn with this probability
  // (given the best inlier fraction so far); 1 = always run max_iterations.
  double success_probability = 0.999;
};

// A plane n.p + d = 0 with |n| = 1 and n oriented along `axis` (pointing up).
struct Plane {
  Eigen::Vector4d coefficients = Eigen::Vector4d(0, 0, 1, 0);
  double inlier_fraction = 0;  // of the (evenly subsampled) points it was fitted to
  double signed_distance(const Eigen::Vector3d& p) const {
    return coefficients.head<3>().dot(p) + coefficients[3];
  }
};

// RANSAC plane fit over the points (subsampled internally when there are many),
// refined by least squares on the inliers. An error when no plane holds enough points.
Result<Plane> fit_plane(const Positions& points, const PlaneOptions& options);
// The same over the cloud's points at `indices`.
Result<Plane> fit_plane(const Cloud& cloud, const Indices& indices, const PlaneOptions& options);

// The points whose height above the plane lies in (min_height, max_height].
Indices above_plane(const Cloud& cloud, const Indices& indices, const Plane& plane,
                    double min_height, double max_height);
// The same for a cropped frame's points.
Indices above_plane(const CroppedFrame& frame, const Plane& plane, double min_height,
                    double max_height);

// Voxel-grid down-sampling of the selected points (centroid per voxel; colour averaged).
Cloud::Ptr voxel_grid(const Cloud& cloud, const Indices& indices, double leaf);

// Statistical outlier removal: drops points whose mean distance to their k nearest
// neighbours exceeds the global mean by more than stddev_mul standard deviations.
Indices remove_outliers(const Cloud& cloud, const Indices& indices, int mean_k, double stddev_mul);

struct ClusterOptions {
  double tolerance = 0.008;  // largest gap between neighbouring points of one cluster (m)
  // Organised clusters: the gap allowed grows to range_tolerance * r^2 at a range of r
  // metres from `viewpoint` where that is larger, as a triangulating depth sensor's depth
  // steps grow (a Kinect v1's are 3.2 mm * r^2): farther away, one surface falls apart
  // into slices a fixed gap cannot join. 0 = the fixed tolerance everywhere.
  double range_tolerance = 0.0;
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  // the camera, in the cloud's frame
  int pixel_radius = 2;   // organised clusters: neighbourhood on the image grid (pixels)
  int min_size = 30;      // clusters with fewer points are dropped
  int max_size = 200000;  // clusters with more points are dropped
  // Neighbours whose chromaticity (r, g, b over their sum, which shading scales away)
  // differs by more than this do not join: touching fruit of different colours part.
  // 0 = colour is ignored.
  double chromaticity_tolerance = 0.0;
};

// Euclidean distance between the chromaticities (r, g, b) / (r + g + b) of two points.
double chromaticity_distance(const pcl::PointXYZRGBA& a, const pcl::PointXYZRGBA& b);

// Connected components on the image grid of an organised cloud: two selected pixels
// within `pixel_radius` of each other join when their 3D distance is below `tolerance`
// (or below the range term at the first pixel, where that is larger) and their
// chromaticities are close, when `chromaticity_tolerance` is set.
// Linear in the number of points. Clusters are sorted by size, largest first.
Clusters organised_clusters(const Cloud& organised, const Indices& indices,
                            const ClusterOptions& options);

// Euclidean clustering with a k-d tree, for clouds without an image grid.
Clusters euclidean_clusters(const Cloud& cloud, const Indices& indices,
                            const ClusterOptions& options);

// organised_clusters when the cloud is organised (height > 1), else euclidean_clusters.
Clusters cluster(const Cloud& cloud, const Indices& indices, const ClusterOptions& options);

// Depth that bled over an object's outline: a stereo or structured-light sensor whose
// matching window lies half on a near surface gives the pixels beside it that surface's
// depth, and a colour image registered a pixel off does the same to the colours. Such
// a pixel joins the near object's cluster but shows the colour of what lies beyond it.
struct MixedOutlineOptions {
  int rings = 2;             // peeled at most this many pixels deep
  double min_contrast = 40;  // least RGB distance (0-255) between inside and beyond
  double min_step = 0.015;   // beyond must lie this much farther from the camera (m)
};

// The pixels of a cluster's outline (on the image grid of `image`: the frame in the
// camera's coordinates, as it came) whose colour is less than half as far from that of
// the surface 2 pixels beyond as from the cluster's 3 pixels inside, in RGB and in
// chromaticity alike, where that surface lies behind and is of another colour; peeled
// ring by ring. An unorganised cloud has none.
Indices mixed_outline(const Cloud& image, const Indices& cluster,
                      const MixedOutlineOptions& options);

// The selected points copied into a new unorganised cloud.
Cloud::Ptr extract(const Cloud& cloud, const Indices& indices);

}  // namespace sortcell::perception

// What the classifier compares: the size, colour and shape of a set of points
// measured in a "table frame" (lateral, depth, up) whose depth axis is the
// horizontal viewing direction. Scene clusters and rendered model views are
// measured by the same code, so what the camera cannot see cancels out.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "descriptors.hpp"
#include "sortcell/perception/colour.hpp"
#include "sortcell/types.hpp"

namespace sortcell::global {

// The table below the points and the camera that saw them (same frame as the points).
struct TableFrame {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double offset = 0.0;  // height above the table of p: up.p + offset
  Eigen::Vector3d camera = Eigen::Vector3d::Zero();
  double height(const Eigen::Vector3d& p) const { return up.dot(p) + offset; }
  // The camera's elevation over p (rad): the angle of p -> camera above the table's plane.
  double camera_elevation(const Eigen::Vector3d& p) const {
    return std::asin(std::clamp((camera - p).normalized().dot(up.normalized()), -1.0, 1.0));
  }
};

struct Measurement {
  double height = 0, major = 0, minor = 0;  // top above the table; horizontal extents (m)
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: lateral, depth, up
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // mean (lateral, depth) coordinates
  std::vector<float> colour;                           // perception::colour_histogram
  std::vector<float> shape;                            // global descriptor, may be empty
  double flatness = 0;                                 // flatness() of the points

  // Frame coordinates (lateral, depth, height) of a point, and back.
  Eigen::Vector3d to_frame(const Eigen::Vector3d& p, const TableFrame& table) const;
  Eigen::Vector3d from_frame(const Eigen::Vector3d& f, const TableFrame& table) const;
};

struct MeasureOptions {
  perception::ColourHistogramOptions colour;
  DescriptorOptions descriptor;
  double percentile = 0.02;  // extents are taken between this and 1 - this
};

// How flat the points lie: the square root of their covariance's smallest over its
// middle eigenvalue. 0 for a plane (a disc, a box face), about 0.5 for a fruit's
// visible half; 0 for fewer than 3 points.
double flatness(const Cloud& points);

// An error-free measurement of at least 3 points (fewer give zero extents).
Measurement measure(const Cloud& points, const TableFrame& table, const MeasureOptions& options);

// Weights of the feature embedding: squared L2 distances between embeddings are
// sum ((log ratio of size + softening) / size_sigma)^2 + colour_weight^2 * H^2 + shape_weight^2 *
// H^2, H being the Hellinger distance of the (hue-smoothed) histograms.
struct EmbeddingWeights {
  double size_sigma = 0.08;
  double size_softening = 0.005;  // m added to each size: thin extents are noise-bound
  double colour_weight = 2.0;
  double shape_weight = 1.0;
};

// scale: multiplies the measured sizes (model views rendered at scale 1).
std::vector<float> embed(const Measurement& m, double scale, const EmbeddingWeights& weights,
                         const perception::ColourHistogramOptions& colour, std::size_t shape_bins);

}  // namespace sortcell::global

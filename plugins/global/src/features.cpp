#include "features.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace sortcell::global {
namespace {

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

Eigen::Vector3d Measurement::to_frame(const Eigen::Vector3d& p, const TableFrame& table) const {
  return {axes.col(0).dot(p), axes.col(1).dot(p), table.height(p)};
}

Eigen::Vector3d Measurement::from_frame(const Eigen::Vector3d& f, const TableFrame& table) const {
  return f.x() * axes.col(0) + f.y() * axes.col(1) + (f.z() - table.offset) * axes.col(2);
}

double flatness(const Cloud& points) {
  if (points.size() < 3) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p.getVector3fMap().cast<double>();
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d d = p.getVector3fMap().cast<double>() - mean;
    cov += d * d.transpose();
  }
  const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();
  return l[1] > 0 ? std::sqrt(std::max(0.0, l[0]) / l[1]) : 0.0;
}

Measurement measure(const Cloud& points, const TableFrame& table, const MeasureOptions& options) {
  Measurement m;
  const Eigen::Vector3d up = table.up.normalized();
  perception::Indices all(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) all[i] = static_cast<int>(i);
  m.colour = perception::colour_histogram(points, all, options.colour);
  if (points.size() < 3) {
    m.axes.col(2) = up;
    return m;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p.getVector3fMap().cast<double>();
  mean /= static_cast<double>(points.size());

  // Depth: the horizontal direction from the camera to the points.
  Eigen::Vector3d depth = mean - table.camera;
  depth -= depth.dot(up) * up;
  if (depth.norm() < 1e-6) {
    depth = up.unitOrthogonal();
  }
  depth.normalize();
  const Eigen::Vector3d lateral = depth.cross(up);
  m.axes.col(0) = lateral;
  m.axes.col(1) = depth;
  m.axes.col(2) = up;

  std::vector<Eigen::Vector2d> xy;
  std::vector<double> heights;
  xy.reserve(points.size());
  heights.reserve(points.size());
  for (const auto& p : points) {
    const Eigen::Vector3d q = p.getVector3fMap().cast<double>();
    xy.emplace_back(lateral.dot(q), depth.dot(q));
    heights.push_back(table.height(q));
  }
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& v : xy) c += v;
  c /= static_cast<double>(xy.size());
  m.centroid = c;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& v : xy) cov += (v - c) * (v - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(cov);
  const Eigen::Vector2d major_axis = solver.eigenvectors().col(1);
  const Eigen::Vector2d minor_axis = solver.eigenvectors().col(0);
  std::vector<double> a, b;
  for (const auto& v : xy) {
    a.push_back(major_axis.dot(v - c));
    b.push_back(minor_axis.dot(v - c));
  }
  const double q = options.percentile;
  m.major = percentile(a, 1 - q) - percentile(a, q);
  m.minor = percentile(b, 1 - q) - percentile(b, q);
  m.height = percentile(heights, 1 - q);
  m.shape = describe(points, table.camera.cast<float>(), options.descriptor);
  m.flatness = flatness(points);
  return m;
}

std::vector<float> embed(const Measurement& m, double scale, const EmbeddingWeights& w,
                         const perception::ColourHistogramOptions& colour, std::size_t shape_bins) {
  std::vector<float> out;
  out.reserve(3 + m.colour.size() + shape_bins);
  auto size = [&](double v) {
    out.push_back(static_cast<float>(std::log(v * scale + w.size_softening) / w.size_sigma));
  };
  size(m.height);
  size(m.major);
  size(m.minor);
  // Hue bins smoothed with their circular neighbours, so a small hue shift costs little.
  std::vector<float> hist = m.colour;
  for (int s = 0; s < colour.sat_bins; ++s)
    for (int k = 0; k < colour.hue_bins; ++k) {
      const int prev = (k + colour.hue_bins - 1) % colour.hue_bins;
      const int next = (k + 1) % colour.hue_bins;
      const int base = s * colour.hue_bins;
      hist[base + k] =
          0.5f * m.colour[base + k] + 0.25f * (m.colour[base + prev] + m.colour[base + next]);
    }
  for (float v : hist) out.push_back(static_cast<float>(w.colour_weight * std::sqrt(v)));
  for (std::size_t i = 0; i < shape_bins; ++i) {
    const float v = i < m.shape.size() ? m.shape[i] : 0.f;
    out.push_back(static_cast<float>(w.shape_weight * std::sqrt(v)));
  }
  return out;
}

}  // namespace sortcell::global

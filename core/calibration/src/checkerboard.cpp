#include "sortcell/calibration/checkerboard.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace sortcell::calibration {
namespace {

// Grey image of the cloud's colours; black where there is no return.
cv::Mat grey_image(const Cloud& cloud) {
  cv::Mat grey(static_cast<int>(cloud.height), static_cast<int>(cloud.width), CV_8UC1);
  for (int v = 0; v < grey.rows; ++v) {
    auto* row = grey.ptr<std::uint8_t>(v);
    for (int u = 0; u < grey.cols; ++u) {
      const auto& p = cloud.at(u, v);
      row[u] = static_cast<std::uint8_t>(std::lround(0.299 * p.r + 0.587 * p.g + 0.114 * p.b));
    }
  }
  return grey;
}

bool finite(const pcl::PointXYZRGBA& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// Least-squares plane through points (n . p + d = 0, |n| = 1).
Eigen::Vector4d plane_through(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d n = eig.eigenvectors().col(0);  // smallest eigenvalue
  return {n.x(), n.y(), n.z(), -n.dot(mean)};
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The board plane from the depth returns inside the corner grid's outline. Depth noise is
// large (a Kinect: millimetres, quantised), so thousands of returns are averaged; outliers
// (other surfaces seen through jitter at the outline) are trimmed by a robust band.
Result<Eigen::Vector4d> fit_board_plane(const Cloud& cloud, const std::vector<cv::Point2f>& outline,
                                        const DetectOptions& options, BoardPose& out) {
  std::vector<cv::Point2f> hull;
  cv::convexHull(outline, hull);
  const cv::Rect box = cv::boundingRect(hull) & cv::Rect(0, 0, static_cast<int>(cloud.width),
                                                         static_cast<int>(cloud.height));
  std::vector<Eigen::Vector3d> points;
  for (int v = box.y; v < box.y + box.height; ++v) {
    for (int u = box.x; u < box.x + box.width; ++u) {
      const auto& p = cloud.at(u, v);
      if (!finite(p)) continue;
      if (cv::pointPolygonTest(hull, cv::Point2f(static_cast<float>(u), static_cast<float>(v)),
                               false) < 0) {
        continue;
      }
      points.emplace_back(p.x, p.y, p.z);
    }
  }
  if (static_cast<int>(points.size()) < options.min_plane_points) {
    return make_error(fmt::format(
        "the board has {} depth returns inside its corners, at least {} are needed (is the "
        "depth registered to the colour image?)",
        points.size(), options.min_plane_points));
  }
  std::vector<Eigen::Vector3d> inliers = points;
  Eigen::Vector4d plane = plane_through(inliers);
  for (int round = 0; round < 4; ++round) {
    std::vector<double> residual;
    residual.reserve(points.size());
    for (const auto& p : points) residual.push_back(std::abs(plane.head<3>().dot(p) + plane[3]));
    const double band = std::max(options.plane_min_inlier, 3 * 1.4826 * median(residual));
    inliers.clear();
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (residual[i] <= band) inliers.push_back(points[i]);
    }
    if (static_cast<int>(inliers.size()) < options.min_plane_points) {
      return make_error("the depth returns on the board do not form a plane");
    }
    plane = plane_through(inliers);
  }
  if (plane[3] < 0) plane = -plane;  // normal towards the camera (the origin)
  double sum = 0;
  for (const auto& p : inliers) sum += std::pow(plane.head<3>().dot(p) + plane[3], 2);
  out.plane_points = inliers.size();
  out.plane_rms = std::sqrt(sum / static_cast<double>(inliers.size()));
  return plane;
}

// One way the detector's grid (i rows of j corners) may lie on the board's corners.
struct Ordering {
  bool transpose, flip_r, flip_c;
};

}  // namespace

Result<BoardSpec> parse_board(const std::string& text, double square) {
  BoardSpec b;
  char x = 0;
  char rest = 0;
  const int n = std::sscanf(text.c_str(), "%d%c%d%c", &b.rows, &x, &b.cols, &rest);
  if (n != 3 || (x != 'x' && x != 'X') || b.rows < 3 || b.cols < 3 || b.rows > 60 || b.cols > 60) {
    return make_error("board '" + text +
                      "': expected ROWSxCOLS, the number of squares (3 to 60 each), e.g. 7x10");
  }
  if (!(square > 0.001 && square < 1.0)) {
    return make_error(fmt::format("board square {} m: expected 0.001 to 1 m", square));
  }
  b.square = square;
  return b;
}

Eigen::Vector3d corner_position(const BoardSpec& board, int r, int c) {
  return {(c + 1 - board.cols / 2.0) * board.square, (r + 1 - board.rows / 2.0) * board.square,
          0.0};
}

Eigen::Isometry3d fit_rigid(const std::vector<Eigen::Vector3d>& from,
                            const std::vector<Eigen::Vector3d>& to) {
  Eigen::Vector3d mf = Eigen::Vector3d::Zero(), mt = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) mf += from[i], mt += to[i];
  mf /= static_cast<double>(from.size());
  mt /= static_cast<double>(to.size());
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) h += (to[i] - mt) * (from[i] - mf).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) s(2, 2) = -1;  // no mirror
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = svd.matrixU() * s * svd.matrixV().transpose();
  t.translation() = mt - t.linear() * mf;
  return t;
}

Eigen::Isometry3d average_pose(const std::vector<Eigen::Isometry3d>& poses) {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector4d q = Eigen::Vector4d::Zero();
  const Eigen::Quaterniond first(poses.front().linear());
  for (const auto& p : poses) {
    t += p.translation();
    Eigen::Quaterniond r(p.linear());
    if (r.dot(first) < 0) r.coeffs() *= -1;  // one hemisphere
    q += r.coeffs();
  }
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.normalized()).toRotationMatrix();
  out.translation() = t / static_cast<double>(poses.size());
  return out;
}

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::AngleAxisd d(a.linear().transpose() * b.linear());
  return std::abs(d.angle()) * 180.0 / std::numbers::pi;
}

double translation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

Eigen::Isometry3d camera_extrinsic(const Eigen::Isometry3d& T_robot_board, const BoardPose& pose) {
  return T_robot_board * pose.T_camera_board.inverse();
}

Result<BoardPose> find_board(const Cloud& cloud, const CameraIntrinsics& k, const BoardSpec& board,
                             const DetectOptions& options) {
  if (cloud.height < 2) {
    return make_error("the cloud is not organised (height 1): the board is found in its image");
  }
  if (static_cast<int>(cloud.width) != k.width || static_cast<int>(cloud.height) != k.height) {
    return make_error(fmt::format("the cloud is {}x{} but the camera's intrinsics are for {}x{}",
                                  cloud.width, cloud.height, k.width, k.height));
  }
  const int w = board.cols - 1, h = board.rows - 1;  // inner corners per row, rows of them
  // A depth camera's registered colour is jittered pixel by pixel (the returns of
  // neighbours): a 3x3 median restores the squares' straight edges before detection.
  cv::Mat grey;
  cv::medianBlur(grey_image(cloud), grey, 3);
  std::vector<cv::Point2f> corners;
  bool found = cv::findChessboardCorners(
      grey, cv::Size(w, h), corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  // The sector-based detector copes with small, foreshortened squares.
  if (!found)
    found =
        cv::findChessboardCornersSB(grey, cv::Size(w, h), corners, cv::CALIB_CB_NORMALIZE_IMAGE);
  if (!found || static_cast<int>(corners.size()) != w * h) {
    return make_error(fmt::format(
        "no checkerboard of {}x{} squares ({}x{} inner corners) found in the colour image",
        board.rows, board.cols, h, w));
  }
  // Sub-pixel corners; the search window stays within a third of a square.
  double spacing = 0;
  for (int i = 0; i < h; ++i) {
    for (int j = 0; j + 1 < w; ++j) {
      spacing += cv::norm(corners[i * w + j + 1] - corners[i * w + j]);
    }
  }
  spacing /= h * (w - 1);
  const int half = std::clamp(static_cast<int>(spacing / 3), 2, 11);
  // Sub-pixel refinement needs smooth edges: rendered or sharp images are aliased.
  cv::Mat smooth;
  cv::GaussianBlur(grey, smooth, cv::Size(0, 0), 1.0);
  cv::cornerSubPix(smooth, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 0.001));
  // A flat board seen by a pin-hole camera maps to the image by a homography: fitting one
  // to all corners and taking the corners from it averages each corner's error away.
  {
    std::vector<cv::Point2f> grid;
    for (int i = 0; i < h; ++i) {
      for (int j = 0; j < w; ++j) grid.emplace_back(static_cast<float>(j), static_cast<float>(i));
    }
    const cv::Mat H = cv::findHomography(grid, corners, 0);
    if (!H.empty()) {
      std::vector<cv::Point2f> fitted;
      cv::perspectiveTransform(grid, fitted, H);
      double worst = 0;
      for (std::size_t n = 0; n < fitted.size(); ++n) {
        worst = std::max(worst, static_cast<double>(cv::norm(fitted[n] - corners[n])));
      }
      if (worst < 0.25 * spacing) corners = fitted;  // else keep them: not a flat board
    }
  }

  BoardPose out;
  const std::vector<cv::Point2f> outline = {corners[0], corners[w - 1], corners[w * h - 1],
                                            corners[w * (h - 1)]};
  auto plane = fit_board_plane(cloud, outline, options, out);
  if (!plane) return plane.error();
  out.plane = *plane;

  // Each corner's ray meets the plane: depth noise averages out over the whole board.
  std::vector<Eigen::Vector3d> seen(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector3d ray((corners[i].x - k.cx) / k.fx, (corners[i].y - k.cy) / k.fy, 1.0);
    const double denom = plane->head<3>().dot(ray);
    if (std::abs(denom) < 1e-6) return make_error("the board is seen edge-on");
    seen[i] = ray * (-(*plane)[3] / denom);
  }

  // The detector may number the corners from any end of the grid. Of the orderings that
  // fit rigidly with the printed face towards the camera, the one whose squares have the
  // printed colours (black where r + c is even) is the board's.
  struct Candidate {
    Ordering order;
    Eigen::Isometry3d pose;
    double rms, colour_score;
    std::vector<int> index;  // board corner r * w + c -> detector corner
  };
  std::vector<Candidate> candidates;
  for (int t = 0; t < (w == h ? 2 : 1); ++t) {
    for (int fr = 0; fr < 2; ++fr) {
      for (int fc = 0; fc < 2; ++fc) {
        Candidate cand{{t == 1, fr == 1, fc == 1}, {}, 0, 0, std::vector<int>(w * h)};
        std::vector<Eigen::Vector3d> model, observed;
        for (int i = 0; i < h; ++i) {
          for (int j = 0; j < w; ++j) {
            int r = t ? j : i, c = t ? i : j;
            if (fr) r = h - 1 - r;
            if (fc) c = w - 1 - c;
            cand.index[r * w + c] = i * w + j;
          }
        }
        for (int n = 0; n < w * h; ++n) {
          model.push_back(corner_position(board, n / w, n % w));
          observed.push_back(seen[cand.index[n]]);
        }
        cand.pose = fit_rigid(model, observed);
        double sum = 0;
        for (std::size_t n = 0; n < model.size(); ++n) {
          sum += (cand.pose * model[n] - observed[n]).squaredNorm();
        }
        cand.rms = std::sqrt(sum / static_cast<double>(model.size()));
        // Printed face towards the camera: the board's z axis points back at the origin.
        if (cand.pose.linear().col(2).dot(cand.pose.translation()) >= 0) continue;
        // Squares between four inner corners: sample the image at their centres.
        for (int r = 1; r < board.rows - 1; ++r) {
          for (int c = 1; c < board.cols - 1; ++c) {
            cv::Point2f centre(0, 0);
            for (auto [dr, dc] : {std::pair{0, 0}, {0, 1}, {1, 0}, {1, 1}}) {
              centre += corners[cand.index[(r - 1 + dr) * w + (c - 1 + dc)]] * 0.25f;
            }
            const int u = std::clamp(static_cast<int>(std::lround(centre.x)), 0, grey.cols - 1);
            const int v = std::clamp(static_cast<int>(std::lround(centre.y)), 0, grey.rows - 1);
            const double value = grey.at<std::uint8_t>(v, u);
            cand.colour_score += (r + c) % 2 == 0 ? -value : value;
          }
        }
        candidates.push_back(std::move(cand));
      }
    }
  }
  if (candidates.empty())
    return make_error("the board's printed face is turned away from the camera");
  const double best_rms =
      std::min_element(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
        return a.rms < b.rms;
      })->rms;
  std::erase_if(candidates, [&](const Candidate& c) { return c.rms > 2 * best_rms + 1e-4; });
  std::sort(candidates.begin(), candidates.end(),
            [](const auto& a, const auto& b) { return a.colour_score > b.colour_score; });
  const Candidate& best = candidates.front();
  const int squares = (board.rows - 2) * (board.cols - 2);
  // Colour cannot tell a half turn apart on a board with rows + cols even.
  out.half_turn_ambiguous =
      candidates.size() > 1 && best.colour_score - candidates[1].colour_score < 20.0 * squares;
  out.fit_rms = best.rms;
  out.T_camera_board = best.pose;
  for (int n = 0; n < w * h; ++n) {
    const auto& p = corners[best.index[n]];
    out.image_corners.emplace_back(p.x, p.y);
    out.camera_corners.push_back(seen[best.index[n]]);
  }
  return out;
}

}  // namespace sortcell::calibration

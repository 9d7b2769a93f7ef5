#include "sortcell/scene/camera_io.hpp"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "sortcell/scene/atomic_file.hpp"
#include "yaml_util.hpp"

namespace sortcell::scene {
namespace {

using detail::diag;

Result<Eigen::Matrix4d> parse_transform(const YAML::Node& node, const std::string& file) {
  const std::string what = "T_robot_camera";
  if (!node.IsSequence()) {
    return make_error(diag(file, node, what + ": expected 16 numbers (row-major) or a 4x4 list"));
  }
  std::vector<double> values;
  const bool nested = node.size() == 4 && node[0].IsSequence();
  if (nested) {
    for (const auto& row : node) {
      auto r = detail::get_numbers(file, row, what + " row");
      if (!r) return r.error();
      if (r->size() != 4) {
        return make_error(diag(file, row, fmt::format("{} row: expected 4 numbers, found {}",
                                                      what, r->size())));
      }
      values.insert(values.end(), r->begin(), r->end());
    }
  } else {
    auto r = detail::get_numbers(file, node, what);
    if (!r) return r.error();
    if (r->size() != 16) {
      return make_error(diag(
          file, node, fmt::format("{}: expected 16 numbers (row-major), found {}", what, r->size())));
    }
    values = std::move(*r);
  }
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = values[static_cast<std::size_t>(i)];
  if (!m.allFinite()) return make_error(diag(file, node, what + ": numbers must be finite"));
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6) {
    return make_error(diag(file, node, what + ": the last row must be 0 0 0 1"));
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double err = (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > 1e-3 || r.determinant() < 0) {
    return make_error(diag(file, node,
                           what + ": the rotation part is not a rotation (not orthonormal "
                                  "or mirrored)"));
  }
  return m;
}

}  // namespace

Result<Camera> parse_camera(const YAML::Node& node, const std::string& file) {
  if (!node.IsMap()) {
    return make_error(diag(file, node,
                           "camera: expected a map with width, height, fx, fy, cx, cy, "
                           "T_robot_camera"));
  }
  static const char* kKeys[] = {"width", "height", "fx", "fy", "cx", "cy", "T_robot_camera"};
  for (const auto& kv : node) {
    const auto key = kv.first.Scalar();
    bool known = false;
    for (const char* k : kKeys) known = known || key == k;
    if (!known) {
      return make_error(diag(file, kv.first,
                             "camera: unknown key '" + key +
                                 "' (expected width, height, fx, fy, cx, cy, T_robot_camera)"));
    }
  }
  for (const char* k : kKeys) {
    if (!node[k]) return make_error(diag(file, node, std::string("camera: missing key '") + k + "'"));
  }
  Camera camera;
  auto& in = camera.intrinsics;
  for (auto [key, target] : {std::pair{"width", &in.width}, std::pair{"height", &in.height}}) {
    auto v = detail::get_number(file, node[key], key);
    if (!v) return v.error();
    if (*v < 1 || *v > 100000 || std::floor(*v) != *v) {
      return make_error(diag(file, node[key], std::string(key) + ": expected a positive integer up to 100000"));
    }
    *target = static_cast<int>(*v);
  }
  for (auto [key, target] : {std::pair{"fx", &in.fx}, std::pair{"fy", &in.fy},
                             std::pair{"cx", &in.cx}, std::pair{"cy", &in.cy}}) {
    auto v = detail::get_number(file, node[key], key);
    if (!v) return v.error();
    if (!std::isfinite(*v)) return make_error(diag(file, node[key], std::string(key) + ": must be finite"));
    *target = *v;
  }
  if (in.fx <= 0 || in.fy <= 0) {
    return make_error(diag(file, node[in.fx <= 0 ? "fx" : "fy"], "focal lengths must be positive"));
  }
  auto t = parse_transform(node["T_robot_camera"], file);
  if (!t) return t.error();
  camera.T_robot_camera.matrix() = *t;
  return camera;
}

Result<Camera> read_camera_yaml(const std::filesystem::path& path) {
  auto doc = detail::load_yaml_file(path.string());
  if (!doc) return doc.error();
  return parse_camera(*doc, path.string());
}

std::string format_camera_yaml(const Camera& camera) {
  const auto& in = camera.intrinsics;
  std::string out = fmt::format(
      "# camera intrinsics and T_robot_camera (camera optical frame -> robot frame), row-major\n"
      "width: {}\nheight: {}\nfx: {}\nfy: {}\ncx: {}\ncy: {}\nT_robot_camera: [",
      in.width, in.height, in.fx, in.fy, in.cx, in.cy);
  const Eigen::Matrix4d& m = camera.T_robot_camera.matrix();
  for (int i = 0; i < 16; ++i) {
    out += fmt::format("{}{}", i == 0 ? "" : (i % 4 == 0 ? ",\n                 " : ", "),
                       m(i / 4, i % 4));
  }
  return out + "]\n";
}

Status write_camera_yaml(const std::filesystem::path& path, const Camera& camera) {
  return write_file_atomic(path, format_camera_yaml(camera));
}

}  // namespace sortcell::scene

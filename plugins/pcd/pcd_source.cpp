// SceneSource `pcd`: frames from PCD/PLY files — one file, a folder, or a numbered sequence.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene/cloud_io.hpp"
#include "sortcell/scene_source.hpp"

namespace {

namespace fs = std::filesystem;
using sortcell::make_error;
using sortcell::Result;
using sortcell::Status;

bool is_cloud_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".pcd" || ext == ".ply";
}

// "scene_2" before "scene_10": digit runs compare by value.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// A printf pattern with one integer conversion, e.g. scene_%03d.pcd.
bool is_sequence_pattern(const std::string& name) {
  const auto pos = name.find('%');
  return pos != std::string::npos && name.find('d', pos) != std::string::npos;
}

std::string expand(const std::string& pattern, int index) {
  std::vector<char> buffer(pattern.size() + 32);
  std::snprintf(buffer.data(), buffer.size(), pattern.c_str(), index);
  return buffer.data();
}

class PcdSource final : public sortcell::SceneSource {
 public:
  static sortcell::ParamSpecs parameters() {
    return {
        sortcell::required(sortcell::param_path(
            "path", std::nullopt,
            "a PCD/PLY file, a folder of them (or of scene folders holding scene.pcd), or a "
            "numbered sequence such as scene_%03d.pcd")),
        sortcell::param_path("camera", "",
                             "camera.yaml for every frame; default: camera.yaml beside each "
                             "scene, else the cell's camera"),
        sortcell::param_bool("loop", false, "start again after the last frame"),
        sortcell::param_int("first_index", -1, -1, 100000000,
                            "first number of a sequence; -1: 0, or 1 when there is no 0"),
    };
  }

 protected:
  Status on_configure(const sortcell::Context& ctx, const sortcell::Params& params) override {
    const fs::path path = params.get_path("path");
    loop_ = params.get_bool("loop");
    if (!params.get_path("camera").empty()) {
      auto camera = sortcell::scene::read_camera_yaml(params.get_path("camera"));
      if (!camera) return camera.error();
      fixed_camera_ = *camera;
    }
    auto files = list_frames(path, static_cast<int>(params.get_int("first_index")));
    if (!files) return files.error();
    files_ = std::move(*files);
    cell_camera_ = ctx.cell ? std::optional(ctx.cell->camera) : std::nullopt;
    log().info("{} frame(s) from {}{}", files_.size(), path.string(), loop_ ? " (looping)" : "");
    return {};
  }

  Result<sortcell::Frame> do_grab() override {
    if (next_ >= files_.size()) {
      if (!loop_ || files_.empty()) {
        return make_error(fmt::format("pcd: no more frames: all {} frame(s) were delivered",
                                      files_.size()));
      }
      next_ = 0;
    }
    const fs::path file = files_[next_++];
    auto cloud = sortcell::scene::load_cloud(file);
    if (!cloud) return cloud.error();
    auto camera = camera_for(file);
    if (!camera) return camera.error();
    const auto& in = camera->intrinsics;
    if ((*cloud)->isOrganized() &&
        (static_cast<int>((*cloud)->width) != in.width ||
         static_cast<int>((*cloud)->height) != in.height)) {
      log().warn("{}: the cloud is {}x{} but its camera says {}x{}", file.string(),
                 (*cloud)->width, (*cloud)->height, in.width, in.height);
    }
    sortcell::Frame frame;
    frame.cloud = std::move(*cloud);
    frame.camera = *camera;
    frame.stamp = context().clock ? context().clock->now() : 0.0;
    frame.origin = file.string();
    log().debug("frame {} from {}", next_, frame.origin);
    return frame;
  }

 private:
  Result<std::vector<fs::path>> list_frames(const fs::path& path, int first_index) const {
    std::error_code ec;
    std::vector<fs::path> out;
    if (is_sequence_pattern(path.filename().string())) {
      const std::string pattern = path.string();
      int i = first_index;
      if (i < 0) i = fs::exists(expand(pattern, 0), ec) ? 0 : 1;
      for (; fs::exists(expand(pattern, i), ec); ++i) out.emplace_back(expand(pattern, i));
      if (out.empty()) {
        return make_error(fmt::format("{}: error: no file of this sequence exists (tried {})",
                                      pattern, expand(pattern, i)));
      }
      return out;
    }
    if (!fs::exists(path, ec)) return make_error(path.string() + ": error: no such file or folder");
    if (!fs::is_directory(path, ec)) {
      if (!fs::is_regular_file(path, ec)) return make_error(path.string() + ": error: not a file");
      return std::vector<fs::path>{path};  // any name: load_cloud tells PCD from PLY by content
    }
    std::vector<fs::path> scene_folders;
    for (const auto& entry : fs::directory_iterator(path, ec)) {
      if (entry.is_regular_file() && is_cloud_file(entry.path())) out.push_back(entry.path());
      if (entry.is_directory() && fs::exists(entry.path() / "scene.pcd")) {
        scene_folders.push_back(entry.path() / "scene.pcd");  // the dataset layout
      }
    }
    if (out.empty()) out = std::move(scene_folders);
    if (out.empty()) {
      return make_error(path.string() +
                        ": error: the folder holds no .pcd or .ply file and no scene folder "
                        "with a scene.pcd");
    }
    std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) {
      return natural_less(a.string(), b.string());
    });
    return out;
  }

  Result<sortcell::Camera> camera_for(const fs::path& file) const {
    if (fixed_camera_) return *fixed_camera_;
    std::error_code ec;
    const fs::path beside = file.parent_path() / "camera.yaml";
    if (fs::exists(beside, ec)) return sortcell::scene::read_camera_yaml(beside);
    if (cell_camera_) return *cell_camera_;
    return make_error(file.string() +
                      ": error: no camera: no camera.yaml beside it, no 'camera' parameter and "
                      "no cell camera");
  }

  std::vector<fs::path> files_;
  std::size_t next_ = 0;
  bool loop_ = false;
  std::optional<sortcell::Camera> fixed_camera_;
  std::optional<sortcell::Camera> cell_camera_;
};

}  // namespace

SORTCELL_PLUGIN(PcdSource, sortcell::SceneSource, "pcd", "1.0.0",
                "frames from PCD/PLY files: a file, a folder or a numbered sequence");

// SceneSource `openni2`: a live RGB-D sensor (Kinect, Xtion, ...) through PCL's OpenNI2 grabber.
// The grabber's heavy headers stay in this one file.
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <pcl/io/openni2_grabber.h>

#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene_source.hpp"

namespace {

using sortcell::make_error;
using sortcell::Result;
using sortcell::Status;

// Pin-hole intrinsics fitted to an organised cloud: u = fx x/z + cx, v = fy y/z + cy,
// so any driver's registration is honoured without trusting its reported values.
std::optional<sortcell::CameraIntrinsics> fit_intrinsics(const sortcell::Cloud& cloud) {
  if (!cloud.isOrganized()) return std::nullopt;
  double su[5] = {0, 0, 0, 0, 0}, sv[5] = {0, 0, 0, 0, 0};  // n, sum a, sum a^2, sum p, sum a p
  for (std::uint32_t v = 0; v < cloud.height; v += 4) {
    for (std::uint32_t u = 0; u < cloud.width; u += 4) {
      const auto& p = cloud.at(u, v);
      if (!std::isfinite(p.z) || p.z <= 0) continue;
      const double a = p.x / p.z, b = p.y / p.z;
      su[0] += 1, su[1] += a, su[2] += a * a, su[3] += u, su[4] += a * u;
      sv[0] += 1, sv[1] += b, sv[2] += b * b, sv[3] += v, sv[4] += b * v;
    }
  }
  auto fit = [](const double* s, double& f, double& c) {
    const double det = s[0] * s[2] - s[1] * s[1];
    if (s[0] < 100 || std::abs(det) < 1e-12) return false;
    f = (s[0] * s[4] - s[1] * s[3]) / det;
    c = (s[3] - f * s[1]) / s[0];
    return f > 0;
  };
  sortcell::CameraIntrinsics in;
  in.width = static_cast<int>(cloud.width);
  in.height = static_cast<int>(cloud.height);
  if (!fit(su, in.fx, in.cx) || !fit(sv, in.fy, in.cy)) return std::nullopt;
  return in;
}

class OpenNI2Source final : public sortcell::SceneSource {
 public:
  static sortcell::ParamSpecs parameters() {
    return {
        sortcell::param_string("device", "",
                               "device: empty = the first, '#2' = by index, or a device URI"),
        sortcell::param_path("camera", "",
                             "camera.yaml giving T_robot_camera (and intrinsics); default: the "
                             "cell's camera pose, intrinsics fitted to the frames"),
        sortcell::param_double("timeout", 3.0, 0.1, 60.0, "seconds to wait for a frame"),
    };
  }

 protected:
  Status on_configure(const sortcell::Context& ctx, const sortcell::Params& params) override {
    timeout_ = params.get_double("timeout");
    if (!params.get_path("camera").empty()) {
      auto camera = sortcell::scene::read_camera_yaml(params.get_path("camera"));
      if (!camera) return camera.error();
      camera_ = *camera;
      fixed_intrinsics_ = true;
    } else if (ctx.cell) {
      camera_.T_robot_camera = ctx.cell->camera.T_robot_camera;
    }
    const std::string device = params.get_string("device");
    try {
      grabber_ = std::make_unique<pcl::io::OpenNI2Grabber>(device);
      std::function<void(const sortcell::Cloud::ConstPtr&)> on_cloud =
          [this](const sortcell::Cloud::ConstPtr& cloud) {
            std::lock_guard<std::mutex> lock(mutex_);
            latest_ = cloud;
            ++frames_;
          };
      grabber_->registerCallback(on_cloud);
      grabber_->start();
    } catch (const pcl::PCLException& e) {
      // what() is "function in file @ line : message"; the user needs the message.
      grabber_.reset();
      const std::string what = e.what();
      const auto colon = what.rfind(" : ");
      return no_device(device, colon == std::string::npos ? what : what.substr(colon + 3));
    } catch (const std::exception& e) {
      grabber_.reset();
      return no_device(device, e.what());
    }
    log().info("streaming from {}", grabber_->getName());
    return {};
  }

  static sortcell::Error no_device(const std::string& device, const std::string& why) {
    return make_error(fmt::format(
          "openni2: cannot open the RGB-D sensor{} ({}). Connect a Kinect/Xtion-type device "
          "supported by OpenNI2, or use the `pcd` or `synthetic` scene source",
          device.empty() ? "" : " '" + device + "'", why));
  }

  void on_shutdown() noexcept override {
    try {
      if (grabber_ && grabber_->isRunning()) grabber_->stop();
    } catch (...) {
      // Shutdown must not throw; the device is released with the grabber.
    }
    grabber_.reset();
  }

  Result<sortcell::Frame> do_grab() override {
    sortcell::Clock& clock = *context().clock;
    const double deadline = clock.now() + timeout_;
    sortcell::Cloud::ConstPtr cloud;
    while (!cloud) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (frames_ > delivered_) {
          cloud = latest_;
          delivered_ = frames_;
        }
      }
      if (cloud) break;
      if (context().stopping()) return make_error("openni2: stopped while waiting for a frame");
      if (clock.now() >= deadline) {
        return make_error(fmt::format("openni2: no frame from the sensor within {} s", timeout_));
      }
      clock.sleep_for(0.005);
    }
    if (!fixed_intrinsics_) {
      if (auto fitted = fit_intrinsics(*cloud)) {
        camera_.intrinsics = *fitted;
        fixed_intrinsics_ = true;
        log().info("intrinsics fitted to the first frame: fx {:.1f} fy {:.1f} cx {:.1f} cy {:.1f}",
                   fitted->fx, fitted->fy, fitted->cx, fitted->cy);
      }
    }
    sortcell::Frame frame;
    frame.cloud = cloud;
    frame.camera = camera_;
    frame.stamp = clock.now();
    frame.origin = "openni2:" + grabber_->getName();
    return frame;
  }

 private:
  std::unique_ptr<pcl::io::OpenNI2Grabber> grabber_;
  std::mutex mutex_;
  sortcell::Cloud::ConstPtr latest_;
  std::uint64_t frames_ = 0;     // counted by the grabber's thread
  std::uint64_t delivered_ = 0;  // the last frame handed out
  sortcell::Camera camera_;
  bool fixed_intrinsics_ = false;
  double timeout_ = 3.0;
};

}  // namespace

SORTCELL_PLUGIN(OpenNI2Source, sortcell::SceneSource, "openni2", "1.0.0",
                "a live RGB-D sensor through PCL's OpenNI2 grabber");

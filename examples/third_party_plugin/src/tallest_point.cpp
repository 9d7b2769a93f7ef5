// An example Recogniser: reports the highest point above the table (in the
// robot frame) as one unknown object, when it stands higher than `min_height`.
#include <cmath>

#include <sortcell/recogniser.hpp>

class TallestPoint final : public sortcell::Recogniser {
 public:
  static sortcell::ParamSpecs parameters() {
    return {sortcell::param_double("min_height", 0.01, 0.0, 2.0,
                                   "report nothing lower than this above the table (m)")};
  }

 protected:
  sortcell::Status on_configure(const sortcell::Context&, const sortcell::Params& p) override {
    min_height_ = p.get_double("min_height");
    log().info("tallest_point: reporting points above {} m", min_height_);
    return {};
  }

  sortcell::Result<sortcell::Recognition> do_recognise(const sortcell::Frame& frame) override {
    if (!frame.cloud) return sortcell::make_error("the frame has no cloud");
    sortcell::Recognition result;
    double best = min_height_;
    for (const auto& p : frame.cloud->points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const Eigen::Vector3d robot = frame.camera.T_robot_camera * Eigen::Vector3d(p.x, p.y, p.z);
      if (robot.z() <= best) continue;
      best = robot.z();
      sortcell::SceneObject o;
      o.id = 1;
      o.name = o.category = "unknown";
      o.pose.translation() = robot;
      result.objects.assign(1, o);
    }
    return result;
  }

 private:
  double min_height_ = 0.01;
};

SORTCELL_PLUGIN(TallestPoint, sortcell::Recogniser, "tallest_point", "1.0.0",
                "example third-party plugin: the highest point above the table");

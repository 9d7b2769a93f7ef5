// A Recogniser that reports one object per finite point cluster... simply one
// "unknown" object at the centroid of the finite points.
#include "fake.hpp"
#include "sortcell/recogniser.hpp"

namespace sortcell::fakes {

class FakeRecogniser final : public Recogniser {
 public:
  static ParamSpecs parameters() {
    auto p = failure_params();
    p.push_back(param_string("name", "unknown", "name given to the object found"));
    return p;
  }

 protected:
  Status on_configure(const Context&, const Params& p) override {
    failures_.load(p);
    name_ = p.get_string("name");
    return failures_.check("configure");
  }
  Result<Recognition> do_recognise(const Frame& frame) override {
    if (auto s = failures_.check("recognise"); !s) return s.error();
    if (!frame.cloud) return make_error("no cloud");
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto& p : frame.cloud->points) {
      if (!std::isfinite(p.z)) continue;
      sum += Eigen::Vector3d(p.x, p.y, p.z);
      ++n;
    }
    Recognition r;
    if (n > 0) {
      SceneObject o;
      o.id = 1;
      o.name = name_;
      o.category = "unknown";
      o.pose.translation() = frame.camera.T_robot_camera * (sum / n);
      r.objects.push_back(o);
    }
    return r;
  }

 private:
  Failures failures_;
  std::string name_;
};

}  // namespace sortcell::fakes

SORTCELL_PLUGIN(sortcell::fakes::FakeRecogniser, sortcell::Recogniser, "fake_recogniser", "1.0.0",
                "test double: one object at the centroid; fail_on/throw_on for error paths");

// A SceneSource that returns a flat organised patch of a given size.
#include "fake.hpp"
#include "sortcell/scene_source.hpp"

namespace sortcell::fakes {

class FakeSceneSource final : public SceneSource {
 public:
  static ParamSpecs parameters() {
    auto p = failure_params();
    p.push_back(param_int("width", 4, 1, 640, "cloud width"));
    p.push_back(param_int("height", 3, 1, 480, "cloud height"));
    return p;
  }

 protected:
  Status on_configure(const Context&, const Params& p) override {
    failures_.load(p);
    width_ = static_cast<int>(p.get_int("width"));
    height_ = static_cast<int>(p.get_int("height"));
    log().debug("fake scene source {}x{}", width_, height_);
    return failures_.check("configure");
  }
  Result<Frame> do_grab() override {
    if (auto s = failures_.check("grab"); !s) return s.error();
    auto cloud = std::make_shared<Cloud>(width_, height_);
    for (int v = 0; v < height_; ++v)
      for (int u = 0; u < width_; ++u) {
        auto& pt = cloud->at(u, v);
        pt.x = 0.01f * u;
        pt.y = 0.01f * v;
        pt.z = 1.0f;
      }
    Frame f;
    f.cloud = cloud;
    f.stamp = context().clock->now();
    f.origin = "fake";
    return f;
  }

 private:
  Failures failures_;
  int width_ = 4, height_ = 3;
};

}  // namespace sortcell::fakes

SORTCELL_PLUGIN(sortcell::fakes::FakeSceneSource, sortcell::SceneSource, "fake_scene_source",
                "1.0.0", "test double: a flat patch; fail_on/throw_on for error paths");

// SceneSource `synthetic`: renders the kernel's simulated world as it is now, like a
// Kinect v1 (core/render), so after the simulator's gripper picks an object the next
// frame shows it gone. Without a simulated world it renders a world spec of its own.
#include "sortcell/render/scene.hpp"
#include "sortcell/scene/camera_io.hpp"
#include "sortcell/scene/world.hpp"
#include "sortcell/scene_source.hpp"

namespace sortcell {
namespace {

class SyntheticSource final : public SceneSource {
 public:
  static ParamSpecs parameters() {
    return {
        param_int("seed", 1, 0, std::int64_t{1} << 48,
                  "seed of the sensor noise (frame n uses seed + n) and of the own world's layout"),
        param_bool("noise", true, "apply the Kinect v1 noise model (off: ideal depth and colour)"),
        param_path("camera", "", "camera.yaml to render with (default: the cell's camera)"),
        param_path("assets", "", "asset folder (default: the bundled configs/assets)"),
        param_path("world", "",
                   "world spec rendered when the cell has no simulated world (placed once)"),
    };
  }

 protected:
  Status on_configure(const Context& ctx, const Params& p) override {
    auto catalogue = !p.get_path("assets").empty()
                         ? render::ModelCatalogue::open(p.get_path("assets"))
                         : render::ModelCatalogue::open_default();
    if (!catalogue) return catalogue.error();
    catalogue_ = *catalogue;
    cell_ = render::complete_cell(ctx.cell ? *ctx.cell : render::default_cell());
    camera_ = cell_.camera;
    if (!p.get_path("camera").empty()) {
      auto camera = scene::read_camera_yaml(p.get_path("camera"));
      if (!camera) return camera.error();
      camera_ = *camera;
    }
    seed_ = static_cast<std::uint64_t>(p.get_int("seed"));
    options_.noise.enabled = p.get_bool("noise");
    frames_ = 0;
    objects_.clear();
    destinations_.clear();
    if (!ctx.world) {
      if (p.get_path("world").empty()) {
        return make_error(
            "synthetic: the cell has no simulated world; give the parameter "
            "`world: SPEC.yaml` to render a world of the source's own");
      }
      auto spec = scene::read_world_spec(p.get_path("world"));
      if (!spec) return spec.error();
      auto objects =
          render::place_objects(*spec, cell_, spec->seed.value_or(seed_), **catalogue, {});
      if (!objects) return objects.error();
      auto destinations = scene::place_destinations(*spec, cell_);
      if (!destinations) return destinations.error();
      objects_ = std::move(*objects);
      destinations_ = std::move(*destinations);
    }
    log().info("synthetic camera: {}x{}, noise {}, {}", camera_.intrinsics.width,
               camera_.intrinsics.height, options_.noise.enabled ? "on" : "off",
               ctx.world ? "rendering the simulated world" : "rendering its own world spec");
    return {};
  }

  Result<Frame> do_grab() override {
    const World* world = context().world;
    const auto objects = world ? world->objects() : objects_;
    const auto destinations = world ? world->destinations() : destinations_;
    auto instances = render::world_instances(objects, destinations, cell_, *catalogue_);
    if (!instances) return make_error("synthetic: " + instances.message());
    options_.seed = seed_ + frames_;
    Frame frame;
    frame.cloud = render::render(*instances, camera_, options_).cloud;
    frame.camera = camera_;
    frame.stamp = context().clock ? context().clock->now() : 0.0;
    frame.origin =
        "synthetic frame " + std::to_string(frames_) +
        (world ? " of the simulated world (revision " + std::to_string(world->revision()) + ")"
               : std::string(" of its own world spec"));
    ++frames_;
    return frame;
  }

 private:
  std::shared_ptr<const render::ModelCatalogue> catalogue_;
  CellGeometry cell_;
  Camera camera_;
  render::RenderOptions options_;
  std::uint64_t seed_ = 1;
  std::uint64_t frames_ = 0;
  std::vector<WorldObject> objects_;
  std::vector<WorldDestination> destinations_;
};

}  // namespace
}  // namespace sortcell

SORTCELL_PLUGIN(sortcell::SyntheticSource, sortcell::SceneSource, "synthetic", "1.0.0",
                "renders the simulated world (or a world spec) like a Kinect v1, with its noise");

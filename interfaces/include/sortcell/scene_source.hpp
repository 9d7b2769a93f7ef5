#pragma once

#include "sortcell/plugin.hpp"

namespace sortcell {

// Where frames come from: files, a renderer of the simulated world, a live sensor.
class SceneSource : public Plugin {
 public:
  static constexpr const char* kInterfaceId = "sortcell.SceneSource";
  static constexpr std::uint32_t kInterfaceVersion = 1;
  ~SceneSource() override;

  // The next frame. A file source returns its frames in order and then an
  // error saying there are no more; a renderer draws the world as it is now.
  Result<Frame> grab() {
    return guarded("grab", [&] { return do_grab(); });
  }

 protected:
  virtual Result<Frame> do_grab() = 0;
};

}  // namespace sortcell

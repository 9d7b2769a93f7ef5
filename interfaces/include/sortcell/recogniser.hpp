#pragma once

#include <utility>
#include <vector>

#include "sortcell/plugin.hpp"

namespace sortcell {

struct Recognition {
  std::vector<SceneObject> objects;  // robot frame; unmatched clusters as name "unknown"
  // Milliseconds per stage, in pipeline order ("preprocess", "keypoints", ...).
  std::vector<std::pair<std::string, double>> stage_ms;
};

// Cloud -> recognised objects (model id, 6D pose, fitness, measured colour and size).
class Recogniser : public Plugin {
 public:
  static constexpr const char* kInterfaceId = "sortcell.Recogniser";
  static constexpr std::uint32_t kInterfaceVersion = 1;
  ~Recogniser() override;

  Result<Recognition> recognise(const Frame& frame) {
    return guarded("recognise", [&] { return do_recognise(frame); });
  }

 protected:
  virtual Result<Recognition> do_recognise(const Frame& frame) = 0;
};

}  // namespace sortcell

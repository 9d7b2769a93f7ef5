// The Recogniser that `cshot` and `fpfh` are: a model library, the shared
// pipeline, and the semantic-map objects it measures. A plugin only picks the
// descriptor.
#pragma once

#include <memory>

#include "sortcell/localfeatures/pipeline.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/scene/model_library.hpp"

namespace sortcell::localfeatures {

// The declared parameters; defaults depend on the descriptor.
ParamSpecs parameters(DescriptorKind kind);

// The semantic-map object of one detection of `model` (id left 0).
SceneObject to_scene_object(const Detection& detection, const scene::ObjectModel& model);

class LocalFeatureRecogniser : public Recogniser {
 public:
  explicit LocalFeatureRecogniser(DescriptorKind kind) : kind_(kind) {}
  ~LocalFeatureRecogniser() override;

 protected:
  Status on_configure(const Context& context, const Params& params) override;
  Result<Recognition> do_recognise(const Frame& frame) override;
  void on_shutdown() noexcept override;

 private:
  DescriptorKind kind_;
  scene::ModelLibrary library_;
  std::vector<const scene::ObjectModel*> used_;  // library models given to the pipeline
  std::unique_ptr<Pipeline> pipeline_;
  bool report_unknown_ = true;
};

}  // namespace sortcell::localfeatures

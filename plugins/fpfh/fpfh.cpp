// Recogniser `fpfh`: the cshot pipeline with geometry-only FPFH descriptors
// (colour still enters the verification and the measured colour word).
#include "sortcell/localfeatures/recogniser.hpp"

namespace {

class FpfhRecogniser final : public sortcell::localfeatures::LocalFeatureRecogniser {
 public:
  FpfhRecogniser() : LocalFeatureRecogniser(sortcell::localfeatures::DescriptorKind::Fpfh) {}
  static sortcell::ParamSpecs parameters() {
    return sortcell::localfeatures::parameters(sortcell::localfeatures::DescriptorKind::Fpfh);
  }
};

}  // namespace

SORTCELL_PLUGIN(FpfhRecogniser, sortcell::Recogniser, "fpfh", "1.0.0",
                "ISS keypoints + FPFH descriptors, RANSAC, ICP and verification");

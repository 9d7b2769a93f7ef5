// Recogniser `cshot`: the paper's pipeline — ISS keypoints and colour SHOT
// (SHOT1344) descriptors, matching, RANSAC, ICP and verification.
#include "sortcell/localfeatures/recogniser.hpp"

namespace {

class CshotRecogniser final : public sortcell::localfeatures::LocalFeatureRecogniser {
 public:
  CshotRecogniser() : LocalFeatureRecogniser(sortcell::localfeatures::DescriptorKind::ColorShot) {}
  static sortcell::ParamSpecs parameters() {
    return sortcell::localfeatures::parameters(sortcell::localfeatures::DescriptorKind::ColorShot);
  }
};

}  // namespace

SORTCELL_PLUGIN(CshotRecogniser, sortcell::Recogniser, "cshot", "1.0.0",
                "ISS keypoints + colour SHOT descriptors, RANSAC, ICP and verification");

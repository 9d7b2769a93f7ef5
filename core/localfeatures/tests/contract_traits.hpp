// Traits of the generic and the Recogniser contract for the cshot and fpfh
// plugins over the conformance library of two procedural models.
// The including test defines SORTCELL_TEST_PLUGIN.
#pragma once

#include <string>
#include <vector>

#include "sortcell/conformance/recogniser_contract.hpp"
#include "sortcell/conformance/test_models.hpp"

namespace localfeatures_contract {

using sortcell::conformance::test_apple;
using sortcell::conformance::test_model_library;

struct Traits {
  using Interface = sortcell::Recogniser;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static std::string recognition_params() {
    return "{models: '" + test_model_library().string() + "', ransac_iterations: 500}";
  }
  static std::string valid_params() { return recognition_params(); }
  static std::vector<std::string> invalid_params() {
    const std::string lib = "models: '" + test_model_library().string() + "'";
    return {"{}",  // models is required
            "{models: '/no/such/folder'}",
            "{" + lib + ", keypoints: harris}",
            "{" + lib + ", voxel: -1}",
            "{" + lib + ", min_scale: 0.9, max_scale: 1.0, estimate_scale: true, unknown_key: 1}",
            "{" + lib + ", model_ids: [no_such_model]}"};
  }
  static bool exercise(sortcell::Recogniser& r, sortcell::conformance::TestEnvironment&) {
    auto frame = sortcell::conformance::make_frame(
        sortcell::conformance::render_frame(nullptr, {}, true), "table");
    return r.recognise(frame).ok();
  }
  static sortcell::Cloud::Ptr model_cloud() { return test_apple(); }
  static std::string model_name() { return "apple"; }
  static double position_tolerance() { return 0.005; }
};

}  // namespace localfeatures_contract

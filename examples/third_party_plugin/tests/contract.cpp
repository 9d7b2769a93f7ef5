#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <sortcell/conformance/plugin_contract.hpp>
#include <sortcell/recogniser.hpp>

namespace {
struct Traits {
  using Interface = sortcell::Recogniser;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static std::string valid_params() { return "{min_height: 0.02}"; }
  static std::vector<std::string> invalid_params() { return {"{min_height: -1}", "{min_height: tall}"}; }
  static bool exercise(sortcell::Recogniser& r, sortcell::conformance::TestEnvironment&) {
    auto cloud = std::make_shared<sortcell::Cloud>(2, 1);
    (*cloud)[0].getVector3fMap() << 0.5f, 0.0f, 0.10f;
    (*cloud)[1].getVector3fMap() << 0.6f, 0.1f, 0.05f;
    sortcell::Frame frame;
    frame.cloud = cloud;
    auto found = r.recognise(frame);
    return found.ok() && found->objects.size() == 1 &&
           std::abs(found->objects[0].pose.translation().z() - 0.10) < 1e-6;
  }
};
}  // namespace

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, Traits);

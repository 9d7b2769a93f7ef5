// The generic and the Recogniser contract on the `cshot` plugin.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "contract_traits.hpp"
#include "sortcell/conformance/plugin_contract.hpp"

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, localfeatures_contract::Traits);
TEST_CASE_TEMPLATE_INVOKE(sortcell_recogniser_contract, localfeatures_contract::Traits);

TEST_CASE("cshot: an apple near the work-area corner is found, and the plugin logs") {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  auto recogniser = configured<Recogniser>(*lib, env, localfeatures_contract::Traits::recognition_params());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.7, -0.25, 0.0);
  auto model = localfeatures_contract::test_apple();
  auto result = recogniser->recognise(make_frame(render_frame(model.get(), pose, true), "model"));
  REQUIRE(result.ok());
  CHECK(env.log_text().find("descriptor cshot") != std::string::npos);
  CHECK(named(*result).size() == 1);
}

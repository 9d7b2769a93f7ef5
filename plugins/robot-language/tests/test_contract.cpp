// The generic plugin contract and the LanguageBackend's promises, on the real .so.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "sortcell/conformance/plugin_contract.hpp"
#include "sortcell/kinematics/arm.hpp"
#include "sortcell/language_backend.hpp"

namespace {

sortcell::Kinematics* default_arm() {
  static auto arm =
      sortcell::kinematics::load_arm(SORTCELL_SOURCE_DIR "/configs/arm/sortcell_arm.urdf");
  REQUIRE(arm.ok());
  return arm->get();
}

struct Traits {
  using Interface = sortcell::LanguageBackend;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static std::string valid_params() { return "{row_time: 0.05, joint_speed: 80}"; }
  static std::vector<std::string> invalid_params() {
    return {"{row_time: -1}", "{max_rows: many}", "{home_seed: [.nan, 0, 0, 0, 0, 0]}"};
  }
  static void prepare(sortcell::conformance::TestEnvironment& env) {
    env.context().kinematics = default_arm();
  }
  static bool exercise(sortcell::LanguageBackend& b, sortcell::conformance::TestEnvironment&) {
    auto m = b.compile("INIT\nBEGIN\nMOVEP X 0.5 Y 0 Z 0.2\nEND\n", "x.rl");
    return m.ok() && m->rows.size() >= 4;
  }
};

}  // namespace

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, Traits);

TEST_CASE("the backend emits programs it compiles, and reports every error of a file") {
  using namespace sortcell;
  conformance::TestEnvironment env;
  Traits::prepare(env);
  auto lib = conformance::open_library(SORTCELL_TEST_PLUGIN);
  auto backend = conformance::configured<LanguageBackend>(*lib, env);

  Intention in;
  in.home = {0.3, 0, 0.6};
  PickPlaceTask t;
  t.label = "red apple", t.destination = "left basket", t.object_id = 1;
  t.grasp = {0.5, 0.1, 0.04}, t.approach = {0.5, 0.1, 0.14};
  t.place = {0.35, 0.65, 0.2}, t.place_above = {0.35, 0.65, 0.3};
  in.tasks = {t};
  auto source = backend->emit(in);
  REQUIRE(source.ok());
  auto m = backend->compile(*source, "emitted.rl");
  REQUIRE_MESSAGE(m.ok(), (m.ok() ? "" : m.message()));
  CHECK(m->rows.front().check_code == kCheckInit);

  auto bad = backend->compile("INIT\nBEGIN\nFLY X 1\nHAND\n", "bad.rl");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.message().find("bad.rl:3:1: error: unknown command 'FLY'") != std::string::npos);
  CHECK(bad.message().find("\nbad.rl:4:5: error: HAND expects ON or OFF") != std::string::npos);
  CHECK(bad.message().find("bad.rl:4:5: error: missing END") != std::string::npos);

  t.grasp.x() = std::nan("");
  in.tasks = {t};
  CHECK_FALSE(backend->emit(in).ok());
}

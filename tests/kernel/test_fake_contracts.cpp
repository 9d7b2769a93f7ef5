// The generic contract suite, run on every fake: proves the suite itself can pass and fail.
#include "sortcell/conformance/plugin_contract.hpp"
#include "sortcell/joint_bus.hpp"
#include "sortcell/language_backend.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/rule_matcher.hpp"
#include "sortcell/scene_source.hpp"
#include "sortcell/speech_io.hpp"
#include "test_support.hpp"

using namespace sortcell;
using sortcell::conformance::TestEnvironment;

namespace {
const std::vector<std::string> kInvalid = {"{fail_on: [configure]}", "{fail_on: 3}"};

struct SceneTraits {
  using Interface = SceneSource;
  static std::string library() { return test::fake("fake_scene_source"); }
  static std::string valid_params() { return "{width: 5, height: 5}"; }
  static std::vector<std::string> invalid_params() { return {"{width: 0}", "{fail_on: [configure]}"}; }
  static bool exercise(SceneSource& s, TestEnvironment&) { return s.grab().ok(); }
};
struct RecogniserTraits {
  using Interface = Recogniser;
  static std::string library() { return test::fake("fake_recogniser"); }
  static std::string valid_params() { return "{}"; }
  static std::vector<std::string> invalid_params() { return kInvalid; }
  static bool exercise(Recogniser& r, TestEnvironment&) {
    Frame f;
    f.cloud = std::make_shared<Cloud>(1, 1);
    return r.recognise(f).ok();
  }
};
struct SpeechTraits {
  using Interface = SpeechIO;
  static std::string library() { return test::fake("fake_speech"); }
  static std::string valid_params() { return "{turns: [hello]}"; }
  static std::vector<std::string> invalid_params() { return kInvalid; }
  static bool exercise(SpeechIO& s, TestEnvironment&) { return s.say("hi", "en").ok(); }
};
struct MatcherTraits {
  using Interface = RuleMatcher;
  static std::string library() { return test::fake("fake_rule_matcher"); }
  static std::string valid_params() { return "{}"; }
  static std::vector<std::string> invalid_params() { return kInvalid; }
  static bool exercise(RuleMatcher& m, TestEnvironment&) { return m.rules().ok(); }
};
struct LanguageTraits {
  using Interface = LanguageBackend;
  static std::string library() { return test::fake("fake_language"); }
  static std::string valid_params() { return "{}"; }
  static std::vector<std::string> invalid_params() { return kInvalid; }
  static bool exercise(LanguageBackend& l, TestEnvironment&) { return l.compile("MOVEJ 0 0", "x.rl").ok(); }
};
struct BusTraits {
  using Interface = JointBus;
  static std::string library() { return test::fake("fake_joint_bus"); }
  static std::string valid_params() { return "{joints: 2}"; }
  static std::vector<std::string> invalid_params() { return {"{joints: 99}", "{fail_on: [configure]}"}; }
  static bool exercise(JointBus& b, TestEnvironment&) { return b.state().ok(); }
};
}  // namespace

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, SceneTraits, RecogniserTraits, SpeechTraits,
                          MatcherTraits, LanguageTraits, BusTraits);

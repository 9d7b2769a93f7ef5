#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "sortcell/conformance/plugin_contract.hpp"
#include "sortcell/conformance/rule_matcher_contract.hpp"

namespace {

struct TopicTreeTraits {
  using Interface = sortcell::RuleMatcher;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static std::string valid_params() {
    return std::string("{lexicon_dir: \"") + SORTCELL_TEST_LEXICON_DIR + "\"}";
  }
  static std::vector<std::string> invalid_params() {
    return {"{on_corrupt: explode}", "{persist: maybe}", "{lexicon_dir: /no/such/folder}"};
  }
  static bool exercise(sortcell::RuleMatcher& m, sortcell::conformance::TestEnvironment&) {
    return m.match_all(sortcell::conformance::paper_scene(), "en").ok();
  }
};

}  // namespace

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, TopicTreeTraits);
TEST_CASE_TEMPLATE_INVOKE(sortcell_rule_matcher_contract, TopicTreeTraits);

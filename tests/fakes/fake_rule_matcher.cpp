// A RuleMatcher that accepts every complete command and covers nothing.
#include "fake.hpp"
#include "sortcell/rule_matcher.hpp"

namespace sortcell::fakes {

class FakeRuleMatcher final : public RuleMatcher {
 public:
  static ParamSpecs parameters() { return failure_params(); }

 protected:
  Status on_configure(const Context&, const Params& p) override {
    failures_.load(p);
    return failures_.check("configure");
  }
  Result<MatchResult> do_submit(const Command& command, const SemanticMap&) override {
    if (auto s = failures_.check("submit"); !s) return s.error();
    MatchResult r;
    r.state = command.complete ? MatchResult::State::Valid : MatchResult::State::Incomplete;
    if (command.complete) rules_.push_back({static_cast<int>(rules_.size()) + 1, command.object,
                                            command.destination, command.text, command.language});
    r.guidance = command.complete ? "Okay." : "Please give a complete rule.";
    return r;
  }
  Result<MatchResult> do_match_all(const SemanticMap&, const std::string&) override {
    if (auto s = failures_.check("match_all"); !s) return s.error();
    MatchResult r;
    r.state = MatchResult::State::AllCovered;
    return r;
  }
  Result<std::string> do_describe(const SemanticMap& map, const std::string&) override {
    return "Here are " + std::to_string(map.objects.size()) + " objects.";
  }
  Result<std::vector<Rule>> do_rules() override { return rules_; }
  Status do_forget(std::optional<int>) override {
    rules_.clear();
    return {};
  }

 private:
  Failures failures_;
  std::vector<Rule> rules_;
};

}  // namespace sortcell::fakes

SORTCELL_PLUGIN(sortcell::fakes::FakeRuleMatcher, sortcell::RuleMatcher, "fake_rule_matcher",
                "1.0.0", "test double: accepts complete commands; fail_on/throw_on");

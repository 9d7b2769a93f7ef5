// A SpeechIO that hears its `turns` one by one and records what it says.
#include "fake.hpp"
#include "sortcell/speech_io.hpp"

namespace sortcell::fakes {

class FakeSpeech final : public SpeechIO {
 public:
  static ParamSpecs parameters() {
    auto p = failure_params();
    p.push_back(param_strings("turns", {}, "what the user says, in order"));
    return p;
  }

 protected:
  Status on_configure(const Context&, const Params& p) override {
    failures_.load(p);
    turns_ = p.get_strings("turns");
    return failures_.check("configure");
  }
  Result<Utterance> do_listen() override {
    if (auto s = failures_.check("listen"); !s) return s.error();
    Utterance u;
    if (next_ >= turns_.size()) {
      u.status = Utterance::Status::Closed;
      return u;
    }
    u.status = Utterance::Status::Heard;
    u.text = turns_[next_++];
    u.confidence = 1.0;
    return u;
  }
  Status do_say(const std::string& text, const std::string&) override {
    if (auto s = failures_.check("say"); !s) return s;
    log().info("say: {}", text);
    return {};
  }

 private:
  Failures failures_;
  std::vector<std::string> turns_;
  std::size_t next_ = 0;
};

}  // namespace sortcell::fakes

SORTCELL_PLUGIN(sortcell::fakes::FakeSpeech, sortcell::SpeechIO, "fake_speech", "1.0.0",
                "test double: scripted turns; fail_on/throw_on for error paths");

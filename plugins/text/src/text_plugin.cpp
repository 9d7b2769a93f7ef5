// SpeechIO `text`: user turns typed on stdin (with a prompt) or read from a
// script file; the robot's words go to stdout. For transcripts and tests.
#include <fstream>
#include <iostream>
#include <memory>

#include "sortcell/speech_io.hpp"

namespace sortcell {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

// CJK ideographs and punctuation mark a Chinese turn (any byte >= 0xE3 lead
// of a 3-byte UTF-8 sequence in U+3000..U+9FFF, U+FF00..).
bool looks_chinese(const std::string& s) {
  for (std::size_t i = 0; i + 2 < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0xE3 && c <= 0xE9) return true;
    if (c == 0xEF && static_cast<unsigned char>(s[i + 1]) >= 0xBC) return true;
  }
  return false;
}

class TextSpeech final : public SpeechIO {
 public:
  static ParamSpecs parameters() {
    return {
        param_path("script", std::string(),
                   "user turns, one a line ('#' comments and blank lines skipped); stdin when "
                   "not given"),
        param_bool("echo", false,
                   "write each turn to stdout as 'user: ...' and robot words as 'robot: ...'"),
        param_string("prompt", "> ", "prompt shown before reading a line from an interactive stdin"),
        param_path("output", std::string(), "write the robot's words to this file instead of stdout"),
    };
  }

 protected:
  Status on_configure(const Context&, const Params& p) override {
    echo_ = p.get_bool("echo");
    prompt_ = p.get_string("prompt");
    if (!p.get_string("script").empty()) {
      script_name_ = p.get_path("script").string();
      auto file = std::make_unique<std::ifstream>(p.get_path("script"));
      if (!*file) return make_error(script_name_ + ": error: cannot open the script");
      script_ = std::move(file);
    }
    if (!p.get_string("output").empty()) {
      auto file = std::make_unique<std::ofstream>(p.get_path("output"), std::ios::app);
      if (!*file) return make_error(p.get_path("output").string() + ": error: cannot write");
      output_ = std::move(file);
    }
    return {};
  }

  Result<Utterance> do_listen() override {
    std::istream& in = script_ ? *script_ : std::cin;
    std::string line;
    while (true) {
      if (!script_ && !prompt_.empty()) out() << prompt_ << std::flush;
      if (!std::getline(in, line)) break;
      line = trim(line);
      if (line.empty() || (script_ && line[0] == '#')) continue;
      if (echo_) out() << "user: " << line << '\n' << std::flush;
      Utterance u;
      u.status = Utterance::Status::Heard;
      u.text = line;
      u.confidence = 1.0;
      u.language = looks_chinese(line) ? "zh" : "en";
      return u;
    }
    if (!script_ && !prompt_.empty()) out() << '\n' << std::flush;
    Utterance closed;
    closed.status = Utterance::Status::Closed;
    return closed;
  }

  Status do_say(const std::string& text, const std::string&) override {
    out() << (echo_ ? "robot: " : "") << text << '\n' << std::flush;
    if (!out()) return make_error("cannot write the robot's words");
    return {};
  }

 private:
  std::ostream& out() { return output_ ? *output_ : std::cout; }

  bool echo_ = false;
  std::string prompt_;
  std::string script_name_;
  std::unique_ptr<std::istream> script_;
  std::unique_ptr<std::ostream> output_;
};

}  // namespace
}  // namespace sortcell

SORTCELL_PLUGIN(sortcell::TextSpeech, sortcell::SpeechIO, "text", "1.0.0",
                "typed turns from stdin or a script file; robot words to stdout");

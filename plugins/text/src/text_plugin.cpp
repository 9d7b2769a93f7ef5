// SpeechIO `text`: user turns typed on stdin (with a prompt) or read from a
// script file; the robot's words go to stdout. For transcripts and tests.
#include <poll.h>
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string_view>
#include <utility>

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
                   "user turns, one a line ('#' comments and blank lines skipped; a line "
                   "starting 'while moving:' is said while the arm moves); stdin when not given"),
        param_bool("echo", false,
                   "write each turn to stdout as 'user: ...' and robot words as 'robot: ...'"),
        param_string("prompt", "> ",
                     "prompt shown before reading a line from an interactive stdin"),
        param_path("output", std::string(),
                   "write the robot's words to this file instead of stdout"),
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
    if (!script_ && !prompt_.empty()) out() << prompt_ << std::flush;
    auto line = next_line();
    if (!line) {
      if (!script_ && !prompt_.empty()) out() << '\n' << std::flush;
      Utterance closed;
      closed.status = Utterance::Status::Closed;
      return closed;
    }
    if (line->rfind(kWhileMoving, 0) == 0) line = trim(line->substr(kWhileMoving.size()));
    return heard(*line);
  }

  // A script's next line is said during motion when it starts with
  // "while moving:"; typed input counts when a line is waiting on stdin.
  Result<Utterance> do_poll() override {
    if (script_) {
      if (!lookahead_) lookahead_ = next_line();
      if (!lookahead_ || lookahead_->rfind(kWhileMoving, 0) != 0) return Utterance{};
      return do_listen();
    }
    pollfd in{STDIN_FILENO, POLLIN, 0};
    if (std::cin.rdbuf()->in_avail() > 0 || ::poll(&in, 1, 0) > 0) return do_listen();
    return Utterance{};
  }

  Status do_say(const std::string& text, const std::string&) override {
    out() << (echo_ ? "robot: " : "") << text << '\n' << std::flush;
    if (!out()) return make_error("cannot write the robot's words");
    return {};
  }

 private:
  static constexpr std::string_view kWhileMoving = "while moving:";

  std::ostream& out() { return output_ ? *output_ : std::cout; }

  // The next turn: a non-empty line (in a script, not a # comment).
  std::optional<std::string> next_line() {
    if (lookahead_) return std::exchange(lookahead_, std::nullopt);
    std::istream& in = script_ ? *script_ : std::cin;
    for (std::string line; std::getline(in, line);) {
      line = trim(line);
      if (!line.empty() && !(script_ && line[0] == '#')) return line;
    }
    return std::nullopt;
  }

  Utterance heard(const std::string& line) {
    if (echo_) out() << "user: " << line << '\n' << std::flush;
    Utterance u;
    u.status = Utterance::Status::Heard;
    u.text = line;
    u.confidence = 1.0;
    u.language = looks_chinese(line) ? "zh" : "en";
    return u;
  }

  bool echo_ = false;
  std::string prompt_;
  std::string script_name_;
  std::unique_ptr<std::istream> script_;
  std::optional<std::string> lookahead_;
  std::unique_ptr<std::ostream> output_;
};

}  // namespace
}  // namespace sortcell

SORTCELL_PLUGIN(sortcell::TextSpeech, sortcell::SpeechIO, "text", "1.0.0",
                "typed turns from stdin or a script file; robot words to stdout");

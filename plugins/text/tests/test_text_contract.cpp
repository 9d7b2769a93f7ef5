// The text SpeechIO: the generic and the SpeechIO contract, and its own promises.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <fstream>
#include <sstream>

#include "sortcell/conformance/plugin_contract.hpp"
#include "sortcell/conformance/speech_io_contract.hpp"

namespace {

using sortcell::SpeechIO;
using sortcell::Utterance;
using sortcell::conformance::TestEnvironment;

std::string write(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
  return file.string();
}

struct TextTraits {
  using Interface = SpeechIO;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static std::string valid_params() { return "{echo: true, prompt: ''}"; }
  static std::vector<std::string> invalid_params() {
    return {"{echo: 3}", "{script: /nonexistent/sortcell/script.txt}"};
  }
  static bool exercise(SpeechIO& s, TestEnvironment&) {
    return s.set_vocabulary(sortcell::Vocabulary{}).ok();
  }
  static std::string finite_params(const std::filesystem::path& dir) {
    write(dir / "script.txt", "# a comment\nput all red apples in the left basket\n\n把红苹果放到左边的筐里\n");
    return "{script: script.txt, output: out.txt}";
  }
};

}  // namespace

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, TextTraits);
TEST_CASE_TEMPLATE_INVOKE(sortcell_speech_io_contract, TextTraits);

TEST_CASE("text: a script gives its turns in order, skips comments, then closes; echo writes a transcript") {
  using namespace sortcell::conformance;
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  write(env.root() / "turns.txt", "  put the pears in the right box  \n# skipped\n\n把苹果放到左边\n");
  auto speech = configured<SpeechIO>(
      *lib, env, "{script: turns.txt, echo: true, output: transcript.txt}", env.root());
  auto first = speech->listen();
  REQUIRE(first.ok());
  CHECK(first->status == Utterance::Status::Heard);
  CHECK(first->text == "put the pears in the right box");
  CHECK(first->language == "en");
  CHECK(first->confidence == doctest::Approx(1.0));
  REQUIRE(speech->say("Which basket?", "en").ok());
  auto second = speech->listen();
  REQUIRE(second.ok());
  CHECK(second->text == "把苹果放到左边");
  CHECK(second->language == "zh");
  auto end = speech->listen();
  REQUIRE(end.ok());
  CHECK(end->status == Utterance::Status::Closed);
  speech->shutdown();

  std::ifstream in(env.root() / "transcript.txt");
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str() ==
        "user: put the pears in the right box\nrobot: Which basket?\nuser: 把苹果放到左边\n");
}

TEST_CASE("text: a script line 'while moving:' is heard by poll, other lines wait for listen") {
  using namespace sortcell::conformance;
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  write(env.root() / "turns.txt", "put the pears in the right box\nwhile moving: stop\nwhile moving: status\n");
  auto speech = configured<SpeechIO>(*lib, env, "{script: turns.txt}", env.root());
  auto early = speech->poll();
  REQUIRE(early.ok());
  CHECK(early->status == Utterance::Status::Silence);  // an ordinary turn waits for its prompt
  auto first = speech->listen();
  REQUIRE(first.ok());
  CHECK(first->text == "put the pears in the right box");
  auto moving = speech->poll();
  REQUIRE(moving.ok());
  CHECK(moving->status == Utterance::Status::Heard);
  CHECK(moving->text == "stop");
  auto at_prompt = speech->listen();  // said at a prompt instead: the same words
  REQUIRE(at_prompt.ok());
  CHECK(at_prompt->text == "status");
  auto end = speech->poll();
  REQUIRE(end.ok());
  CHECK(end->status == Utterance::Status::Silence);
}

TEST_CASE("text: a missing script is refused at configure with its name") {
  using namespace sortcell::conformance;
  auto lib = open_library(SORTCELL_TEST_PLUGIN);
  TestEnvironment env;
  auto created = lib->create<SpeechIO>();
  REQUIRE(created.ok());
  auto params = check_params(*lib, "{script: missing.txt}", env.root());
  REQUIRE(params.ok());
  auto status = (*created)->configure(env.context(), params.params);
  REQUIRE_FALSE(status.ok());
  CHECK(status.message().find("missing.txt") != std::string::npos);
}

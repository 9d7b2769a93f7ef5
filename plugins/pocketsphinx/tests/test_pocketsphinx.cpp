// The pocketsphinx SpeechIO on real audio: the contracts, commands spoken by
// espeak-ng recognised and parsed, off-domain speech rejected, objects that are
// not on the table still heard, speech out written to WAV files.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <fstream>

#include "audio.hpp"
#include "sortcell/conformance/plugin_contract.hpp"
#include "sortcell/conformance/speech_io_contract.hpp"
#include "sortcell/understanding/understanding.hpp"
#include "voice.hpp"

namespace {

using namespace sortcell;
using sortcell::conformance::TestEnvironment;

// A spoken command as a 16 kHz WAV in `dir`.
std::string speak(const std::filesystem::path& dir, const std::string& name,
                  const std::string& text) {
  auto audio = speech::synthesise(text, speech::VoiceSettings{"en-us", 150, 50});
  REQUIRE_MESSAGE(audio.ok(), (audio.ok() ? "" : audio.message()));
  const auto file = dir / (name + ".wav");
  REQUIRE(speech::write_wav(file, speech::resample(*audio, 16000)).ok());
  return file.string();
}

std::string base_params(const std::filesystem::path& dir) {
  return std::string("speak_to: wav, wav_out: ") + (dir / "said").string() +
         ", extra_dictionary: " SORTCELL_EXTRA_DIC;
}

struct SphinxTraits {
  using Interface = SpeechIO;
  static std::string library() { return SORTCELL_TEST_PLUGIN; }
  static std::string valid_params() {
    return "{speak_to: wav, wav_out: " +
           (std::filesystem::temp_directory_path() / "sortcell-contract-said.wav").string() + "}";
  }
  static std::vector<std::string> invalid_params() {
    return {"{rate: 5}", "{speak_to: loudly}", "{speak_to: wav}",
            "{input: /nonexistent/sortcell/command.wav}", "{model: /nonexistent/model}"};
  }
  static bool exercise(SpeechIO& s, TestEnvironment&) {
    return s.set_vocabulary(Vocabulary{}).ok();
  }
  static std::string finite_params(const std::filesystem::path& dir) {
    speak(dir, "command", "put the pears in the right basket");
    std::ofstream(dir / "script.txt")
        << "wav: command.wav\nput all red apples in the left basket\n";
    return "{script: script.txt, " + base_params(dir) + "}";
  }
};

using Turns = std::vector<std::pair<std::string, std::string>>;  // file name, text

// A configured plugin whose script names the given WAV files, one turn each.
struct Session {
  TestEnvironment env;
  std::shared_ptr<SpeechIO> speech;
  std::shared_ptr<PluginLibrary> lib = conformance::open_library(SORTCELL_TEST_PLUGIN);

  explicit Session(const Turns& turns, const std::string& extra = "") {
    std::ofstream script(env.root() / "script.txt");
    for (const auto& [name, text] : turns)
      script << "wav: " << speak(env.root(), name, text) << '\n';
    script.close();
    speech = conformance::configured<SpeechIO>(
        *lib, env, "{script: script.txt, " + base_params(env.root()) + extra + "}", env.root());
  }
};

Command parse(const std::string& text) {
  static const auto u = understanding::Understanding::load(understanding::default_lexicon_dir());
  REQUIRE(u.ok());
  return u->understand(text, "en");
}

}  // namespace

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, SphinxTraits);
TEST_CASE_TEMPLATE_INVOKE(sortcell_speech_io_contract, SphinxTraits);

TEST_CASE("pocketsphinx: a spoken command is heard and parses to the rule that was said") {
  Session s(Turns{{"apples", "put all red apples in the left basket"}});
  Vocabulary v;
  v.scene_objects = {"apple", "pear"};
  v.scene_colours = {"red", "green"};
  v.destinations = {"basket"};
  v.locations = {"left", "right"};
  REQUIRE(s.speech->set_vocabulary(v).ok());
  auto u = s.speech->listen();
  REQUIRE_MESSAGE(u.ok(), (u.ok() ? "" : u.message()));
  INFO("status " << to_string(u->status) << ", confidence " << u->confidence);
  REQUIRE(u->status == Utterance::Status::Heard);
  INFO("heard: " << u->text);
  CHECK(u->confidence > 0.5);
  const Command c = parse(u->text);
  CHECK(c.intent == Intent::Sort);
  CHECK(c.object.name == std::optional<std::string>("apple"));
  CHECK(c.object.colour == std::optional<std::string>("red"));
  CHECK(c.object.quantity == std::optional<int>(kQuantityAll));
  CHECK(c.destination.location == std::optional<std::string>("left"));
  CHECK(c.complete);
  auto end = s.speech->listen();
  REQUIRE(end.ok());
  CHECK(end->status == Utterance::Status::Closed);
}

TEST_CASE("pocketsphinx: off-domain speech is rejected, not forced into a command") {
  Session s(Turns{{"weather", "what will the weather be like in paris tomorrow afternoon"}});
  auto u = s.speech->listen();
  REQUIRE(u.ok());
  CHECK(u->status == Utterance::Status::Rejected);
  CHECK(u->confidence < 0.5);
  CHECK(u->text.empty());
}

TEST_CASE("pocketsphinx: objects that are not on the table are still heard") {
  Session s(Turns{{"bananas", "put the bananas in the left basket"}});
  Vocabulary v;
  v.scene_objects = {"apple"};
  v.scene_colours = {"red"};
  v.destinations = {"basket"};
  v.locations = {"left", "right"};
  REQUIRE(s.speech->set_vocabulary(v).ok());
  auto u = s.speech->listen();
  REQUIRE(u.ok());
  REQUIRE(u->status == Utterance::Status::Heard);
  INFO("heard: " << u->text);
  const Command c = parse(u->text);
  CHECK(c.object.name == std::optional<std::string>("banana"));
  // Reported, not required: this espeak-ng voice's "left" is often lost
  // ("in the baskets"); eval-speech measures such word errors.
  WARN(c.destination.location == std::optional<std::string>("left"));
}

TEST_CASE("pocketsphinx: a WAV without speech is silence; an input file ends with Closed") {
  TestEnvironment env;
  speech::Audio quiet;
  quiet.samples.assign(16000 * 2, 0);
  REQUIRE(speech::write_wav(env.root() / "quiet.wav", quiet).ok());
  auto lib = conformance::open_library(SORTCELL_TEST_PLUGIN);
  auto s = conformance::configured<SpeechIO>(
      *lib, env, "{input: quiet.wav, " + base_params(env.root()) + "}", env.root());
  auto u = s->listen();
  REQUIRE(u.ok());
  CHECK(u->status == Utterance::Status::Silence);
  auto end = s->listen();
  REQUIRE(end.ok());
  CHECK(end->status == Utterance::Status::Closed);
}

TEST_CASE("pocketsphinx: say() writes numbered WAV files without an audio device") {
  Session s(Turns{});
  REQUIRE(s.speech->say("There are no bananas on the table.", "en").ok());
  REQUIRE(s.speech->say("桌子上没有香蕉。", "zh").ok());
  for (const char* name : {"said/say_0001.wav", "said/say_0002.wav"}) {
    auto wav = speech::read_wav(s.env.root() / name);
    REQUIRE_MESSAGE(wav.ok(), name);
    CHECK(wav->seconds() > 0.5);
  }
}

TEST_CASE("pocketsphinx: poll() takes the script's next line only when it is said while moving") {
  TestEnvironment env;
  std::ofstream(env.root() / "script.txt") << "put all red apples in the left basket\n"
                                           << "# a comment\n"
                                           << "while moving: stop\n"
                                           << "what do you see\n";
  auto lib = conformance::open_library(SORTCELL_TEST_PLUGIN);
  auto s = conformance::configured<SpeechIO>(
      *lib, env, "{script: script.txt, " + base_params(env.root()) + "}", env.root());
  auto quiet = s->poll();  // the first line is said at the prompt, not while moving
  REQUIRE(quiet.ok());
  CHECK(quiet->status == Utterance::Status::Silence);
  auto first = s->listen();
  REQUIRE(first.ok());
  CHECK(first->text == "put all red apples in the left basket");
  auto stop = s->poll();
  REQUIRE(stop.ok());
  CHECK(stop->status == Utterance::Status::Heard);
  CHECK(stop->text == "stop");
  auto nothing = s->poll();
  REQUIRE(nothing.ok());
  CHECK(nothing->status == Utterance::Status::Silence);
  auto last = s->listen();
  REQUIRE(last.ok());
  CHECK(last->text == "what do you see");
  CHECK(s->listen()->status == Utterance::Status::Closed);
}

// The paper's dialogue spoken: espeak-ng WAVs of the user's three turns,
// generated here, named by a `wav:` script and decoded by the pocketsphinx
// SpeechIO of configs/fruit_cell_speech.yaml, closed loop on the simulator.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <fstream>
#include <map>

#include "audio.hpp"
#include "sortcell/conformance/temp_dir.hpp"
#include "sortcell/kernel/cell.hpp"
#include "sortcell/kernel/session.hpp"
#include "voice.hpp"

using namespace sortcell;

namespace {

using sortcell::conformance::TempDir;
const std::filesystem::path kSource = SORTCELL_SOURCE_DIR;

// Writes an espeak-ng WAV into `dir` for each (file name, text).
void synthesise_turns(const TempDir& dir,
                      const std::vector<std::pair<std::string, std::string>>& turns) {
  for (const auto& [name, text] : turns) {
    auto audio = speech::synthesise(text, speech::VoiceSettings{"en-us", 150, 50});
    REQUIRE_MESSAGE(audio.ok(), (audio.ok() ? "" : audio.message()));
    REQUIRE(speech::write_wav(dir.path / name, *audio).ok());
  }
}

// The session of configs/fruit_cell_speech.yaml on the paper's world, its user
// turns the `script` lines (naming WAVs in `dir`), its words spoken to dir/said.
kernel::SessionReport run_spoken_session(const TempDir& dir, const std::string& script) {
  std::ofstream(dir.path / "script.txt") << script;
  auto config = kernel::load_cell_config(kSource / "configs/fruit_cell_speech.yaml");
  REQUIRE_MESSAGE(config.ok(), (config.ok() ? "" : config.message()));
  kernel::CellOptions options;
  options.state_dir = dir.path / "state";
  YAML::Node speech;
  speech["script"] = (dir.path / "script.txt").string();
  speech["speak_to"] = "wav";  // no audio device here
  speech["wav_out"] = (dir.path / "said").string();
  options.param_overrides["speech"] = speech;
  auto cell = kernel::Cell::open(*config, options);
  REQUIRE_MESSAGE(cell.ok(), (cell.ok() ? "" : cell.message()));
  REQUIRE(kernel::Session::reset_world(**cell, kSource / "configs/worlds/paper.yaml").ok());
  kernel::Session session(**cell, kernel::SessionOptions{});
  auto report = session.run();
  REQUIRE_MESSAGE(report.ok(), (report.ok() ? "" : report.message()));
  return *report;
}

}  // namespace

TEST_CASE("the paper's dialogue from espeak-ng WAVs sorts three red apples left, two green right") {
  TempDir dir;
  synthesise_turns(dir, {{"turn1.wav", "sort fruit"},
                         {"turn2.wav", "place all red apples in the left basket"},
                         {"turn3.wav", "put all green apples in the right basket"}});
  const auto report = run_spoken_session(dir, "wav: turn1.wav\nwav: turn2.wav\nwav: turn3.wav\n");
  INFO(report.to_json());

  std::map<std::string, std::map<std::string, int>> where;
  for (const auto& o : report.objects) ++where[o.name + "/" + o.colour][o.final_place];
  CHECK(where["apple/red"]["left"] == 3);
  CHECK(where["apple/green"]["right"] == 2);
  CHECK(report.completed);
  // Both rules were heard; "sort fruit" may come back as "not understood"
  // (a short espeak-ng utterance, docs/speech.md), which the session answers.
  int heard = 0;
  for (const auto& t : report.transcript) heard += t.speaker == "user";
  CHECK(heard >= 2);
  CHECK(report.rules_json.size() == 2);
  // The robot's words were spoken to WAV files.
  CHECK(std::filesystem::exists(dir.path / "said" / "say_0001.wav"));
}

TEST_CASE("a stop spoken while the arm moves (an espeak-ng WAV, polled) halts the round") {
  TempDir dir;
  // "stop sorting": espeak-ng's bare "stop" at this voice is rejected as not
  // understood (docs/speech.md, known failures), which would test nothing here.
  synthesise_turns(dir, {{"place.wav", "place all red apples in the left basket"},
                         {"stop.wav", "stop sorting"}});
  const auto report = run_spoken_session(dir, "wav: place.wav\nwhile moving: wav: stop.wav\n");
  INFO(report.to_json());
  REQUIRE(report.transcript.size() >= 2);
  CHECK(report.transcript[report.transcript.size() - 2].speaker == "user");
  CHECK(report.transcript[report.transcript.size() - 2].text.find("stop") != std::string::npos);
  CHECK(report.transcript.back().text == "Okay, I stop.");
  CHECK(report.picks < 3);  // the round did not finish
  CHECK(report.faults.empty());
}

TEST_CASE("bananas spoken with none on the table are heard, and the session says there are none") {
  TempDir dir;
  synthesise_turns(dir, {{"bananas.wav", "put the bananas in the left basket"}});
  const auto report = run_spoken_session(dir, "wav: bananas.wav\n");
  INFO(report.to_json());
  bool told = false;
  for (const auto& t : report.transcript)
    told = told || (t.speaker != "user" && t.text.find("no bananas") != std::string::npos);
  CHECK(told);
  CHECK(report.picks == 0);
}

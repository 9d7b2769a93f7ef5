// The behavioural contract of a SpeechIO. Use it beside plugin_contract.hpp:
//
//   struct Traits {
//     using Interface = sortcell::SpeechIO;
//     static std::string library();   // the plugin file
//     // YAML of a plugin whose input is finite and needs no device, with its
//     // speech out going to files or a stream: {script: ...} / {input: file.wav ...}.
//     // `dir` is a fresh temporary folder the traits may fill (scripts, WAVs).
//     static std::string finite_params(const std::filesystem::path& dir);
//   };
//   TEST_CASE_TEMPLATE_INVOKE(sortcell_speech_io_contract, Traits);
//
// Promised: listen() returns utterances and, once the input has ended, Closed
// (never blocks, never an exception); confidence is within 0..1 and Heard
// carries text; say() returns for English and Chinese text; set_vocabulary()
// is accepted at any time after configure.
#pragma once

#include <filesystem>
#include <string>

#include "sortcell/conformance/environment.hpp"
#include "sortcell/conformance/plugin_contract.hpp"
#include "sortcell/speech_io.hpp"

TEST_CASE_TEMPLATE_DEFINE("speech io contract", Traits, sortcell_speech_io_contract) {
  using namespace sortcell;
  using namespace sortcell::conformance;
  auto lib = open_library(Traits::library());
  TestEnvironment env;
  const std::filesystem::path dir = env.root() / "speech";
  std::filesystem::create_directories(dir);
  auto speech = configured<SpeechIO>(*lib, env, Traits::finite_params(dir), dir);

  SUBCASE("listen gives utterances, then Closed once the input has ended, and stays closed") {
    bool closed = false;
    for (int turn = 0; turn < 50 && !closed; ++turn) {
      auto u = speech->listen();
      REQUIRE_MESSAGE(u.ok(), (u.ok() ? "" : u.message()));
      CHECK(u->confidence >= 0.0);
      CHECK(u->confidence <= 1.0);
      if (u->status == Utterance::Status::Heard) CHECK_FALSE(u->text.empty());
      closed = u->status == Utterance::Status::Closed;
    }
    REQUIRE_MESSAGE(closed, "the input never ended");
    auto again = speech->listen();
    REQUIRE(again.ok());
    CHECK(again->status == Utterance::Status::Closed);
  }

  SUBCASE("poll answers (Silence when nothing was said), and listen goes on after it") {
    auto polled = speech->poll();
    REQUIRE_MESSAGE(polled.ok(), (polled.ok() ? "" : polled.message()));
    if (polled->status == Utterance::Status::Heard) CHECK_FALSE(polled->text.empty());
    CHECK(speech->listen().ok());
  }

  SUBCASE("say returns, in English and in Chinese") {
    CHECK(speech->say("There are two red apples on the table.", "en").ok());
    CHECK(speech->say("桌子上有两个红苹果。", "zh").ok());
  }

  SUBCASE("set_vocabulary is accepted, also for objects the lexicon may not know") {
    Vocabulary v;
    v.scene_objects = {"apple", "banana", "no-such-thing"};
    v.scene_colours = {"red"};
    v.destinations = {"basket"};
    v.locations = {"left", "right"};
    CHECK(speech->set_vocabulary(v).ok());
    CHECK(speech->set_vocabulary(Vocabulary{}).ok());
    auto u = speech->listen();
    CHECK(u.ok());
  }

  SUBCASE("calls after shutdown are refused with an error, not a crash") {
    speech->shutdown();
    CHECK_FALSE(speech->listen().ok());
    CHECK_FALSE(speech->say("hello", "en").ok());
  }
}

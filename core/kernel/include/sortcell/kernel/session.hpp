// The sorting session: the WUSTER dialogue as a state machine over the cell's
// plugins. Greet, listen, understand, match, guide or confirm, program,
// execute, re-perceive, match what is left against every rule, until the table
// is clear ("Sorting is completed.") or the user's input ends.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sortcell/kernel/cell.hpp"
#include "sortcell/result.hpp"
#include "sortcell/rule_matcher.hpp"

namespace sortcell::kernel {

struct SessionOptions {
  std::string language = "auto";  // auto: each user turn's own language; en | zh fixes it
  int max_turns = 200;            // guards against a speech source that never closes
  bool fresh = false;             // forget every rule of the rule base first
};

struct TranscriptLine {
  std::string speaker;  // robot | user
  std::string text;
};

struct FinalObject {
  std::string name, colour, size, final_place;  // final_place: left|right|back|front|table
};

struct SessionReport {
  std::vector<TranscriptLine> transcript;
  std::vector<FinalObject> objects;
  std::vector<std::string> rules_json;  // the parse JSON of each rule of the rule base
  int picks = 0;
  std::vector<Fault> faults;
  bool completed = false;  // the table was cleared
  std::string to_json() const;
};

// The session's states, in the order of one round (docs/session.md draws them).
enum class SessionState {
  Greet,
  Perceive,
  Listen,
  Understand,
  Match,
  Guide,
  Program,
  Execute,
  Done
};
const char* to_string(SessionState state);

// What `sortcell run` asks for before a session starts.
struct SessionSetup {
  std::filesystem::path config;
  std::optional<std::filesystem::path> state_dir;  // default: the config's
  std::filesystem::path script;  // user turns for the speech plugin; empty: the config's input
  std::filesystem::path world;   // resets the simulated world to this spec; empty: the config's
  bool fresh = false;  // reset the world to its spec (and, in SessionOptions, forget rules)
};

// Opens the cell of a session and brings its simulated world to the start:
// reset to the spec when one is given, on a fresh start, or when nothing was
// saved; otherwise the saved world stands, with an object held at a crash put
// back where it was picked (the world, like a real table, is the truth).
Result<std::unique_ptr<Cell>> open_session_cell(const SessionSetup& setup);

class Session {
 public:
  Session(Cell& cell, SessionOptions options);
  ~Session();

  // Runs the dialogue to its end. An error is an internal failure (a plugin
  // that cannot start); what the user got wrong is answered in the dialogue.
  Result<SessionReport> run();

  // Resets the simulated world to a spec (`--world`, or the config's on a fresh start).
  static Status reset_world(Cell& cell, const std::filesystem::path& spec);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sortcell::kernel

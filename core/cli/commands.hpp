// The sortcell subcommands. Each lives in its own cmd_<name>.cpp and adds one
// CLI11 subcommand to the root; its callback calls finish() with the exit code.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "sortcell/result.hpp"

namespace sortcell::cli {

inline constexpr int kExitDone = 0;
inline constexpr int kExitUserError = 1;
inline constexpr int kExitInternal = 2;

// Records the process exit code of the command that ran.
void finish(int code);
// Prints an error on stderr ("sortcell: error: ..." unless it already has a location) and returns 1.
int user_error(const std::string& message);
int user_error(const Error& error);
// The config a command uses when --config is not given.
std::string default_config_option();

void add_plugins_command(CLI::App& root);
void add_config_command(CLI::App& root);
void add_parse_command(CLI::App& root);
void add_eval_commands_command(CLI::App& root);
void add_model_command(CLI::App& root);
void add_program_command(CLI::App& root);
void add_run_command(CLI::App& root);
void add_synth_command(CLI::App& root);
void add_recognise_command(CLI::App& root);
void add_eval_command(CLI::App& root);
void add_listen_command(CLI::App& root);
void add_say_command(CLI::App& root);
void add_eval_speech_command(CLI::App& root);
void add_calibrate_command(CLI::App& root);
// Later issues add their commands here and in CMakeLists.txt (one file each):
// parse, recognise, synth, eval, program, listen, say, run, model, calibrate.

}  // namespace sortcell::cli

// sortcell: the command-line front of the kernel.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <exception>
#include <iostream>

#include "commands.hpp"

namespace sortcell::cli {
namespace {
int g_exit_code = kExitDone;
}
void finish(int code) { g_exit_code = code; }
}  // namespace sortcell::cli

int main(int argc, char** argv) {
  using namespace sortcell::cli;
  // Logs go to stderr with the diagnostics: stdout carries only a command's output (JSON, maps).
  spdlog::set_default_logger(
      std::make_shared<spdlog::logger>("", std::make_shared<spdlog::sinks::stderr_color_sink_mt>()));
  CLI::App app{"sortcell: tell a robot cell how to sort what lies in front of it"};
  app.require_subcommand(1);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.parse_complete_callback([&] { spdlog::set_level(spdlog::level::from_str(log_level)); });

  add_plugins_command(app);
  add_config_command(app);
  add_parse_command(app);
  add_eval_commands_command(app);
  add_model_command(app);
  add_program_command(app);
  add_run_command(app);
  add_synth_command(app);
  add_recognise_command(app);
  add_eval_command(app);
  add_listen_command(app);
  add_say_command(app);
  add_eval_speech_command(app);
  add_calibrate_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitDone : kExitUserError;
  } catch (const std::exception& e) {
    std::cerr << "sortcell: internal error: " << e.what() << '\n';
    return kExitInternal;
  }
  return g_exit_code;
}

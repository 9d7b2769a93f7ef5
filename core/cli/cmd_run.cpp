// sortcell run: the whole sorting session (the WUSTER dialogue).
#include <csignal>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "sortcell/kernel/session.hpp"
#include "sortcell/rule_matcher.hpp"
#include "sortcell/scene/atomic_file.hpp"

namespace sortcell::cli {
namespace {

std::atomic<bool>* g_stop = nullptr;
extern "C" void on_interrupt(int) {
  if (g_stop) g_stop->store(true);  // the executor quick-stops the bus at the next row
}

struct RunOptions {
  std::string config = default_config_option();
  std::string script, world, report, lang = "auto", state;
  bool fresh = false;
};

int run(const RunOptions& o) {
  kernel::SessionSetup setup{o.config, std::nullopt, o.script, o.world, o.fresh};
  if (!o.state.empty()) setup.state_dir = o.state;
  auto cell = kernel::open_session_cell(setup);
  if (!cell) return user_error(cell.error());
  // The rule base is read when its plugin starts: one it refuses (written by a newer
  // sortcell, say) is the user's to settle, not an internal error of the session.
  if (auto matcher = (*cell)->get<RuleMatcher>("rule_matcher"); !matcher)
    return user_error(matcher.error());
  g_stop = &(*cell)->stop_flag();
  std::signal(SIGINT, on_interrupt);

  kernel::SessionOptions session_options;
  session_options.language = o.lang;
  session_options.fresh = o.fresh;
  kernel::Session session(**cell, session_options);
  auto report = session.run();
  g_stop = nullptr;
  if (!report) {
    std::cerr << "sortcell: error: " << report.message() << "\n";
    return kExitInternal;
  }
  if (!o.report.empty()) {
    if (auto s = scene::write_file_atomic(o.report, report->to_json() + "\n"); !s)
      return user_error(s.error());
  }
  return kExitDone;
}

}  // namespace

void add_run_command(CLI::App& root) {
  auto* cmd =
      root.add_subcommand("run", "Run the sorting session: listen, match, guide, program, execute");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("--config", o->config, "Cell config")->check(CLI::ExistingFile);
  cmd->add_option("--script", o->script, "User turns, one a line (typed text, or 'wav: PATH')")
      ->check(CLI::ExistingFile);
  cmd->add_option("--world", o->world, "World spec: resets the simulated table to it")
      ->check(CLI::ExistingFile);
  cmd->add_option("--report", o->report, "Write the session report (JSON) here");
  cmd->add_option("--lang", o->lang, "auto, en or zh")->check(CLI::IsMember({"auto", "en", "zh"}));
  cmd->add_flag("--fresh", o->fresh, "Start from an empty rule base and the world spec");
  cmd->add_option("--state", o->state, "State folder (rule base, world); default from the config");
  cmd->callback([o] { finish(run(*o)); });
}

}  // namespace sortcell::cli

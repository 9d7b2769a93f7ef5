// sortcell program check|compile|run FILE.rl [--config CFG] [--dry-run]
// sortcell program emit [--config CFG] [--map MAP.xml] [--rule TEXT]... [--out FILE]
// The robot language: diagnostics, the execution matrix as a table, execution on
// the cell's joint bus, and the program the cell would write for rules on a map.
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "recognition_support.hpp"
#include "sortcell/joint_bus.hpp"
#include "sortcell/kernel/cell.hpp"
#include "sortcell/language_backend.hpp"
#include "sortcell/program/executor.hpp"
#include "sortcell/program/intention.hpp"
#include "sortcell/program/safety.hpp"
#include "sortcell/program/stop_signal.hpp"
#include "sortcell/recogniser.hpp"
#include "sortcell/rule_matcher.hpp"
#include "sortcell/scene/semantic_map_io.hpp"
#include "sortcell/scene_source.hpp"
#include "sortcell/understanding/understanding.hpp"

namespace sortcell::cli {
namespace {

constexpr const char* kPaperRule = "Place all red apples in the left basket.";
constexpr std::uintmax_t kMaxProgramBytes = 256u << 20;  // a program larger than this is refused

struct ProgramOptions {
  std::string mode;  // check | compile | run
  std::string config, file, map, out, state;
  std::vector<std::string> rules;
  bool dry_run = false;
};

Result<std::string> read_program(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return make_error(path + ": error: cannot read the program (" + ec.message() + ")");
  if (size > kMaxProgramBytes) {
    return make_error(path + ": error: the file has " + std::to_string(size) +
                      " bytes; programs of at most 256 MiB are read");
  }
  std::ifstream in(path, std::ios::binary);
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (!in) return make_error(path + ": error: cannot read the program");
  return text;
}

Result<std::unique_ptr<kernel::Cell>> open_cell(const std::string& config_path,
                                                kernel::CellOptions options = {}) {
  auto config = kernel::load_cell_config(config_path);
  if (!config) return config.error();
  return kernel::Cell::open(std::move(*config), std::move(options));
}

void print_matrix(const ExecutionMatrix& m) {
  std::printf("%5s  %-5s  %4s  %8s  %-44s  %s\n", "row", "check", "line", "time/s", "joints/deg",
              "statement");
  for (std::size_t i = 0; i < m.rows.size(); ++i) {
    const MatrixRow& r = m.rows[i];
    std::string joints;
    char buf[32];
    for (double q : r.joints) {
      std::snprintf(buf, sizeof buf, "%s%.2f", joints.empty() ? "" : " ", q * 180.0 / M_PI);
      joints += buf;
    }
    if (r.check_code == kCheckHand) joints = r.value > 0.5 ? "close" : "open";
    const char* name = program::check_code_name(r.check_code);
    std::printf("%5zu  %d %-3.3s  %4d  %8.3f  %-44s  %s\n", i + 1, r.check_code, name ? name : "?",
                r.source_line, r.duration, joints.c_str(), r.note.c_str());
  }
}

int run_file(const ProgramOptions& o) {
  auto source = read_program(o.file);
  if (!source) return user_error(source.error());
  kernel::CellOptions cell_options;
  auto config = kernel::load_cell_config(o.config);
  if (!config) return user_error(config.error());
  // Simulated joints and drives (socketcan over a socketpair) and the dry run take
  // simulated time; real drives take real time.
  const auto bus_choice = config->plugins.find("joint_bus");
  const bool real_drives = [&] {
    if (bus_choice == config->plugins.end()) return false;
    const kernel::PluginChoice& bus = bus_choice->second;
    if (bus.plugin == "simulator") return false;
    const YAML::Node transport =
        bus.params && bus.params.IsMap() ? bus.params["transport"] : YAML::Node();
    return !(bus.plugin == "socketcan" && transport && transport.IsScalar() &&
             transport.Scalar() == "socketpair");
  }();
  cell_options.simulated_clock = o.dry_run || !real_drives;
  if (!o.state.empty()) cell_options.state_dir = o.state;
  auto cell = kernel::Cell::open(std::move(*config), cell_options);
  if (!cell) return user_error(cell.error());
  auto language = (*cell)->get<LanguageBackend>("language");
  if (!language) return user_error(language.error());
  auto matrix = (*language)->compile(*source, o.file);
  if (!matrix) return user_error(matrix.error());
  // Safe motion: what the cell's limits refuse is an error of the program, at its line.
  auto limits = program::read_cell_limits((*cell)->config().root, (*cell)->config().file.string());
  if (!limits) return user_error(limits.error());
  if (Kinematics* arm = (*cell)->kinematics()) {
    std::string refused;
    for (const auto& v : program::check_motion(*matrix, *arm, (*cell)->geometry(), *limits)) {
      const Diagnostic d{o.file, matrix->rows[v.row].source_line, 1,
                         "motion refused: " + v.message};
      if (!refused.empty()) refused += '\n';
      refused += d.format();
    }
    if (!refused.empty()) return user_error(make_error(refused));
  }

  if (o.mode == "check") {
    std::cout << o.file << ": ok (" << matrix->rows.size() << " rows)\n";
    return kExitDone;
  }
  if (o.mode == "compile") {
    print_matrix(*matrix);
    return kExitDone;
  }

  // run
  std::shared_ptr<JointBus> bus;
  if (o.dry_run) {
    Kinematics* arm = (*cell)->kinematics();
    bus = program::make_dry_run_bus(arm ? arm->joints().size() : 6);
    Context ctx;
    ctx.instance_name = "dry_run";
    ctx.logger = std::make_shared<spdlog::logger>(
        "dry_run", std::make_shared<spdlog::sinks::stdout_sink_mt>());
    ctx.logger->set_level(spdlog::level::info);
    ctx.logger->set_pattern("%v");
    ctx.clock = &(*cell)->clock();
    ctx.cell = &(*cell)->geometry();
    ctx.kinematics = arm;
    if (auto s = bus->configure(ctx, Params()); !s) return user_error(s.error());
  } else {
    auto configured = (*cell)->get<JointBus>("joint_bus");
    if (!configured) return user_error(configured.error());
    bus = *configured;
  }
  program::Executor::Options exec;
  const bool interactive = isatty(STDIN_FILENO) != 0;
  exec.on_pause = [interactive](const MatrixRow& row) -> Status {
    if (!interactive) {
      std::cerr << "PAUSE at line " << row.source_line
                << ": no operator at a terminal, continuing\n";
      return {};
    }
    std::cerr << "PAUSE at line " << row.source_line << ": press Enter to continue, q to stop: ";
    std::string answer;
    if (!std::getline(std::cin, answer) || answer == "q")
      return make_error("stopped by the operator");
    return {};
  };
  exec.arm = (*cell)->kinematics();
  exec.cell = &(*cell)->geometry();
  exec.limits = *limits;
  program::Executor executor(exec);
  const double start = (*cell)->clock().now();
  Status status;
  {
    program::StopOnSignal on_signal((*cell)->stop_flag());  // Ctrl-C stops the arm, not the process
    status = executor.run(*matrix, *bus, (*cell)->clock(), &(*cell)->stop_flag());
  }
  if (!status) {
    std::cerr << o.file << ": error: " << status.message() << '\n';
    return kExitUserError;
  }
  std::printf("%s: ran %zu rows in %.2f s%s\n", o.file.c_str(), executor.rows_done(),
              (*cell)->clock().now() - start,
              (*cell)->clock().simulated() ? " (simulated time)" : "");
  return kExitDone;
}

// The map the cell sees now: one frame of its scene source, recognised, plus its containers.
Result<SemanticMap> perceive(kernel::Cell& cell) {
  auto source = cell.get<SceneSource>("scene_source");
  if (!source) return source.error();
  auto recogniser = cell.get<Recogniser>("recogniser");
  if (!recogniser) return recogniser.error();
  auto frame = (*source)->grab();
  if (!frame) return frame.error();
  auto result = (*recogniser)->recognise(*frame);
  if (!result) return result.error();
  SemanticMap map;
  map.stamp = frame->stamp;
  map.objects = result->objects;
  auto containers = cell_containers(cell);
  if (!containers) return containers.error();
  add_containers(map, *containers);
  return map;
}

int emit(const ProgramOptions& o) {
  // A throw-away state folder: emitting never changes the cell's rule base or world.
  std::error_code ec;
  const auto state =
      std::filesystem::temp_directory_path() / ("sortcell-emit-" + std::to_string(::getpid()));
  kernel::CellOptions cell_options;
  cell_options.state_dir = state;
  struct Cleanup {
    std::filesystem::path dir;
    ~Cleanup() {
      std::error_code e;
      std::filesystem::remove_all(dir, e);
    }
  } cleanup{state};
  auto cell = open_cell(o.config, cell_options);
  if (!cell) return user_error(cell.error());

  Result<SemanticMap> map = o.map.empty() ? perceive(**cell) : scene::read_semantic_map(o.map);
  if (!map) return user_error(map.error());

  auto nlu = understanding::Understanding::load(understanding::default_lexicon_dir());
  if (!nlu) return user_error(nlu.error());
  auto matcher = (*cell)->get<RuleMatcher>("rule_matcher");
  if (!matcher) return user_error(matcher.error());
  const auto viewpoint = understanding::viewpoint_from_string((*cell)->geometry().viewpoint);
  const std::vector<std::string> rules =
      o.rules.empty() ? std::vector<std::string>{kPaperRule} : o.rules;
  MatchResult last;
  for (const auto& text : rules) {
    const Command command = nlu->understand(text, "auto", viewpoint);
    auto match = (*matcher)->submit(command, *map);
    if (!match) return user_error(match.error());
    if (match->state != MatchResult::State::Valid) {
      return user_error("the rule \"" + text + "\" gives no program (" + to_string(match->state) +
                        "): " + match->guidance);
    }
    last = std::move(*match);
  }

  Kinematics* arm = (*cell)->kinematics();
  if (!arm)
    return user_error("the cell " + (*cell)->config().file.string() + " has no arm (cell.arm)");
  const auto& config = (*cell)->config();
  auto options = program::read_cell_intention_options(config.root, config.file.string());
  if (!options) return user_error(options.error());
  auto limits = program::read_cell_limits(config.root, config.file.string());
  if (!limits) return user_error(limits.error());
  // As the session does: objects that cannot be sorted are left out, and said why.
  auto runnable =
      program::runnable(last.coverage, *map, (*cell)->geometry(), *arm, *options, *limits);
  std::string reasons;
  for (const auto& r : runnable.reasons) reasons += (reasons.empty() ? "" : "\n") + r;
  if (runnable.coverage.empty()) return user_error("nothing can be sorted: " + reasons);
  if (!reasons.empty()) std::cerr << "sortcell: warning: left out: " << reasons << '\n';
  auto intention =
      program::interpret(runnable.coverage, *map, (*cell)->geometry(), *arm, *options, *limits);
  if (!intention) return user_error(intention.error());
  auto language = (*cell)->get<LanguageBackend>("language");
  if (!language) return user_error(language.error());
  auto source = (*language)->emit(*intention);
  if (!source) return user_error(source.error());

  if (o.out.empty()) {
    std::cout << *source;
    return kExitDone;
  }
  // Written beside the target and renamed, so a failed write never leaves half a file.
  const std::filesystem::path tmp = o.out + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << *source;
    if (!out) return user_error(o.out + ": error: cannot write the program");
  }
  std::filesystem::rename(tmp, o.out, ec);
  if (ec) return user_error(o.out + ": error: cannot write the program (" + ec.message() + ")");
  return kExitDone;
}

}  // namespace

void add_program_command(CLI::App& root) {
  auto* program = root.add_subcommand("program", "The robot language: check, compile, run, emit");
  program->require_subcommand(1);
  for (const char* mode : {"check", "compile", "run"}) {
    auto o = std::make_shared<ProgramOptions>();
    o->mode = mode;
    o->config = default_config_option();
    const std::string what = o->mode == "check"     ? "Check a program; print every error"
                             : o->mode == "compile" ? "Print a program's execution matrix"
                                                    : "Run a program on the cell's joint bus";
    auto* cmd = program->add_subcommand(mode, what);
    cmd->add_option("FILE", o->file, "Program (.rl)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--config", o->config, "Cell config")->check(CLI::ExistingFile);
    cmd->add_option("--state", o->state,
                    "State folder (the simulated world) instead of the config's");
    if (o->mode == "run")
      cmd->add_flag("--dry-run", o->dry_run, "Everything up to the bus, which only logs");
    cmd->callback([o] { finish(run_file(*o)); });
  }
  auto o = std::make_shared<ProgramOptions>();
  o->config = default_config_option();
  auto* cmd =
      program->add_subcommand("emit", "Write the program the cell would run for rules on a map");
  cmd->add_option("--config", o->config, "Cell config")->check(CLI::ExistingFile);
  cmd->add_option("--map", o->map, "Semantic map (default: a recognition of the config's scene)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--rule", o->rules,
                  std::string("A rule (repeatable; default: \"") + kPaperRule + "\")");
  cmd->add_option("--out", o->out, "Write the program here instead of stdout");
  cmd->callback([o] { finish(emit(*o)); });
}

}  // namespace sortcell::cli

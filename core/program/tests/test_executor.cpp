#include <doctest/doctest.h>
#include <spdlog/sinks/null_sink.h>

#include <filesystem>

#include "sortcell/kinematics/arm.hpp"
#include "sortcell/plugin_library.hpp"
#include "sortcell/program/executor.hpp"

using namespace sortcell;
using program::Executor;

namespace {

struct Rig {
  SimulatedClock clock;
  std::unique_ptr<Kinematics> arm;
  CellGeometry cell;
  Context context;
  std::shared_ptr<PluginLibrary> library;
  std::shared_ptr<JointBus> bus;

  // The simulator JointBus when it is built, else the dry-run bus.
  explicit Rig(bool want_simulator = true) {
    auto loaded = kinematics::load_arm(SORTCELL_ARM_URDF);
    REQUIRE(loaded.ok());
    arm = std::move(*loaded);
    context.instance_name = "joint_bus";
    context.logger = std::make_shared<spdlog::logger>(
        "joint_bus", std::make_shared<spdlog::sinks::null_sink_mt>());
    context.clock = &clock;
    context.cell = &cell;
    context.kinematics = arm.get();
    if (want_simulator && std::filesystem::exists(SORTCELL_SIMULATOR_PLUGIN)) {
      auto lib = PluginLibrary::open(SORTCELL_SIMULATOR_PLUGIN);
      REQUIRE_MESSAGE(lib.ok(), (lib.ok() ? "" : lib.message()));
      library = *lib;
      auto created = library->create<JointBus>();
      REQUIRE(created.ok());
      bus = *created;
      auto params =
          validate_params(YAML::Load("{}"), library->info().parameters, "t", "simulator", {});
      REQUIRE(params.ok());
      REQUIRE(bus->configure(context, params.params).ok());
    } else {
      bus = program::make_dry_run_bus(6);
      REQUIRE(bus->configure(context, Params()).ok());
    }
  }
};

MatrixRow move_row(std::vector<double> q, double duration, int line) {
  MatrixRow r;
  r.check_code = kCheckMove, r.joints = std::move(q), r.duration = duration, r.source_line = line;
  return r;
}

ExecutionMatrix program_matrix(const Kinematics& arm) {
  auto home = arm.inverse(kinematics::tool_down({0.3, 0, 0.6}), {0, 0.3, 1.6, 0, 1.2, 0});
  REQUIRE(home.ok());
  auto above = arm.inverse(kinematics::tool_down({0.5, 0.1, 0.2}), *home);
  REQUIRE(above.ok());
  ExecutionMatrix m;
  MatrixRow init;
  init.check_code = kCheckInit, init.joints = *home, init.source_line = 1;
  m.rows.push_back(init);
  m.rows.push_back({kCheckBegin, {}, 0, 0, 2, "BEGIN"});
  for (int k = 1; k <= 10; ++k) {
    std::vector<double> q(6);
    for (int i = 0; i < 6; ++i) q[i] = (*home)[i] + k / 10.0 * ((*above)[i] - (*home)[i]);
    m.rows.push_back(move_row(q, 0.2, 3));
  }
  m.rows.push_back({kCheckHand, {}, 0.5, 1, 4, "HAND ON"});
  m.rows.push_back({kCheckTimer, {}, 1.25, 0, 5, "TIMER 1.25"});
  m.rows.push_back({kCheckPause, {}, 0, 0, 6, "PAUSE"});
  m.rows.push_back({kCheckEnd, {}, 0, 0, 7, "END"});
  return m;
}

}  // namespace

TEST_CASE("check code names; undefined codes stop before anything runs") {
  CHECK(std::string(program::check_code_name(kCheckMove)) == "MOVE");
  CHECK(program::check_code_name(99) == nullptr);
  Rig rig;
  ExecutionMatrix m = program_matrix(*rig.arm);
  m.rows[5].check_code = 42;
  Executor executor;
  const double before = rig.clock.now();
  auto status = executor.run(m, *rig.bus, rig.clock);
  REQUIRE_FALSE(status.ok());
  CHECK(status.message() == "row 6 (line 3): undefined check code 42; nothing was run");
  CHECK(executor.rows_done() == 0);
  CHECK(rig.clock.now() == before);

  m = program_matrix(*rig.arm);
  m.rows[4].joints.pop_back();
  CHECK(executor.run(m, *rig.bus, rig.clock).message().find("5 joint values for an arm of 6") !=
        std::string::npos);
  m = program_matrix(*rig.arm);
  m.rows[4].duration = std::nan("");
  CHECK_FALSE(executor.run(m, *rig.bus, rig.clock).ok());
}

TEST_CASE("a matrix runs row by row on the bus and on the clock") {
  for (bool simulator : {true, false}) {
    Rig rig(simulator);
    const ExecutionMatrix m = program_matrix(*rig.arm);
    int pauses = 0;
    Executor::Options options;
    options.on_pause = [&](const MatrixRow&) {
      ++pauses;
      return Status();
    };
    options.timer_slice = 0.05;
    Executor executor(options);
    std::vector<int> codes;
    auto status = executor.run(m, *rig.bus, rig.clock, nullptr,
                               [&](const MatrixRow& r) { codes.push_back(r.check_code); });
    REQUIRE_MESSAGE(status.ok(), (status.ok() ? "" : status.message()));
    CHECK(executor.rows_done() == m.rows.size());
    CHECK(codes.size() == m.rows.size());
    CHECK(pauses == 1);
    auto state = rig.bus->state();
    REQUIRE(state.ok());
    for (int i = 0; i < 6; ++i)
      CHECK(state->positions[i] == doctest::Approx(m.rows[11].joints[i]).epsilon(1e-3));
    CHECK(state->gripper_closed);
    CHECK(rig.clock.now() >= 10 * 0.2 + 1.25 - 1e-9);  // the moves and the timer took their time
  }
}

TEST_CASE("the stop flag halts the program between rows and names the row") {
  Rig rig;
  const ExecutionMatrix m = program_matrix(*rig.arm);
  std::atomic<bool> stop{false};
  Executor executor;
  auto status = executor.run(m, *rig.bus, rig.clock, &stop, [&](const MatrixRow&) {
    if (executor.rows_done() == 4) stop = true;
  });
  REQUIRE_FALSE(status.ok());
  CHECK(status.message() == "stopped on request before row 5 (line 3); the arm is halted");
  CHECK(executor.rows_done() == 4);
}

TEST_CASE("a bus fault stops the program with the row and the fault") {
  Rig rig;
  if (!rig.library) {
    MESSAGE("simulator plugin not built: skipped");
    return;
  }
  // A second simulator, told to fail joint_2 at its third motion command.
  auto created = rig.library->create<JointBus>();
  REQUIRE(created.ok());
  auto params =
      validate_params(YAML::Load("{faults: [{kind: error, joint: joint_2, at_command: 3}]}"),
                      rig.library->info().parameters, "t", "simulator", {});
  REQUIRE_MESSAGE(params.ok(), (params.ok() ? "" : params.problems.front().format()));
  REQUIRE((*created)->configure(rig.context, params.params).ok());
  Executor executor;
  auto status = executor.run(program_matrix(*rig.arm), **created, rig.clock);
  REQUIRE_FALSE(status.ok());
  MESSAGE(status.message());
  CHECK(status.message().rfind("row ", 0) == 0);
  CHECK(status.message().find("joint_2") != std::string::npos);
  CHECK(executor.rows_done() < 12);
}

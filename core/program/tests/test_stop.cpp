// Stop requests on simulated time: the stop flag (the stop intent), SIGINT and
// a bus fault each halt the arm within one control period of the simulator,
// and after reset() a new round runs to its end. Blended rows do not stop.
#include <doctest/doctest.h>
#include <spdlog/sinks/null_sink.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <functional>
#include <utility>

#include "sortcell/kinematics/arm.hpp"
#include "sortcell/plugin_library.hpp"
#include "sortcell/program/executor.hpp"
#include "sortcell/program/stop_signal.hpp"

using namespace sortcell;
using program::Executor;

namespace {

constexpr double kControlPeriod = 0.01;  // the simulator's `step`

// Simulated time that runs `hook` once, when it first reaches `at`.
class HookClock final : public Clock {
 public:
  double now() const override { return now_; }
  void sleep_for(double seconds) override {
    now_ += std::max(0.0, seconds);
    if (hook && now_ >= at) std::exchange(hook, nullptr)();
  }
  bool simulated() const override { return true; }
  double at = 0.0;
  std::function<void()> hook;

 private:
  double now_ = 0.0;
};

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

struct Rig {
  HookClock clock;
  std::atomic<bool> stop{false};
  std::unique_ptr<Kinematics> arm;
  CellGeometry cell;
  Context context;
  std::shared_ptr<PluginLibrary> library;
  std::shared_ptr<JointBus> bus;

  explicit Rig(const std::string& params = "{}") {
    auto loaded = kinematics::load_arm(SORTCELL_ARM_URDF);
    REQUIRE(loaded.ok());
    arm = std::move(*loaded);
    context.instance_name = "joint_bus";
    context.logger = std::make_shared<spdlog::logger>(
        "joint_bus", std::make_shared<spdlog::sinks::null_sink_mt>());
    context.clock = &clock;
    context.cell = &cell;
    context.kinematics = arm.get();
    context.stop_requested = &stop;
    if (!std::filesystem::exists(SORTCELL_SIMULATOR_PLUGIN)) return;
    auto lib = PluginLibrary::open(SORTCELL_SIMULATOR_PLUGIN);
    REQUIRE_MESSAGE(lib.ok(), (lib.ok() ? "" : lib.message()));
    library = *lib;
    auto created = library->create<JointBus>();
    REQUIRE(created.ok());
    bus = *created;
    auto checked =
        validate_params(YAML::Load(params), library->info().parameters, "t", "simulator", {});
    REQUIRE(checked.ok());
    REQUIRE(bus->configure(context, checked.params).ok());
  }

  // INIT at home, then one 40-row motion (line 2) to a point above the table, HAND ON.
  ExecutionMatrix round() const {
    auto home = arm->inverse(kinematics::tool_down({0.3, 0, 0.6}), {0, 0.35, 1.57, 0, 1.22, 0});
    REQUIRE(home.ok());
    auto far = arm->inverse(kinematics::tool_down({0.6, 0.2, 0.3}), *home);
    REQUIRE(far.ok());
    ExecutionMatrix m;
    MatrixRow init;
    init.check_code = kCheckInit, init.joints = *home, init.source_line = 1;
    m.rows.push_back(init);
    for (int k = 1; k <= 40; ++k) {
      MatrixRow r;
      r.check_code = kCheckMove, r.duration = 0.1, r.source_line = 2, r.note = "MOVEP";
      const double s = 0.5 - 0.5 * std::cos(M_PI * k / 40.0);  // smooth start and end
      for (int i = 0; i < 6; ++i) r.joints.push_back((*home)[i] + s * ((*far)[i] - (*home)[i]));
      m.rows.push_back(r);
    }
    m.rows.push_back({kCheckHand, {}, 0.5, 1, 3, "HAND ON"});
    return m;
  }

  // An on_row callback that arms the clock's hook `delay` s after INIT has run.
  std::function<void(const MatrixRow&)> after_init(double delay, std::function<void()> hook) {
    return [this, delay, hook](const MatrixRow& row) {
      if (row.check_code != kCheckInit) return;
      clock.at = clock.now() + delay;
      clock.hook = hook;
    };
  }

  std::vector<double> positions() {
    auto s = bus->state();
    REQUIRE(s.ok());
    return s->positions;
  }

  // After a stop: nothing moves while time passes; reset() and a whole new round work.
  void halted_then_new_round(const ExecutionMatrix& m) {
    const auto held = positions();
    clock.sleep_for(2.0);
    CHECK(positions() == held);
    auto state = bus->state();
    CHECK_FALSE(state->moving);
    stop = false;
    REQUIRE(bus->reset().ok());
    Executor again;
    auto status = again.run(m, *bus, clock, &stop);
    REQUIRE_MESSAGE(status.ok(), (status.ok() ? "" : status.message()));
    CHECK(again.rows_done() == m.rows.size());
    const auto end = positions();
    for (int i = 0; i < 6; ++i) CHECK(end[i] == doctest::Approx(m.rows[40].joints[i]));
  }
};

}  // namespace

TEST_CASE("the stop flag (the stop intent) halts a motion within one control period") {
  Rig rig;
  if (!rig.bus) {
    MESSAGE("simulator plugin not built: skipped");
    return;
  }
  const ExecutionMatrix m = rig.round();
  Executor executor;
  auto status = executor.run(m, *rig.bus, rig.clock, &rig.stop,
                             rig.after_init(2.0037, [&] { rig.stop = true; }));  // inside a row
  const double requested = rig.clock.at;
  REQUIRE_FALSE(status.ok());
  CHECK(contains(status.message(), "stopped on request during row "));
  CHECK(contains(status.message(), "(line 2, MOVEP); the arm is halted"));
  CHECK(rig.clock.now() >= requested);
  CHECK(rig.clock.now() <= requested + kControlPeriod + 1e-9);
  CHECK(executor.rows_done() < 40);
  rig.halted_then_new_round(m);
}

TEST_CASE("SIGINT halts a motion within one control period") {
  Rig rig;
  if (!rig.bus) {
    MESSAGE("simulator plugin not built: skipped");
    return;
  }
  const ExecutionMatrix m = rig.round();
  program::StopOnSignal on_signal(rig.stop);
  Executor executor;
  auto status = executor.run(m, *rig.bus, rig.clock, &rig.stop,
                             rig.after_init(1.5061, [] { std::raise(SIGINT); }));
  const double requested = rig.clock.at;
  REQUIRE_FALSE(status.ok());
  CHECK(rig.stop.load());
  CHECK(contains(status.message(), "stopped on request during row "));
  CHECK(rig.clock.now() <= requested + kControlPeriod + 1e-9);
  rig.halted_then_new_round(m);
}

TEST_CASE("a bus fault halts the motion at once; reset and a new round work") {
  // The 10th motion command (INIT's is the first) fails halfway through its 0.1 s.
  Rig rig("{faults: [{kind: error, joint: joint_2, at_command: 10, code: 0x2310}]}");
  if (!rig.bus) {
    MESSAGE("simulator plugin not built: skipped");
    return;
  }
  const ExecutionMatrix m = rig.round();
  Executor executor;
  double row_started = 0;
  auto status = executor.run(m, *rig.bus, rig.clock, &rig.stop,
                             [&](const MatrixRow&) { row_started = rig.clock.now(); });
  REQUIRE_FALSE(status.ok());
  CHECK(contains(status.message(),
                 "row 10 (line 2, MOVEP): simulator: joint 'joint_2': the joint "
                 "reported an error (EMCY 0x2310)"));
  CHECK(executor.rows_done() == 9);
  CHECK(rig.clock.now() == doctest::Approx(row_started + 0.05));
  CHECK_FALSE(rig.bus->move(m.rows[1].joints, 0.0).ok());  // refused until reset
  rig.halted_then_new_round(m);
}

TEST_CASE("the rows of one motion blend: no stop between them, timing from the rows") {
  Rig rig;
  if (!rig.bus) {
    MESSAGE("simulator plugin not built: skipped");
    return;
  }
  const ExecutionMatrix m = rig.round();
  Executor executor;
  double started = -1;
  int moving_between_rows = 0;
  auto status = executor.run(m, *rig.bus, rig.clock, &rig.stop, [&](const MatrixRow& row) {
    if (row.check_code == kCheckInit) started = rig.clock.now();
    if (row.check_code != kCheckMove) return;
    auto s = rig.bus->state();
    for (double v : s->velocities)
      if (std::abs(v) > 1e-6) return void(++moving_between_rows);
  });
  REQUIRE_MESSAGE(status.ok(), (status.ok() ? "" : status.message()));
  CHECK(moving_between_rows == 39);  // every row but the last passes on, still moving
  // 40 rows of 0.1 s and the gripper's 0.5 s, as the matrix says: no stop-and-go.
  CHECK(rig.clock.now() - started == doctest::Approx(4.0 + 0.5).epsilon(1e-9));
}

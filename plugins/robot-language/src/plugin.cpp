// LanguageBackend `robot-language`: the paper's robot language set.
#include <cmath>

#include "compiler.hpp"
#include "emitter.hpp"
#include "sortcell/language_backend.hpp"

namespace sortcell {
namespace {

class RobotLanguage final : public LanguageBackend {
 public:
  static ParamSpecs parameters() {
    return {
        param_double("row_time", 0.1, 0.005, 1.0, "seconds between the rows of a motion"),
        param_double("joint_speed", 50.0, 1.0, 100.0,
                     "MOVEP/MOVEJ speed without V: percent of each joint's velocity limit"),
        param_double("linear_speed", 0.2, 0.005, 2.0, "MOVEL speed without V (m/s)"),
        param_double("linear_acceleration", 0.5, 0.01, 10.0, "MOVEL acceleration (m/s^2)"),
        param_double("angular_speed", 1.0, 0.01, 10.0, "MOVEL tool rotation speed (rad/s)"),
        param_double("angular_acceleration", 2.0, 0.01, 50.0,
                     "MOVEL tool rotation acceleration (rad/s^2)"),
        param_double("line_step", 0.01, 0.0005, 0.2, "MOVEL: most metres between two rows"),
        param_double("hand_time", 0.5, 0.0, 10.0, "seconds a HAND row takes"),
        param_int("max_rows", 200000, 10, 10000000, "largest execution matrix compiled"),
        param_doubles("home_seed", {0.0, 20.0, 90.0, 0.0, 70.0, 0.0},
                      "joint positions (degrees) near the home pose: picks its IK branch"),
    };
  }

 protected:
  Status on_configure(const Context& ctx, const Params& p) override {
    options_.row_time = p.get_double("row_time");
    options_.joint_speed = p.get_double("joint_speed");
    options_.linear_speed = p.get_double("linear_speed");
    options_.linear_acceleration = p.get_double("linear_acceleration");
    options_.angular_speed = p.get_double("angular_speed");
    options_.angular_acceleration = p.get_double("angular_acceleration");
    options_.line_step = p.get_double("line_step");
    options_.hand_time = p.get_double("hand_time");
    options_.max_rows = static_cast<std::size_t>(p.get_int("max_rows"));
    options_.home_seed.clear();
    for (double deg : p.get_doubles("home_seed")) {
      if (!std::isfinite(deg)) return make_error("home_seed holds a value that is not a number");
      options_.home_seed.push_back(deg * M_PI / 180.0);
    }
    if (ctx.cell) options_.home = ctx.cell->home;
    if (!ctx.kinematics) log().info("no arm in this cell: programs with motion will not compile");
    return {};
  }

  Result<std::string> do_emit(const Intention& intention) override {
    for (const auto& t : intention.tasks) {
      for (const auto* p : {&t.approach, &t.grasp, &t.place_above, &t.place}) {
        if (!p->allFinite()) {
          return make_error("the intention for the " + t.label +
                            " holds a point that is not a number");
        }
      }
    }
    return robot_language::emit_program(intention);
  }

  Result<ExecutionMatrix> do_compile(const std::string& source, const std::string& file) override {
    auto matrix = robot_language::compile_source(source, file, context().kinematics, options_);
    if (matrix) log().debug("{}: {} rows", file, matrix->rows.size());
    return matrix;
  }

 private:
  robot_language::CompileOptions options_;
};

}  // namespace
}  // namespace sortcell

SORTCELL_PLUGIN(sortcell::RobotLanguage, sortcell::LanguageBackend, "robot-language", "1.0.0",
                "the paper's robot language: emit, lex, parse and compile to an execution matrix");

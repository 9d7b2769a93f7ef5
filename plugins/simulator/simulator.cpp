// JointBus `simulator`: a kinematic simulation of the arm's joints with
// velocity and acceleration limits (synchronised trapezoidal profiles), a
// gripper that grasps and drops objects of the simulated World, fault
// injection, and an emergency stop. The rows of one motion blend: pass() goes
// through a target at constant speed without stopping. Time is the kernel
// clock's, advanced in control periods (`step`), so a stop is seen within one.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "sortcell/bus/blended_motion.hpp"
#include "sortcell/bus/emergency.hpp"
#include "sortcell/canopen/fault_injection.hpp"
#include "sortcell/joint_bus.hpp"

namespace sortcell::plugins {
namespace {

using canopen::InjectedFault;

std::string fixed(double v, int digits = 3) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// One joint's trapezoidal profile stretched to the move's total time, or
// (linear) constant speed through the target, for a blended row.
struct Profile {
  double from = 0, distance = 0, sign = 1, accel = 1, cruise = 0, total = 0;
  bool linear = false;

  // Shortest time for `d` with limits v, a.
  static double min_time(double d, double v, double a) {
    if (d <= 0) return 0;
    return d <= v * v / a ? 2 * std::sqrt(d / a) : d / v + v / a;
  }
  Profile(double q0, double q1, double a, double total_time)
      : from(q0), accel(a), total(total_time) {
    distance = std::abs(q1 - q0);
    sign = q1 >= q0 ? 1 : -1;
    if (distance <= 0 || total <= 0) return;
    const double disc = std::max(0.0, a * a * total * total - 4 * a * distance);
    cruise = (a * total - std::sqrt(disc)) / 2;
  }
  double at(double t) const {
    if (distance <= 0 || total <= 0 || t >= total) return from + sign * distance;
    if (t <= 0) return from;
    if (linear) return from + sign * distance * t / total;
    const double ta = cruise / accel;
    double s;
    if (t < ta) {
      s = 0.5 * accel * t * t;
    } else if (t < total - ta) {
      s = 0.5 * accel * ta * ta + cruise * (t - ta);
    } else {
      s = distance - 0.5 * accel * (total - t) * (total - t);
    }
    return from + sign * std::clamp(s, 0.0, distance);
  }
};

class Simulator final : public JointBus, public bus::EmergencyStop, public bus::BlendedMotion {
 public:
  static ParamSpecs parameters() {
    return {
        param_node("joints",
                   "joints when the cell has no arm model: [{name, lower, upper, velocity, "
                   "acceleration}] (rad, rad/s, rad/s^2)"),
        param_doubles("initial", {},
                      "initial joint positions (default: 0 clamped into the limits)"),
        param_bool("realtime", false,
                   "on the real clock, wait in steps as a real arm would; false: motion takes "
                   "no wall time (on the simulated clock motion always advances in steps)"),
        param_double("step", 0.01, 0.001, 0.1,
                     "control period: motion advances in steps of this, and a stop request is "
                     "seen within one (s)"),
        param_double("speed_scale", 1.0, 0.01, 1.0,
                     "fraction of the velocity and acceleration limits that moves use"),
        param_double(
            "grasp_radius", 0.04, 0.001, 0.3,
            "closing the gripper grasps an object within this distance of the tool point (m)"),
        param_double("gripper_time", 0.5, 0.0, 10.0, "time to open or close the gripper (s)"),
        param_double("response_timeout", 0.1, 0.001, 10.0,
                     "a joint that has not answered for this long is reported lost (s)"),
        param_double("following_window", 0.02, 0.0001, 1.0,
                     "largest allowed lag of a joint behind its command (rad)"),
        param_node("faults",
                   "injected faults: [{kind: silent|error|lost_command|following_error|"
                   "emergency_stop|bus_error, joint, at_time | at_command, code}]"),
    };
  }

  void emergency_stop(const std::string& reason) override {
    {
      std::lock_guard lock(mutex_);
      estop_reason_ = reason.empty() ? "emergency stop" : "emergency stop: " + reason;
    }
    estop_.store(true);
  }

  Status pass(const std::vector<double>& target, double duration) override {
    return guarded("pass", [&] { return motion(target, duration, true); });
  }

 protected:
  Status on_configure(const Context& ctx, const Params& p) override {
    if (ctx.kinematics) {
      limits_ = ctx.kinematics->joints();
      if (p.has("joints") && p.get_node("joints").IsDefined() && !p.get_node("joints").IsNull())
        log().warn("the cell's arm model defines the joints; the 'joints' parameter is ignored");
    } else {
      auto parsed = parse_joints(p.get_node("joints"));
      if (!parsed) return parsed.error();
      limits_ = std::move(*parsed);
    }
    if (limits_.empty())
      return make_error(
          "simulator: no joints: the cell has no arm model and no 'joints' parameter");
    for (const auto& j : limits_) {
      if (!(j.upper >= j.lower) || !(j.velocity > 0) || !(j.acceleration > 0))
        return make_error("simulator: joint '" + j.name +
                          "' needs lower <= upper and positive velocity and acceleration limits");
    }
    const auto& initial = p.get_doubles("initial");
    if (!initial.empty() && initial.size() != limits_.size())
      return make_error("simulator: 'initial' has " + std::to_string(initial.size()) +
                        " values; the arm has " + std::to_string(limits_.size()) + " joints");
    positions_.resize(limits_.size());
    for (std::size_t i = 0; i < limits_.size(); ++i) {
      const double q = initial.empty() ? 0.0 : initial[i];
      if (!initial.empty() && (q < limits_[i].lower || q > limits_[i].upper))
        return make_error("simulator: initial position " + fixed(q) + " of joint '" +
                          limits_[i].name + "' is outside its limits");
      positions_[i] = std::clamp(q, limits_[i].lower, limits_[i].upper);
    }
    realtime_ = p.get_bool("realtime");
    step_ = p.get_double("step");
    speed_scale_ = p.get_double("speed_scale");
    grasp_radius_ = p.get_double("grasp_radius");
    gripper_time_ = p.get_double("gripper_time");
    response_timeout_ = p.get_double("response_timeout");
    following_window_ = p.get_double("following_window");
    auto faults =
        canopen::parse_injected_faults(p.get_node("faults"), "simulator parameter 'faults'");
    if (!faults) return faults.error();
    injected_ = std::move(*faults);
    for (const auto& f : injected_)
      if (!f.whole_bus() && joint_index(f.joint) < 0)
        return make_error("simulator parameter 'faults': no joint named '" + f.joint +
                          "'; the joints are " + joint_names());
    if (ctx.world && ctx.world->held()) {
      gripper_closed_ = holding_ = true;  // a restart with an object in the hand
    }
    if (!ctx.kinematics || !ctx.world)
      log().debug("grasping unavailable: the cell has no {}",
                  ctx.kinematics ? "simulated world" : "arm model");
    log().info(
        "simulating {} joints ({}){}", limits_.size(), joint_names(),
        injected_.empty() ? "" : ", with " + std::to_string(injected_.size()) + " injected faults");
    return {};
  }

  Status do_enable() override {
    std::lock_guard lock(mutex_);
    absorb_estop();
    if (!faults_.empty()) return make_error(fault_refusal("enable"));
    enabled_ = true;
    return {};
  }

  Status do_move(const std::vector<double>& target, double duration) override {
    return motion(target, duration, false);
  }

  // A rest-to-rest move on synchronised trapezoids, or (through) a blended row
  // at constant speed that leaves the joints moving into the next one.
  Status motion(const std::vector<double>& target, double duration, bool through) {
    std::unique_lock lock(mutex_);
    absorb_estop();
    if (!faults_.empty()) return make_error(fault_refusal("move"));
    if (!enabled_)
      return make_error("simulator: motion refused: the bus is not enabled (call enable())");
    if (target.size() != limits_.size())
      return make_error("simulator: a move needs " + std::to_string(limits_.size()) +
                        " joint values (" + joint_names() + "), got " +
                        std::to_string(target.size()));
    for (std::size_t i = 0; i < target.size(); ++i) {
      const auto& j = limits_[i];
      if (!std::isfinite(target[i]) || target[i] < j.lower - 1e-9 || target[i] > j.upper + 1e-9)
        return make_error("simulator: target " + fixed(target[i]) + " of joint '" + j.name +
                          "' is outside its limits [" + fixed(j.lower) + ", " + fixed(j.upper) +
                          "]");
    }
    if (!std::isfinite(duration) || duration < 0)
      return make_error("simulator: a move's duration must be >= 0 s");
    ++moves_;
    const std::vector<double> start = positions_;
    through = through && duration > 0;
    double total = duration;
    for (std::size_t i = 0; i < target.size(); ++i) {
      const double d = std::abs(target[i] - start[i]), v = limits_[i].velocity * speed_scale_;
      total = std::max(
          total, through ? d / v : Profile::min_time(d, v, limits_[i].acceleration * speed_scale_));
    }
    std::vector<Profile> profiles;
    for (std::size_t i = 0; i < target.size(); ++i) {
      profiles.emplace_back(start[i], target[i], limits_[i].acceleration * speed_scale_, total);
      profiles.back().linear = through;
    }

    const double t0 = context().clock->now();
    const Event event = next_event(t0, total, profiles);
    moving_ = true;
    lock.unlock();
    const double end = event.fault ? event.detected : total;
    const double reached = advance(end, [&](double t) {
      std::lock_guard l(mutex_);
      for (std::size_t i = 0; i < profiles.size(); ++i)
        positions_[i] = frozen(event, i, t) ? profiles[i].at(event.frozen_at) : profiles[i].at(t);
    });
    lock.lock();
    moving_ = false;
    velocities_.assign(target.size(), 0.0);
    for (std::size_t i = 0; i < profiles.size(); ++i)
      positions_[i] =
          frozen(event, i, reached) ? profiles[i].at(event.frozen_at) : profiles[i].at(reached);
    if (reached + 1e-12 < end) {  // interrupted by stop() or an emergency stop
      stop_requested_ = false;
      absorb_estop();
      enabled_ = false;
      if (!faults_.empty()) return make_error(fault_refusal("move"));
      return make_error("simulator: the move was stopped at t = " + fixed(context().clock->now()) +
                        " s");
    }
    if (event.fault) {
      faults_.push_back(Fault{event.joint, event.reason, context().clock->now()});
      enabled_ = false;  // quick stop of every joint
      log().error("fault on {}: {}; every joint stopped",
                  event.joint.empty() ? "the bus" : event.joint, event.reason);
      return make_error("simulator: " + describe(faults_.back()) +
                        "; every joint stopped, call reset()");
    }
    positions_ = target;
    if (through && total > 0)
      for (std::size_t i = 0; i < target.size(); ++i)
        velocities_[i] = (target[i] - start[i]) / total;
    return {};
  }

  Status do_gripper(bool close) override {
    std::unique_lock lock(mutex_);
    absorb_estop();
    if (!faults_.empty()) return make_error(fault_refusal("gripper"));
    lock.unlock();
    if (gripper_time_ > 0) advance(gripper_time_, [](double) {});
    lock.lock();
    gripper_closed_ = close;
    World* world = context().world;
    Kinematics* kin = context().kinematics;
    if (!world || !kin) return {};
    const Eigen::Vector3d tool = kin->forward(positions_).translation();
    if (close && !holding_) {
      auto grasped = world->grasp_at(tool, grasp_radius_);
      holding_ = grasped.ok();
      if (holding_)
        log().info("gripper closed on object {}", *grasped);
      else
        log().info("gripper closed on nothing: {}", grasped.message());
    } else if (!close && holding_) {
      auto released = world->release_at(tool);
      holding_ = false;
      if (!released)
        return make_error("simulator: dropping the held object failed: " + released.message());
      log().info("dropped object {} {}", released->id,
                 released->where == WorldObject::Where::Destination
                     ? "into the " + released->location + " destination"
                     : std::string("onto the table"));
    }
    return {};
  }

  Result<JointState> do_state() override {
    std::lock_guard lock(mutex_);
    absorb_estop();
    JointState s;
    s.positions = positions_;
    s.velocities = velocities_;
    s.velocities.resize(positions_.size(), 0.0);
    s.enabled = enabled_ && faults_.empty();
    s.moving = moving_;
    s.gripper_closed = gripper_closed_;
    s.holding = holding_;
    s.faults = faults_;
    return s;
  }

  Status do_stop() override {
    std::lock_guard lock(mutex_);
    if (moving_) stop_requested_ = true;  // the moving thread stops at its next step
    enabled_ = false;
    velocities_.assign(positions_.size(), 0.0);
    return {};
  }

  Status do_reset() override {
    std::lock_guard lock(mutex_);
    absorb_estop();
    if (!faults_.empty()) log().info("reset: clearing {} fault(s), re-enabling", faults_.size());
    faults_.clear();
    enabled_ = true;
    return {};
  }

 private:
  // The first injected fault during a move: when it happens, when it is seen.
  struct Event {
    bool fault = false;
    std::string joint, reason;
    int index = -1;        // the joint it freezes, -1 for none
    double frozen_at = 0;  // move time at which that joint stops following
    double detected = 0;   // move time at which the bus notices and stops everything
  };

  Event next_event(double t0, double total, const std::vector<Profile>& profiles) {
    Event best;
    InjectedFault* chosen = nullptr;
    for (auto& f : injected_) {
      if (f.fired) continue;
      double at;
      if (f.at_time) {
        if (*f.at_time > t0 + total) continue;
        at = std::max(0.0, *f.at_time - t0);
      } else {
        if (moves_ < f.at_command.value_or(1)) continue;
        at = f.kind == InjectedFault::Kind::LostCommand ? 0.0 : total / 2;
      }
      Event e;
      e.fault = true;
      e.joint = f.joint;
      e.index = f.whole_bus() ? -1 : joint_index(f.joint);
      e.frozen_at = at;
      e.detected = at;
      switch (f.kind) {
        case InjectedFault::Kind::Error:
          e.index = -1;
          e.reason = "the joint reported an error (EMCY 0x" + hex4(f.code) + ")";
          break;
        case InjectedFault::Kind::Silent:
          e.detected = at + response_timeout_;
          e.reason =
              "the joint stopped responding (no answer within " + fixed(response_timeout_) + " s)";
          break;
        case InjectedFault::Kind::LostCommand:
          e.detected = at + response_timeout_;
          e.reason = "the joint did not acknowledge its motion command within " +
                     fixed(response_timeout_) + " s (command lost)";
          break;
        case InjectedFault::Kind::FollowingError: {
          const auto& prof = profiles[static_cast<std::size_t>(e.index)];
          const double held = prof.at(at);
          double t = at;
          const double dt = std::max(1e-4, total / 2000);
          while (t < total && std::abs(prof.at(t) - held) <= following_window_) t += dt;
          if (std::abs(prof.at(t) - held) <= following_window_) t = total + response_timeout_;
          e.detected = t;
          e.reason = "following error: the joint lags its command by more than " +
                     fixed(following_window_, 4) + " rad";
          break;
        }
        case InjectedFault::Kind::EmergencyStop:
          e.index = -1;
          e.reason = "emergency stop";
          break;
        case InjectedFault::Kind::BusError:
          e.index = -1;
          e.reason = "bus error: the bus went off";
          break;
      }
      if (!best.fault || e.detected < best.detected) {
        best = e;
        chosen = &f;
      }
    }
    if (chosen) chosen->fired = true;
    return best;
  }

  static bool frozen(const Event& e, std::size_t i, double t) {
    return e.fault && e.index >= 0 && static_cast<std::size_t>(e.index) == i && t >= e.frozen_at;
  }

  // Lets `seconds` of motion pass on the clock; returns how much did (less when stopped).
  template <class Update>
  double advance(double seconds, Update&& update) {
    Clock& clock = *context().clock;
    if (!realtime_ && !clock.simulated()) return seconds;  // as fast as possible
    double done = 0;
    while (done < seconds - 1e-12) {
      if (stop_requested_.load() || estop_.load() || context().stopping()) break;
      const double dt = std::min(step_, seconds - done);  // one control period
      clock.sleep_for(dt);
      done += dt;
      update(done);
    }
    return std::min(done, seconds);
  }

  // Turns a pending emergency stop into a fault (caller holds mutex_).
  void absorb_estop() {
    if (!estop_.exchange(false)) return;
    faults_.push_back(Fault{"", estop_reason_, context().clock->now()});
    enabled_ = false;
    log().error("{}: every joint stopped", estop_reason_);
  }

  std::string describe(const Fault& f) const {
    return (f.joint.empty() ? std::string("bus") : "joint '" + f.joint + "'") + ": " + f.reason +
           " (t = " + fixed(f.time) + " s)";
  }
  std::string fault_refusal(const char* what) const {
    return std::string("simulator: ") + what + " refused: " + describe(faults_.front()) +
           (faults_.size() > 1 ? " and " + std::to_string(faults_.size() - 1) + " more" : "") +
           "; call reset()";
  }
  int joint_index(const std::string& name) const {
    for (std::size_t i = 0; i < limits_.size(); ++i)
      if (limits_[i].name == name) return static_cast<int>(i);
    return -1;
  }
  std::string joint_names() const {
    std::string out;
    for (const auto& j : limits_) out += (out.empty() ? "" : ", ") + j.name;
    return out;
  }
  static std::string hex4(unsigned v) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%04X", v & 0xFFFF);
    return buf;
  }

  static Result<std::vector<JointLimit>> parse_joints(const YAML::Node& node) {
    std::vector<JointLimit> out;
    if (!node || node.IsNull()) return out;
    auto where = [](const YAML::Node& n) {
      const auto m = n.Mark();
      return m.is_null() ? std::string()
                         : " (line " + std::to_string(m.line + 1) + ", column " +
                               std::to_string(m.column + 1) + ")";
    };
    if (!node.IsSequence())
      return make_error("simulator parameter 'joints'" + where(node) +
                        ": expected a list of {name, lower, upper, velocity, acceleration}");
    for (const auto& j : node) {
      if (!j.IsMap() || !j["name"])
        return make_error("simulator parameter 'joints'" + where(j) +
                          ": each joint needs a 'name'");
      JointLimit limit;
      try {
        for (const auto& kv : j) {
          const auto key = kv.first.as<std::string>();
          if (key == "name")
            limit.name = kv.second.as<std::string>();
          else if (key == "lower")
            limit.lower = kv.second.as<double>();
          else if (key == "upper")
            limit.upper = kv.second.as<double>();
          else if (key == "velocity")
            limit.velocity = kv.second.as<double>();
          else if (key == "acceleration")
            limit.acceleration = kv.second.as<double>();
          else
            return make_error("simulator parameter 'joints'" + where(kv.first) + ": unknown key '" +
                              key + "'; expected name, lower, upper, velocity, acceleration");
        }
      } catch (const YAML::Exception&) {
        return make_error("simulator parameter 'joints'" + where(j) + ": limits must be numbers");
      }
      out.push_back(limit);
    }
    return out;
  }

  std::vector<JointLimit> limits_;
  bool realtime_ = false;
  double step_ = 0.01, speed_scale_ = 1, grasp_radius_ = 0.04, gripper_time_ = 0.5;
  double response_timeout_ = 0.1, following_window_ = 0.02;
  std::vector<InjectedFault> injected_;

  std::mutex mutex_;  // guards the state below; never held while the clock runs
  std::vector<double> positions_, velocities_;
  bool enabled_ = false, gripper_closed_ = false, holding_ = false, moving_ = false;
  std::vector<Fault> faults_;
  int moves_ = 0;
  std::atomic<bool> stop_requested_{false}, estop_{false};
  std::string estop_reason_;
};

}  // namespace
}  // namespace sortcell::plugins

SORTCELL_PLUGIN(sortcell::plugins::Simulator, sortcell::JointBus, "simulator", "1.0.0",
                "kinematic joint simulation with limits, timing, grasping and fault injection");

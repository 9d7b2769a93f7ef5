// JointBus `socketcan`: the joints of the arm as CANopen CiA 402 drives.
//
// Start-up: NMT pre-operational, SDO configuration of every drive (device
// type check, heartbeat producer 0x1017 and consumer 0x1016 watching the host,
// profile position mode 0x6060, following window 0x6065, RPDO1 = controlword +
// target position, TPDO1 = statusword + position actual), NMT start.
// enable()/reset(): the power state machine through 0x6040/0x6041 (fault reset
// on a rising edge). move(): per-joint profile velocity/acceleration (0x6081,
// 0x6083, 0x6084) so every joint arrives together, then the set-point handshake
// over RPDO1 and "target reached" from TPDO1 (or SDO polling).
// Faults (EMCY, FAULT state, lost heartbeat, no answer, following error, bus
// error, the safety controller's emergency-stop frame) quick-stop every drive
// and refuse motion until reset().
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <linux/can/error.h>

#include "sortcell/bus/emergency.hpp"
#include "sortcell/canopen/cia402.hpp"
#include "sortcell/canopen/fault_injection.hpp"
#include "sortcell/canopen/protocol.hpp"
#include "sortcell/canopen/simulated_drive.hpp"
#include "sortcell/canopen/transport.hpp"
#include "sortcell/canopen/transport_registry.hpp"
#include "sortcell/joint_bus.hpp"

namespace sortcell::plugins {
namespace {

namespace co = sortcell::canopen;
namespace cia = sortcell::canopen::cia402;
using co::operator==;

std::string fixed(double v, int digits = 3) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
std::string hex(std::uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, v);
  return buf;
}
std::string object(std::uint16_t index, std::uint8_t sub) {
  return hex(index, 4).substr(2) + ":" + hex(sub, 2).substr(2);
}
std::string where(const YAML::Node& n) {
  const auto m = n.Mark();
  return m.is_null() ? std::string()
                     : " (line " + std::to_string(m.line + 1) + ", column " +
                           std::to_string(m.column + 1) + ")";
}

struct DriveConfig {
  std::string joint;
  std::uint8_t node = 0;
  double counts_per_radian = 10000;
  int direction = 1;
  double offset = 0;  // rad at 0 counts
  JointLimit limit;
};

// What the bus knows about one drive.
struct Drive {
  DriveConfig cfg;
  std::uint16_t statusword = 0;
  std::int32_t position = 0;  // counts
  int feedback = 0;           // feedback frames seen (TPDO or SDO)
  double last_heartbeat = 0;
  co::NmtState nmt = co::NmtState::PreOperational;  // as its heartbeat reports
  std::uint32_t velocity = 0, acceleration = 0;  // last written profile (counts/s, /s^2)
  std::int32_t target = 0;

  double radians() const {
    return cfg.offset + cfg.direction * static_cast<double>(position) / cfg.counts_per_radian;
  }
  std::int32_t counts(double q) const {
    return static_cast<std::int32_t>(std::lround(cfg.direction * (q - cfg.offset) * cfg.counts_per_radian));
  }
  cia::State state() const { return cia::decode_statusword(statusword); }
  std::string name() const { return "joint '" + cfg.joint + "' (node " + std::to_string(cfg.node) + ")"; }
};

class SocketCanBus final : public JointBus, public bus::EmergencyStop {
 public:
  static ParamSpecs parameters() {
    return {
        param_string("transport", "socketcan",
                     "socketcan: a Linux CAN interface; socketpair: simulated CiA 402 drives in "
                     "this process; injected: a transport provided by the embedding program",
                     {"socketcan", "socketpair", "injected"}),
        param_string("interface", "can0", "CAN interface (can0, vcan0) or injected transport name"),
        param_node("joints",
                   "drives: [{name, node_id, counts_per_radian, direction: 1|-1, offset (rad)}], "
                   "plus lower, upper, velocity, acceleration when the cell has no arm model"),
        param_node("gripper",
                   "gripper on a digital output (0x60FE:01): {node_id, output_bit, input_bit "
                   "(optional: 'holding' from 0x60FD), time (s)}"),
        param_int("host_node_id", 127, 1, 127, "node id of this host's heartbeat"),
        param_double("host_heartbeat", 0.1, 0.01, 10.0, "period of the host heartbeat (s)"),
        param_double("drive_heartbeat", 0.1, 0.01, 10.0, "heartbeat period set on each drive, 0x1017 (s)"),
        param_double("heartbeat_timeout", 0.35, 0.02, 30.0,
                     "a heartbeat older than this is lost; also each drive's consumer time for the host (s)"),
        param_double("sdo_timeout", 0.1, 0.001, 10.0, "time for a drive to answer an SDO (s)"),
        param_double("ack_timeout", 0.1, 0.001, 10.0, "time for a drive to acknowledge a set-point (s)"),
        param_double("move_margin", 0.5, 0.0, 60.0,
                     "a move that has not arrived this long after its planned time has failed (s)"),
        param_double("stop_timeout", 1.0, 0.01, 60.0, "time for the drives to come to rest after a quick stop (s)"),
        param_string("feedback", "tpdo", "position feedback: tpdo (TPDO1) or sdo (polling 0x6041/0x6064)",
                     {"tpdo", "sdo"}),
        param_double("tpdo_period", 0.01, 0.001, 1.0, "TPDO1 event timer, 0x1800:05 (s)"),
        param_double("speed_scale", 1.0, 0.01, 1.0, "fraction of the velocity and acceleration limits moves use"),
        param_double("following_window", 0.02, 0.0001, 1.0, "following error window, 0x6065 (rad)"),
        param_double("tolerance", 0.002, 0.0, 1.0, "largest position error once a target is reached (rad)"),
        param_string("estop_frame", "",
                     "the safety controller's emergency-stop frame, candump form (e.g. 010#01); empty: none"),
        param_path("candump_log", std::string(), "append every frame sent and received to this candump -l log (empty: none)"),
        param_double("sim_step", 0.001, 0.0001, 0.01, "socketpair: simulation time step of the drives (s)"),
        param_node("faults", "socketpair: faults of the simulated drives, as for the simulator bus"),
        param_double("grasp_radius", 0.04, 0.001, 0.3,
                     "socketpair in a simulated cell: the gripper grasps world objects within this distance (m)"),
    };
  }

  ~SocketCanBus() override { stop_heartbeat_thread(); }

  void emergency_stop(const std::string& reason) override {
    {
      std::lock_guard lock(estop_mutex_);
      estop_reason_ = reason.empty() ? "emergency stop" : "emergency stop: " + reason;
    }
    estop_.store(true);
    if (!busy_.load()) quick_stop_all();  // nobody is listening: act now
  }

 protected:
  Status on_configure(const Context& ctx, const Params& p) override {
    Clock& clock = *ctx.clock;
    auto parsed = parse_joints(p.get_node("joints"), ctx.kinematics);
    if (!parsed) return parsed.error();
    for (auto& c : *parsed) drives_.push_back(Drive{c});
    if (auto g = parse_gripper(p.get_node("gripper")); !g) return g.error();
    host_node_ = static_cast<std::uint8_t>(p.get_int("host_node_id"));
    for (const auto& d : drives_)
      if (d.cfg.node == host_node_)
        return make_error("socketcan: node " + std::to_string(host_node_) + " of " + d.name() +
                          " is the host's own node id (host_node_id)");
    host_period_ = p.get_double("host_heartbeat");
    drive_period_ = p.get_double("drive_heartbeat");
    hb_timeout_ = p.get_double("heartbeat_timeout");
    if (hb_timeout_ <= std::max(host_period_, drive_period_))
      return make_error("socketcan: heartbeat_timeout (" + fixed(hb_timeout_) +
                        " s) must be longer than the heartbeat periods");
    sdo_timeout_ = p.get_double("sdo_timeout");
    ack_timeout_ = p.get_double("ack_timeout");
    move_margin_ = p.get_double("move_margin");
    stop_timeout_ = p.get_double("stop_timeout");
    sdo_feedback_ = p.get_string("feedback") == "sdo";
    tpdo_period_ = p.get_double("tpdo_period");
    speed_scale_ = p.get_double("speed_scale");
    following_window_ = p.get_double("following_window");
    tolerance_ = p.get_double("tolerance");
    grasp_radius_ = p.get_double("grasp_radius");
    if (const auto& e = p.get_string("estop_frame"); !e.empty()) {
      auto f = co::parse_candump(e);
      if (!f) return make_error("socketcan parameter 'estop_frame': " + f.message());
      estop_frame_ = *f;
    }

    // The transport.
    const std::string kind = p.get_string("transport");
    const std::string iface = p.get_string("interface");
    std::unique_ptr<co::CanTransport> transport;
    if (kind == "socketcan") {
      auto t = co::open_socketcan(iface);
      if (!t) return make_error("socketcan: " + t.message());
      transport = std::move(*t);
    } else if (kind == "injected") {
      auto t = co::take_transport(iface);
      if (!t) return make_error("socketcan: " + t.message());
      transport = std::move(*t);
    } else {
      auto sim = co::make_simulated_bus(clock, p.get_double("sim_step"));
      if (!sim) return make_error("socketcan: " + sim.message());
      network_ = sim->network;
      for (const auto& d : drives_) network_->add_drive(d.cfg.node);
      if (gripper_ && !network_->drive(gripper_->node)) network_->add_drive(gripper_->node);
      auto faults = co::parse_injected_faults(p.get_node("faults"), "socketcan parameter 'faults'");
      if (!faults) return faults.error();
      if (auto s = arm_simulated_faults(*faults); !s) return s;
      transport = std::move(sim->master);
    }
    if (kind != "socketpair" && p.has("faults") && p.get_node("faults").IsDefined() &&
        !p.get_node("faults").IsNull())
      return make_error("socketcan parameter 'faults' needs 'transport: socketpair' (simulated drives)");
    if (!p.get_path("candump_log").empty()) {
      const double offset = clock.simulated() ? 0.0 : static_cast<double>(std::time(nullptr)) - clock.now();
      auto logger = co::CandumpLogger::open(std::move(transport), p.get_path("candump_log"), clock, offset);
      if (!logger) return make_error("socketcan: " + logger.message());
      transport = std::move(*logger);
    }
    transport_ = std::move(transport);

    if (auto s = start_up(); !s) return s;
    if (!clock.simulated()) start_heartbeat_thread();
    log().info("{} drives ready on {} ({}): {}", drives_.size(), transport_->name(), kind, joint_names());
    return {};
  }

  void on_shutdown() noexcept override {
    stop_heartbeat_thread();
    if (!transport_) return;
    quick_stop_all();
    (void)send(co::nmt(co::NmtCommand::EnterPreOperational, 0));
    transport_.reset();
  }

  Status do_enable() override {
    Call call(*this);
    absorb_estop();
    if (!faults_.empty()) return make_error(refusal("enable"));
    for (auto& d : drives_) {
      if (auto s = read_feedback(d); !s) return fail_move(d, s.message());
      if (d.state() == cia::State::Fault) raise(d.cfg.joint, "the drive is in FAULT");
    }
    if (!faults_.empty()) return make_error(refusal("enable"));
    for (auto& d : drives_) {
      if (auto s = power_up(d); !s) return make_error("socketcan: enable failed: " + s.message());
    }
    enabled_ = true;
    return {};
  }

  Status do_move(const std::vector<double>& target, double duration) override {
    Call call(*this);
    absorb_estop();
    if (!faults_.empty()) return make_error(refusal("move"));
    if (!enabled_) return make_error("socketcan: motion refused: the bus is not enabled (call enable())");
    if (target.size() != drives_.size())
      return make_error("socketcan: a move needs " + std::to_string(drives_.size()) + " joint values (" +
                        joint_names() + "), got " + std::to_string(target.size()));
    for (std::size_t i = 0; i < target.size(); ++i) {
      const auto& l = drives_[i].cfg.limit;
      if (!std::isfinite(target[i]) || target[i] < l.lower - 1e-9 || target[i] > l.upper + 1e-9)
        return make_error("socketcan: target " + fixed(target[i]) + " of joint '" + l.name +
                          "' is outside its limits [" + fixed(l.lower) + ", " + fixed(l.upper) + "]");
    }
    if (!std::isfinite(duration) || duration < 0) return make_error("socketcan: a move's duration must be >= 0 s");
    ++moves_;
    inject_whole_bus_faults();

    // One total time for all joints; each joint's trapezoid stretched to it.
    double total = duration;
    for (std::size_t i = 0; i < target.size(); ++i) {
      const auto& l = drives_[i].cfg.limit;
      const double d = std::abs(target[i] - drives_[i].radians());
      const double v = l.velocity * speed_scale_, a = l.acceleration * speed_scale_;
      total = std::max(total, d <= v * v / a ? 2 * std::sqrt(d / a) : d / v + v / a);
    }
    for (std::size_t i = 0; i < target.size(); ++i) {
      Drive& dr = drives_[i];
      const double a = dr.cfg.limit.acceleration * speed_scale_;
      const double d = std::abs(target[i] - dr.radians());
      // A joint that barely moves still gets a usable speed (1 % of its limit): its
      // position feedback may be a few counts off its last target, and at the
      // 1 count/s a zero distance would give, closing that gap would take seconds.
      const double peak =
          total > 0 ? (a * total - std::sqrt(std::max(0.0, a * a * total * total - 4 * a * d))) / 2
                    : 0;
      const double cruise = std::max(peak, 0.01 * dr.cfg.limit.velocity * speed_scale_);
      const auto v_counts = static_cast<std::uint32_t>(std::max(1.0, std::ceil(cruise * dr.cfg.counts_per_radian)));
      const auto a_counts = static_cast<std::uint32_t>(std::max(1.0, std::ceil(a * dr.cfg.counts_per_radian)));
      if (v_counts != dr.velocity) {
        if (auto s = sdo_write(dr, cia::kProfileVelocity, 0, v_counts, 4); !s) return fail_move(dr, s.message());
        dr.velocity = v_counts;
      }
      if (a_counts != dr.acceleration) {
        if (auto s = sdo_write(dr, cia::kProfileAcceleration, 0, a_counts, 4); !s) return fail_move(dr, s.message());
        if (auto s = sdo_write(dr, cia::kProfileDeceleration, 0, a_counts, 4); !s) return fail_move(dr, s.message());
        dr.acceleration = a_counts;
      }
      dr.target = dr.counts(target[i]);
    }
    // Set-point handshake: new set-point -> acknowledge -> clear the bit.
    for (auto& dr : drives_) {
      if (auto s = send_rpdo(dr, cia::kCwEnableOperation | cia::kCwNewSetPoint | cia::kCwChangeImmediately, dr.target); !s)
        return s;
    }
    const double ack_deadline = clock().now() + ack_timeout_;
    for (auto& dr : drives_) {
      auto acked = wait_for([&] { return (dr.statusword & cia::kSwSetPointAck) != 0; }, ack_deadline, &dr);
      if (!acked) return acked;
      if (!faults_.empty()) return move_failed();
      if (!(dr.statusword & cia::kSwSetPointAck))
        return fail_move(dr, "no set-point acknowledge within " + fixed(ack_timeout_) + " s (command lost?)");
    }
    for (auto& dr : drives_) {
      if (auto s = send_rpdo(dr, cia::kCwEnableOperation | cia::kCwChangeImmediately, dr.target); !s) return s;
    }
    // Arrival of every joint, watching for faults all the way.
    const double deadline = clock().now() + total + move_margin_;
    auto arrived = [&](const Drive& dr) {
      return (dr.statusword & cia::kSwTargetReached) && !(dr.statusword & cia::kSwSetPointAck);
    };
    for (auto& dr : drives_) {
      auto s = wait_for([&] { return arrived(dr); }, deadline, &dr);
      if (!s) return s;
      if (!faults_.empty()) return move_failed();
      if (!arrived(dr))
        return fail_move(dr, "did not reach its target within " + fixed(total + move_margin_) +
                                 " s (no answer within the timeout)");
    }
    for (std::size_t i = 0; i < target.size(); ++i) {
      const double err = std::abs(drives_[i].radians() - target[i]);
      if (err > tolerance_ + 0.5 / drives_[i].cfg.counts_per_radian)
        return fail_move(drives_[i], "stopped " + fixed(err, 4) + " rad from its target (tolerance " +
                                         fixed(tolerance_, 4) + " rad)");
    }
    return {};
  }

  Status do_gripper(bool close) override {
    Call call(*this);
    absorb_estop();
    if (!faults_.empty()) return make_error(refusal("gripper"));
    if (!gripper_) return make_error("socketcan: no gripper configured (parameter 'gripper')");
    Drive* dr = drive_by_node(gripper_->node);
    Drive io{DriveConfig{"gripper", gripper_->node, 1, 1, 0, {}}};
    Drive& target = dr ? *dr : io;
    auto outputs = sdo_read(target, cia::kDigitalOutputs, 1);
    if (!outputs) return fail_move(target, outputs.message());
    const std::uint32_t bit = 1u << gripper_->output_bit;
    const std::uint32_t value = close ? (*outputs | bit) : (*outputs & ~bit);
    if (auto s = sdo_write(target, cia::kDigitalOutputs, 1, value, 4); !s) return fail_move(target, s.message());
    (void)wait_for([] { return false; }, clock().now() + gripper_->time, nullptr);
    if (!faults_.empty()) return move_failed();
    gripper_closed_ = close;
    holding_ = false;
    if (gripper_->input_bit) {
      auto inputs = sdo_read(target, cia::kDigitalInputs, 0);
      if (!inputs) return fail_move(target, inputs.message());
      holding_ = close && (*inputs & (1u << *gripper_->input_bit));
    }
    grasp_in_world(close);
    return {};
  }

  Result<JointState> do_state() override {
    Call call(*this);
    absorb_estop();
    if (sdo_feedback_)
      for (auto& d : drives_) (void)read_feedback(d);
    JointState s;
    for (const auto& d : drives_) {
      s.positions.push_back(d.radians());
      s.velocities.push_back(0.0);
    }
    s.enabled = enabled_ && faults_.empty();
    s.moving = false;  // moves block: between calls nothing is commanded
    s.gripper_closed = gripper_closed_;
    s.holding = holding_;
    s.faults = faults_;
    return s;
  }

  Status do_stop() override {
    Call call(*this);
    quick_stop_all();
    settle();
    enabled_ = false;
    return {};
  }

  Status do_reset() override {
    Call call(*this);
    absorb_estop();
    estop_.store(false);
    std::vector<Fault> previous = faults_;
    faults_.clear();
    bus_error_.store(false);
    resetting_ = true;
    for (auto& d : drives_) {
      d.last_heartbeat = clock().now();
      if (auto s = power_up(d); !s) {
        resetting_ = false;
        faults_ = previous;
        return make_error("socketcan: reset failed: " + s.message());
      }
    }
    resetting_ = false;
    if (!previous.empty()) log().info("reset: {} fault(s) cleared, drives re-enabled", previous.size());
    enabled_ = true;
    return {};
  }

 private:
  struct Gripper {
    std::uint8_t node = 0;
    unsigned output_bit = 0;
    std::optional<unsigned> input_bit;
    double time = 0.5;
  };

  // Marks the bus busy for emergency_stop() and restarts heartbeat monitoring:
  // drives are watched while the bus is inside a call (a simulated clock may
  // jump between calls while nobody listens).
  class Call {
   public:
    explicit Call(SocketCanBus& bus) : bus_(bus) {
      bus_.busy_.store(true);
      bus_.drain();
      for (auto& d : bus_.drives_) d.last_heartbeat = std::max(d.last_heartbeat, bus_.clock().now() - bus_.drive_period_);
    }
    ~Call() { bus_.busy_.store(false); }

   private:
    SocketCanBus& bus_;
  };

  Clock& clock() const { return *context().clock; }

  // ----- configuration -----

  static Result<std::vector<DriveConfig>> parse_joints(const YAML::Node& node, const Kinematics* kin) {
    const std::string what = "socketcan parameter 'joints'";
    if (!node || node.IsNull() || !node.IsSequence() || node.size() == 0)
      return make_error(what + where(node) +
                        ": expected a list of drives, e.g. [{name: shoulder, node_id: 1, counts_per_radian: 651899}]");
    std::vector<DriveConfig> out;
    for (const auto& j : node) {
      if (!j.IsMap()) return make_error(what + where(j) + ": each drive is a map with name and node_id");
      DriveConfig c;
      bool have_node = false, have_limits = false;
      try {
        for (const auto& kv : j) {
          const auto key = kv.first.as<std::string>();
          const auto& v = kv.second;
          if (key == "name") c.joint = v.as<std::string>();
          else if (key == "node_id") {
            const int n = v.as<int>();
            if (n < 1 || n > 127) return make_error(what + where(v) + ": node_id must be 1..127");
            c.node = static_cast<std::uint8_t>(n);
            have_node = true;
          } else if (key == "counts_per_radian") {
            c.counts_per_radian = v.as<double>();
            if (!(c.counts_per_radian > 0)) return make_error(what + where(v) + ": counts_per_radian must be > 0");
          } else if (key == "direction") {
            c.direction = v.as<int>();
            if (c.direction != 1 && c.direction != -1) return make_error(what + where(v) + ": direction is 1 or -1");
          } else if (key == "offset") c.offset = v.as<double>();
          else if (key == "lower") c.limit.lower = v.as<double>(), have_limits = true;
          else if (key == "upper") c.limit.upper = v.as<double>(), have_limits = true;
          else if (key == "velocity") c.limit.velocity = v.as<double>();
          else if (key == "acceleration") c.limit.acceleration = v.as<double>();
          else
            return make_error(what + where(kv.first) + ": unknown key '" + key +
                              "'; expected name, node_id, counts_per_radian, direction, offset, lower, "
                              "upper, velocity, acceleration");
        }
      } catch (const YAML::Exception&) {
        return make_error(what + where(j) + ": a value has the wrong type");
      }
      if (c.joint.empty() || !have_node) return make_error(what + where(j) + ": each drive needs a name and a node_id");
      for (const auto& o : out) {
        if (o.node == c.node) return make_error(what + where(j) + ": node_id " + std::to_string(c.node) + " is used twice");
        if (o.joint == c.joint) return make_error(what + where(j) + ": joint '" + c.joint + "' is listed twice");
      }
      c.limit.name = c.joint;
      if (!kin && !have_limits)
        return make_error(what + where(j) + ": joint '" + c.joint +
                          "' needs lower and upper limits (the cell has no arm model)");
      out.push_back(c);
    }
    if (kin) {  // the arm model's joints, in its order, each with its drive
      std::vector<DriveConfig> ordered;
      for (const auto& l : kin->joints()) {
        auto it = std::find_if(out.begin(), out.end(), [&](const DriveConfig& c) { return c.joint == l.name; });
        if (it == out.end()) return make_error(what + where(node) + ": joint '" + l.name + "' of the arm has no drive");
        it->limit = l;
        ordered.push_back(*it);
      }
      if (ordered.size() != out.size())
        return make_error(what + where(node) + ": lists joints the arm model does not have");
      out = ordered;
    }
    for (const auto& c : out)
      if (!(c.limit.upper >= c.limit.lower) || !(c.limit.velocity > 0) || !(c.limit.acceleration > 0))
        return make_error(what + ": joint '" + c.joint + "' needs lower <= upper and positive velocity and acceleration");
    return out;
  }

  Status parse_gripper(const YAML::Node& node) {
    if (!node || node.IsNull()) return {};
    const std::string what = "socketcan parameter 'gripper'";
    if (!node.IsMap() || !node["node_id"]) return make_error(what + where(node) + ": expected {node_id, output_bit, ...}");
    Gripper g;
    try {
      for (const auto& kv : node) {
        const auto key = kv.first.as<std::string>();
        if (key == "node_id") {
          const int n = kv.second.as<int>();
          if (n < 1 || n > 127) return make_error(what + where(kv.second) + ": node_id must be 1..127");
          g.node = static_cast<std::uint8_t>(n);
        } else if (key == "output_bit" || key == "input_bit") {
          const int b = kv.second.as<int>();
          if (b < 0 || b > 31) return make_error(what + where(kv.second) + ": " + key + " must be 0..31");
          (key == "output_bit" ? g.output_bit : g.input_bit.emplace()) = static_cast<unsigned>(b);
        } else if (key == "time") {
          g.time = kv.second.as<double>();
          if (g.time < 0) return make_error(what + where(kv.second) + ": time must be >= 0 s");
        } else {
          return make_error(what + where(kv.first) + ": unknown key '" + key +
                            "'; expected node_id, output_bit, input_bit, time");
        }
      }
    } catch (const YAML::Exception&) {
      return make_error(what + where(node) + ": a value has the wrong type");
    }
    gripper_ = g;
    return {};
  }

  Status arm_simulated_faults(std::vector<co::InjectedFault>& faults) {
    for (auto& f : faults) {
      if (f.whole_bus()) {
        if (f.kind == co::InjectedFault::Kind::EmergencyStop && !estop_frame_)
          return make_error("socketcan parameter 'faults': an emergency_stop fault needs 'estop_frame'");
        bus_faults_.push_back(f);
        continue;
      }
      Drive* d = drive_by_joint(f.joint);
      if (!d) return make_error("socketcan parameter 'faults': no joint named '" + f.joint + "'; the joints are " + joint_names());
      using K = co::InjectedFault::Kind;
      using F = co::SimulatedDrive::Failure;
      const F failure = f.kind == K::Silent ? F::Silent
                        : f.kind == K::Error ? F::Error
                        : f.kind == K::LostCommand ? F::LoseNextSetPoint
                                                   : F::Blocked;
      std::optional<int> at_set_point = f.at_command;
      if (!f.at_time && !f.at_command) at_set_point = 1;
      network_->drive(d->cfg.node)->fail_at(failure, at_set_point, f.at_time, f.code);
    }
    return {};
  }

  // Emergency stops and bus errors of the simulated network, when they are due.
  void inject_whole_bus_faults() {
    if (!network_) return;
    for (auto& f : bus_faults_) {
      if (f.fired) continue;
      const bool estop = f.kind == co::InjectedFault::Kind::EmergencyStop;
      const co::Frame frame =
          estop ? *estop_frame_ : co::make_frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0});
      if (f.at_time) {
        network_->inject_at(*f.at_time, frame);
        f.fired = true;
      } else if (f.due(moves_, clock().now())) {
        network_->inject_at(clock().now() + 0.05, frame);  // a little after this move starts
        f.fired = true;
      }
    }
  }

  // NMT pre-operational, SDO configuration of each drive, NMT start, first feedback.
  Status start_up() {
    for (auto& d : drives_) d.last_heartbeat = clock().now();
    (void)send(co::nmt(co::NmtCommand::EnterPreOperational, 0));
    for (auto& d : drives_) {
      auto type = sdo_read(d, cia::kDeviceType, 0);
      if (!type) return make_error("socketcan: start-up: " + type.message());
      if ((*type & 0xFFFF) != 402)
        return make_error("socketcan: start-up: " + d.name() + " is not a CiA 402 drive (device type " +
                          hex(*type, 8) + ")");
      const auto ms = [](double s) { return static_cast<std::uint32_t>(std::lround(s * 1000)); };
      const std::uint32_t rpdo = co::kRpdo1 + d.cfg.node, tpdo = co::kTpdo1 + d.cfg.node;
      const std::uint32_t window = static_cast<std::uint32_t>(std::ceil(following_window_ * d.cfg.counts_per_radian));
      struct W { std::uint16_t index; std::uint8_t sub; std::uint32_t value; std::uint8_t size; };
      std::vector<W> writes = {
          {cia::kProducerHeartbeat, 0, ms(drive_period_), 2},
          {cia::kConsumerHeartbeat, 1, (std::uint32_t{host_node_} << 16) | ms(hb_timeout_), 4},
          {cia::kModesOfOperation, 0, static_cast<std::uint32_t>(cia::kProfilePositionMode), 1},
          {cia::kFollowingWindow, 0, window, 4},
          {cia::kRpdo1Comm, 1, 0x80000000u | rpdo, 4},
          {cia::kRpdo1Map, 0, 0, 1},
          {cia::kRpdo1Map, 1, 0x60400010, 4},
          {cia::kRpdo1Map, 2, 0x607A0020, 4},
          {cia::kRpdo1Map, 0, 2, 1},
          {cia::kRpdo1Comm, 2, 255, 1},
          {cia::kRpdo1Comm, 1, rpdo, 4},
          {cia::kTpdo1Comm, 1, 0x80000000u | tpdo, 4},
      };
      if (!sdo_feedback_) {
        std::vector<W> t = {{cia::kTpdo1Map, 0, 0, 1},
                            {cia::kTpdo1Map, 1, 0x60410010, 4},
                            {cia::kTpdo1Map, 2, 0x60640020, 4},
                            {cia::kTpdo1Map, 0, 2, 1},
                            {cia::kTpdo1Comm, 2, 255, 1},
                            {cia::kTpdo1Comm, 5, ms(tpdo_period_), 2},
                            {cia::kTpdo1Comm, 1, tpdo, 4}};
        writes.insert(writes.end(), t.begin(), t.end());
      }
      for (const auto& w : writes)
        if (auto s = sdo_write(d, w.index, w.sub, w.value, w.size); !s) return make_error("socketcan: start-up: " + s.message());
      d.velocity = d.acceleration = 0;
    }
    (void)send(co::nmt(co::NmtCommand::Start, 0));
    send_heartbeat_if_due(true);
    // Every drive must report 'operational' in its heartbeat.
    const double deadline = clock().now() + hb_timeout_;
    (void)wait_for([&] {
      return std::all_of(drives_.begin(), drives_.end(), [](const Drive& d) { return d.nmt == co::NmtState::Operational; });
    }, deadline, nullptr, false);
    for (auto& d : drives_)
      if (d.nmt != co::NmtState::Operational)
        return make_error("socketcan: start-up: " + d.name() + " did not report the operational state in its heartbeat within " +
                          fixed(hb_timeout_) + " s (it reports " + co::to_string(d.nmt) + ")");
    started_ = true;
    for (auto& d : drives_) {
      d.last_heartbeat = clock().now();
      if (auto s = read_feedback(d); !s) return make_error("socketcan: start-up: " + s.message());
      if (d.state() == cia::State::Fault)
        log().warn("{} is in FAULT at start-up (error code {}); reset() clears it", d.name(),
                   hex(sdo_read(d, cia::kErrorCode, 0).ok() ? *sdo_read(d, cia::kErrorCode, 0) : 0, 4));
    }
    return {};
  }

  // ----- the power state machine -----

  Status power_up(Drive& d) {
    if (auto s = read_feedback(d); !s) return s;
    for (int step = 0; step < 8; ++step) {
      const cia::State state = d.state();
      if (state == cia::State::OperationEnabled) {
        // Hold the present position: the next set-point starts from here.
        d.target = d.position;
        return send_rpdo(d, cia::kCwEnableOperation, d.position);
      }
      auto cw = cia::command_towards_enabled(state);
      if (state == cia::State::Fault) {  // a fault reset needs a rising edge of bit 7
        if (auto s = sdo_write(d, cia::kControlword, 0, cia::kCwDisableVoltage, 2); !s) return s;
        cw = cia::kCwFaultReset;
      }
      if (cw) {
        if (auto s = sdo_write(d, cia::kControlword, 0, *cw, 2); !s) return s;
      } else {
        (void)wait_for([] { return false; }, clock().now() + 0.01, nullptr);  // a transient state
      }
      if (auto s = read_feedback(d); !s) return s;
      if (state == cia::State::Fault && d.state() == cia::State::Fault)
        return make_error(d.name() + " stays in FAULT after a fault reset (error code " +
                          hex(sdo_read(d, cia::kErrorCode, 0).ok() ? *sdo_read(d, cia::kErrorCode, 0) : 0, 4) + ")");
    }
    return make_error(d.name() + " did not reach 'operation enabled' (it is '" + cia::to_string(d.state()) + "')");
  }

  void quick_stop_all() {
    if (!transport_) return;
    for (auto& d : drives_) (void)send_rpdo(d, cia::kCwQuickStop, d.position);
  }

  // Waits until every answering drive stands still after a quick stop.
  void settle() {
    const double deadline = clock().now() + stop_timeout_;
    for (auto& d : drives_) {
      (void)wait_for([&] {
        const auto s = d.state();
        return s == cia::State::Fault || s == cia::State::SwitchOnDisabled ||
               ((s == cia::State::QuickStopActive || s == cia::State::SwitchedOn ||
                 s == cia::State::ReadyToSwitchOn) && (d.statusword & cia::kSwTargetReached));
      }, deadline, nullptr, /*stop_on_fault=*/false);
    }
  }

  // ----- faults -----

  void raise(const std::string& joint, const std::string& reason) {
    for (const auto& f : faults_)
      if (f.joint == joint) return;  // the first reason of a joint is the one to tell
    faults_.push_back(Fault{joint, reason, clock().now()});
    enabled_ = false;
    log().error("fault on {}: {}; quick stop of every drive", joint.empty() ? "the bus" : "joint '" + joint + "'", reason);
    quick_stop_all();
  }

  Status fail_move(Drive& d, const std::string& reason) {
    raise(d.cfg.joint, reason);
    return move_failed();
  }

  Status move_failed() {
    settle();
    return make_error("socketcan: " + describe(faults_.front()) + "; every drive quick-stopped, call reset()");
  }

  std::string describe(const Fault& f) const {
    const Drive* d = nullptr;
    for (const auto& x : drives_)
      if (x.cfg.joint == f.joint) d = &x;
    return (d ? d->name() : std::string("bus")) + ": " + f.reason + " (t = " + fixed(f.time) + " s)";
  }

  std::string refusal(const char* what) const {
    return std::string("socketcan: ") + what + " refused: " + describe(faults_.front()) +
           (faults_.size() > 1 ? " and " + std::to_string(faults_.size() - 1) + " more" : "") + "; call reset()";
  }

  // Turns what other threads and failed sends reported into faults.
  void absorb_estop() {
    if (bus_error_.load() && !has_bus_fault("bus error")) {
      std::string text;
      {
        std::lock_guard lock(estop_mutex_);
        text = bus_error_text_;
      }
      raise("", "bus error: " + text);
    }
    if (!estop_.exchange(false)) return;
    std::string reason;
    {
      std::lock_guard lock(estop_mutex_);
      reason = estop_reason_;
    }
    raise("", reason);
  }
  bool has_bus_fault(const std::string& prefix) const {
    return std::any_of(faults_.begin(), faults_.end(), [&](const Fault& f) {
      return f.joint.empty() && f.reason.rfind(prefix, 0) == 0;
    });
  }

  // ----- frames -----

  Status send(const co::Frame& f) {
    std::lock_guard lock(send_mutex_);
    if (!transport_) return make_error("socketcan: the bus is shut down");
    auto s = transport_->send(f);
    if (!s && !bus_error_.exchange(true)) {
      std::lock_guard l(estop_mutex_);
      bus_error_text_ = s.message();
    }
    return s;
  }

  Status send_rpdo(Drive& d, std::uint16_t cw, std::int32_t target) {
    co::Frame f = co::make_frame(co::kRpdo1 + d.cfg.node, {0, 0, 0, 0, 0, 0});
    co::put_le(f.data, cw, 2);
    co::put_le(f.data + 2, static_cast<std::uint32_t>(target), 4);
    return send(f);
  }

  void send_heartbeat_if_due(bool force = false) {
    const double now = clock().now();
    if (!force && now - last_host_heartbeat_.load() < host_period_ - 1e-9) return;
    last_host_heartbeat_.store(now);
    (void)send(co::heartbeat(host_node_, co::NmtState::Operational));
  }

  // Reads and handles every frame already waiting.
  void drain() {
    if (!transport_) return;
    for (int i = 0; i < 10000; ++i) {
      auto got = transport_->receive(0.0);
      if (!got) {
        raise("", "bus error: " + got.message());
        return;
      }
      if (!got->has_value()) return;
      handle(**got);
    }
  }

  // Services the bus until `done()` or `deadline`: host heartbeat, frames,
  // heartbeat watch, emergency stops. `drive` names the drive waited for, when
  // an SDO-polled feedback is needed. Returns an error only for a lost bus.
  template <class Done>
  Status wait_for(Done&& done, double deadline, Drive* drive, bool stop_on_fault = true) {
    for (;;) {
      absorb_estop();
      if (done()) return {};
      if (stop_on_fault && !faults_.empty()) return {};
      const double now = clock().now();
      if (now >= deadline - 1e-12) return {};
      if (sdo_feedback_ && drive && !sdo_busy_) {
        (void)read_feedback(*drive);
        if (done()) return {};
      }
      send_heartbeat_if_due();
      const double slice = std::min({deadline - now, host_period_, 0.01});
      auto got = transport_->receive(std::max(0.0, slice));
      if (!got) {
        raise("", "bus error: " + got.message());
        return make_error("socketcan: bus error: " + got.message());
      }
      if (got->has_value()) handle(**got);
      check_heartbeats();
    }
  }

  void check_heartbeats() {
    if (!started_) return;
    const double now = clock().now();
    for (auto& d : drives_)
      if (now - d.last_heartbeat > hb_timeout_)
        raise(d.cfg.joint, "heartbeat lost: nothing from node " + std::to_string(d.cfg.node) + " for " +
                               fixed(now - d.last_heartbeat) + " s");
  }

  void handle(const co::Frame& f) {
    if (estop_frame_ && f == *estop_frame_) {
      raise("", "emergency stop from the safety controller (frame " + co::to_candump(f) + ")");
      return;
    }
    if (f.can_id & CAN_ERR_FLAG) {
      std::string what = "error frame " + co::to_candump(f);
      if (f.can_id & CAN_ERR_BUSOFF) what = "the controller went bus-off";
      else if (f.can_id & CAN_ERR_CRTL) what = "controller problem (error passive or overrun)";
      else if (f.can_id & CAN_ERR_ACK) what = "no acknowledge on the bus (no other node powered?)";
      raise("", "bus error: " + what);
      return;
    }
    const co::CobId cob = co::decode_cob_id(f.can_id);
    Drive* d = drive_by_node(cob.node);
    if (!d && !(gripper_ && cob.node == gripper_->node && cob.function == co::Function::SdoTx)) {
      ignore(f, "unknown COB-ID");
      return;
    }
    switch (cob.function) {
      case co::Function::Emcy: {
        auto e = co::decode_emcy(f);
        if (!e) return ignore(f, e.message());
        if (e->code == co::kEmcyNone) {
          log().debug("{}: error reset (EMCY 0000)", d->name());
          return;
        }
        raise(d->cfg.joint, "EMCY " + co::describe(*e) + " (error register " + hex(e->error_register, 2) + ")");
        return;
      }
      case co::Function::Heartbeat: {
        if (f.can_dlc != 1) return ignore(f, "a heartbeat has 1 data byte");
        d->last_heartbeat = clock().now();
        const auto state = static_cast<co::NmtState>(f.data[0]);
        d->nmt = state;
        if (!started_) return;  // boot-up and pre-operational are expected while starting
        if (state == co::NmtState::BootUp)
          raise(d->cfg.joint, "the drive restarted (boot-up message) and lost its configuration");
        else if (state != co::NmtState::Operational)
          raise(d->cfg.joint, std::string("the drive left the operational state (now ") + co::to_string(state) + ")");
        return;
      }
      case co::Function::Tpdo1: {
        if (f.can_dlc != 6) return ignore(f, "TPDO1 carries 6 bytes (statusword, position)");
        update(*d, static_cast<std::uint16_t>(co::get_le(f.data, 2)), co::as_signed(co::get_le(f.data + 2, 4)));
        return;
      }
      case co::Function::SdoTx: {
        if (sdo_pending_ && sdo_pending_->node == cob.node) {
          sdo_pending_->answer = f;
          return;
        }
        return ignore(f, "an SDO answer nobody asked for");
      }
      default:
        return ignore(f, "not expected from a drive");
    }
  }

  void ignore(const co::Frame& f, const std::string& why) {
    ++ignored_frames_;
    log().warn("ignored frame {}: {}", co::describe(f), why);
  }

  void update(Drive& d, std::uint16_t sw, std::int32_t position) {
    d.statusword = sw;
    d.position = position;
    ++d.feedback;
    if (!started_ || resetting_) return;  // a fault found then is reported by start-up or cleared by reset
    if (!faults_.empty() && d.state() == cia::State::Fault) return;
    if (d.state() == cia::State::Fault || d.state() == cia::State::FaultReactionActive) {
      std::string why = "the drive is in FAULT";
      if (sw & cia::kSwFollowingError) why += " (following error)";
      raise(d.cfg.joint, why);
    } else if ((sw & cia::kSwFollowingError) && enabled_) {
      raise(d.cfg.joint, "following error: the drive lags its command by more than " + fixed(following_window_, 4) + " rad");
    }
  }

  // ----- SDO client -----

  struct PendingSdo {
    std::uint8_t node = 0;
    std::optional<co::Frame> answer;
  };

  Result<std::uint32_t> sdo(Drive& d, const co::Frame& request, std::uint16_t index, std::uint8_t sub,
                            const char* verb) {
    sdo_pending_ = PendingSdo{d.cfg.node, std::nullopt};
    sdo_busy_ = true;
    if (auto s = send(request); !s) {
      sdo_pending_.reset();
      sdo_busy_ = false;
      return s.error();
    }
    const std::string what = d.name() + ": SDO " + verb + " of " + object(index, sub);
    (void)wait_for([&] { return sdo_pending_->answer.has_value(); }, clock().now() + sdo_timeout_, nullptr, false);
    sdo_busy_ = false;
    auto answer = sdo_pending_->answer;
    sdo_pending_.reset();
    if (!answer) {
      (void)send(co::sdo_abort(d.cfg.node, index, sub, co::kAbortTimeout, true));
      return make_error(what + ": no answer within " + fixed(sdo_timeout_) + " s");
    }
    auto decoded = co::decode_sdo(*answer, true);
    if (!decoded) return make_error(what + ": " + decoded.message());
    if (decoded->index != index || decoded->subindex != sub)
      return make_error(what + ": the answer is for " + object(decoded->index, decoded->subindex));
    if (decoded->kind == co::Sdo::Kind::Abort)
      return make_error(what + " refused: " + co::sdo_abort_text(decoded->value));
    return decoded->value;
  }

  Result<std::uint32_t> sdo_read(Drive& d, std::uint16_t index, std::uint8_t sub) {
    return sdo(d, co::sdo_upload_request(d.cfg.node, index, sub), index, sub, "read");
  }
  Status sdo_write(Drive& d, std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size) {
    auto r = sdo(d, co::sdo_download(d.cfg.node, index, sub, value, size), index, sub, "write");
    if (!r) return r.error();
    return {};
  }

  Status read_feedback(Drive& d) {
    auto sw = sdo_read(d, cia::kStatusword, 0);
    if (!sw) return sw.error();
    auto pos = sdo_read(d, cia::kPositionActual, 0);
    if (!pos) return pos.error();
    update(d, static_cast<std::uint16_t>(*sw), co::as_signed(*pos));
    return {};
  }

  // ----- the simulated world (socketpair drives in a simulated cell) -----

  void grasp_in_world(bool close) {
    World* world = context().world;
    Kinematics* kin = context().kinematics;
    if (!network_ || !world || !kin) return;
    std::vector<double> q;
    for (const auto& d : drives_) q.push_back(d.radians());
    const Eigen::Vector3d tool = kin->forward(q).translation();
    if (close) {
      auto id = world->grasp_at(tool, grasp_radius_);
      holding_ = id.ok();
      if (holding_)
        log().info("gripper closed on object {}", *id);
      else
        log().info("gripper closed on nothing: {}", id.message());
    } else if (world->held()) {
      auto dropped = world->release_at(tool);
      if (!dropped) log().warn("dropping the held object failed: {}", dropped.message());
    }
  }

  // ----- host heartbeat on a real clock -----

  void start_heartbeat_thread() {
    hb_running_ = true;
    hb_thread_ = std::thread([this] {
      std::unique_lock lock(hb_mutex_);
      while (hb_running_) {
        hb_cv_.wait_for(lock, std::chrono::duration<double>(host_period_));
        if (!hb_running_) break;
        send_heartbeat_if_due();
      }
    });
  }
  void stop_heartbeat_thread() {
    {
      std::lock_guard lock(hb_mutex_);
      hb_running_ = false;
    }
    hb_cv_.notify_all();
    if (hb_thread_.joinable()) hb_thread_.join();
  }

  Drive* drive_by_node(std::uint8_t node) {
    for (auto& d : drives_)
      if (d.cfg.node == node) return &d;
    return nullptr;
  }
  Drive* drive_by_joint(const std::string& joint) {
    for (auto& d : drives_)
      if (d.cfg.joint == joint) return &d;
    return nullptr;
  }
  std::string joint_names() const {
    std::string out;
    for (const auto& d : drives_) out += (out.empty() ? "" : ", ") + d.cfg.joint + "@" + std::to_string(d.cfg.node);
    return out;
  }

  std::vector<Drive> drives_;
  std::optional<Gripper> gripper_;
  std::uint8_t host_node_ = 127;
  double host_period_ = 0.1, drive_period_ = 0.1, hb_timeout_ = 0.35, sdo_timeout_ = 0.1;
  double ack_timeout_ = 0.1, move_margin_ = 0.5, stop_timeout_ = 1.0, tpdo_period_ = 0.01;
  double speed_scale_ = 1, following_window_ = 0.02, tolerance_ = 0.002, grasp_radius_ = 0.04;
  bool sdo_feedback_ = false;
  std::optional<co::Frame> estop_frame_;

  std::unique_ptr<co::CanTransport> transport_;
  std::shared_ptr<co::SimulatedNetwork> network_;
  std::vector<co::InjectedFault> bus_faults_;
  std::mutex send_mutex_;
  std::atomic<double> last_host_heartbeat_{-1e9};

  std::optional<PendingSdo> sdo_pending_;
  bool sdo_busy_ = false;
  std::vector<Fault> faults_;
  bool enabled_ = false, gripper_closed_ = false, holding_ = false;
  bool started_ = false, resetting_ = false;
  std::atomic<bool> bus_error_{false};
  std::string bus_error_text_;
  int moves_ = 0;
  long ignored_frames_ = 0;

  std::atomic<bool> busy_{false}, estop_{false};
  std::mutex estop_mutex_;
  std::string estop_reason_;

  std::thread hb_thread_;
  std::mutex hb_mutex_;
  std::condition_variable hb_cv_;
  bool hb_running_ = false;
};

}  // namespace
}  // namespace sortcell::plugins

SORTCELL_PLUGIN(sortcell::plugins::SocketCanBus, sortcell::JointBus, "socketcan", "1.0.0",
                "CANopen CiA 402 drives over Linux SocketCAN (or simulated drives over a socketpair)");

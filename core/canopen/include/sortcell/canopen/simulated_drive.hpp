// Simulated CiA 402 servo drives on a simulated CAN network, for tests and for
// running the socketcan bus without hardware. A drive has an object
// dictionary answered over SDO, NMT states, the power state machine,
// profile position moves with the set-point handshake, PDOs with real mapping
// objects, a heartbeat producer and consumer (0x1017, 0x1016) and EMCY on
// faults. Everything runs on the kernel clock.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "sortcell/canopen/cia402.hpp"
#include "sortcell/canopen/protocol.hpp"
#include "sortcell/canopen/transport.hpp"

namespace sortcell::canopen {

class SimulatedDrive {
 public:
  explicit SimulatedDrive(std::uint8_t node);

  std::uint8_t node() const { return node_; }

  // A frame seen on the bus at `now`; answers go to `out`.
  void on_frame(const Frame& frame, double now, std::vector<Frame>& out);
  // Time passes by `dt` up to `now`: motion, heartbeats, PDOs, monitoring.
  void tick(double now, double dt, std::vector<Frame>& out);

  // ----- failures (tests and fault drills) -----
  enum class Failure { None, Silent, Error, Blocked, LoseNextSetPoint };
  // Takes effect at once (Error: EMCY `code` and FAULT at the next tick).
  void fail(Failure failure, std::uint16_t code = kEmcyGeneric);
  // Takes effect when the drive accepts its `set_point`-th set-point (1-based) or at `time`.
  void fail_at(Failure failure, std::optional<int> set_point, std::optional<double> time,
               std::uint16_t code = kEmcyGeneric);
  void heal() { failure_ = Failure::None; }

  // ----- what a test may look at -----
  cia402::State state() const { return state_; }
  NmtState nmt_state() const { return nmt_; }
  double position() const { return actual_; }  // counts
  double velocity() const { return velocity_; }
  int set_points() const { return set_points_; }
  std::uint16_t statusword() const;
  std::uint16_t controlword() const { return controlword_; }
  bool moving() const { return moving_; }
  // Reads an object as the SDO server would (nullopt if it does not exist).
  std::optional<std::uint32_t> read(std::uint16_t index, std::uint8_t sub) const;
  void set_position(double counts) { actual_ = demand_ = counts; }
  // A drive that lacks an object answers SDOs on it with an abort.
  void remove(std::uint16_t index, std::uint8_t sub) { od_.erase(key(index, sub)); }

 private:
  struct Entry {
    std::uint32_t value = 0;
    std::uint8_t size = 4;
    bool writable = true;
  };
  static std::uint32_t key(std::uint16_t index, std::uint8_t sub) {
    return (static_cast<std::uint32_t>(index) << 8) | sub;
  }
  void reset_dictionary();
  void add(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size,
           bool writable = true);
  std::uint32_t get(std::uint16_t index, std::uint8_t sub) const;
  // Returns an SDO abort code, or 0 when written.
  std::uint32_t write(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                      std::uint8_t size, double now, std::vector<Frame>& out);
  void on_sdo(const Frame& frame, double now, std::vector<Frame>& out);
  void on_rpdo(const Frame& frame, double now, std::vector<Frame>& out);
  void apply_controlword(std::uint16_t cw, double now, std::vector<Frame>& out);
  void enter_fault(std::uint16_t code, std::vector<Frame>& out);
  void send_tpdo(std::vector<Frame>& out);
  void move_profile(double dt);
  void trigger(Failure failure, std::uint16_t code, std::vector<Frame>& out);

  std::uint8_t node_;
  std::map<std::uint32_t, Entry> od_;
  NmtState nmt_ = NmtState::PreOperational;
  bool boot_pending_ = true;
  cia402::State state_ = cia402::State::SwitchOnDisabled;
  std::uint16_t controlword_ = 0;
  bool set_point_ack_ = false, target_reached_ = true, following_error_ = false;
  double demand_ = 0, actual_ = 0, velocity_ = 0, target_ = 0;
  bool moving_ = false;
  int set_points_ = 0;
  double last_heartbeat_sent_ = -1e9, last_tpdo_ = -1e9;
  std::uint16_t last_tpdo_status_ = 0xFFFF;
  std::optional<double> consumer_last_;  // last heartbeat seen from the consumed node
  bool consumer_tripped_ = false;
  Failure failure_ = Failure::None;
  std::uint16_t pending_error_ = 0;
  struct Armed {
    Failure failure;
    std::optional<int> set_point;
    std::optional<double> time;
    std::uint16_t code;
  };
  std::vector<Armed> armed_;
};

// Drives on a transport: the far end of a socketpair (installed as the master
// end's idle handler, it answers frames as they arrive and advances the clock
// in `step` slices while the master waits, so a whole session runs on
// simulated time), or a real CAN interface such as vcan0 on the real clock.
class SimulatedNetwork {
 public:
  SimulatedNetwork(std::unique_ptr<CanTransport> end, Clock& clock, double step = 0.001);

  SimulatedDrive& add_drive(std::uint8_t node);
  SimulatedDrive* drive(std::uint8_t node);
  std::vector<std::unique_ptr<SimulatedDrive>>& drives() { return drives_; }

  // Handles every waiting frame; if none needed an answer, advances time by one step.
  void run_for(double max_seconds);
  // A frame towards the master as if a node sent it (malformed, unknown, error frames).
  void inject(const Frame& frame);
  // The same, once the clock reaches `time`.
  void inject_at(double time, const Frame& frame) { scheduled_.push_back({time, frame}); }
  // Every frame the master sent, in order.
  const std::vector<Frame>& from_master() const { return from_master_; }

 private:
  bool drain();  // true if something was sent to the master
  void send(const std::vector<Frame>& frames);

  std::unique_ptr<CanTransport> end_;
  Clock& clock_;
  double step_;
  std::vector<std::unique_ptr<SimulatedDrive>> drives_;
  std::vector<Frame> from_master_;
  std::vector<std::pair<double, Frame>> scheduled_;
};

// A master transport wired to a simulated network on the same clock.
// The master end holds only a weak reference: it stops running the network once it is gone.
struct SimulatedBus {
  std::unique_ptr<SocketPairEnd> master;
  std::shared_ptr<SimulatedNetwork> network;
};
Result<SimulatedBus> make_simulated_bus(Clock& clock, double step = 0.001);

}  // namespace sortcell::canopen

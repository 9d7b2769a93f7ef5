#include "sortcell/canopen/simulated_drive.hpp"

#include <algorithm>
#include <cmath>

namespace sortcell::canopen {

using namespace cia402;

SimulatedDrive::SimulatedDrive(std::uint8_t node) : node_(node) { reset_dictionary(); }

void SimulatedDrive::add(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                         std::uint8_t size, bool writable) {
  od_[key(index, sub)] = Entry{value, size, writable};
}

void SimulatedDrive::reset_dictionary() {
  od_.clear();
  add(kDeviceType, 0, 0x00020192, 4, false);  // CiA 402 servo drive
  add(kErrorRegister, 0, 0, 1, false);
  add(kConsumerHeartbeat, 0, 1, 1, false);
  add(kConsumerHeartbeat, 1, 0, 4);
  add(kProducerHeartbeat, 0, 0, 2);
  add(kRpdo1Comm, 1, kRpdo1 + node_, 4);
  add(kRpdo1Comm, 2, 255, 1);
  add(kRpdo1Map, 0, 2, 1);
  add(kRpdo1Map, 1, 0x60400010, 4);
  add(kRpdo1Map, 2, 0x607A0020, 4);
  for (std::uint8_t s = 3; s <= 8; ++s) add(kRpdo1Map, s, 0, 4);
  add(kTpdo1Comm, 1, kTpdo1 + node_, 4);
  add(kTpdo1Comm, 2, 255, 1);
  add(kTpdo1Comm, 3, 0, 2);
  add(kTpdo1Comm, 5, 0, 2);
  add(kTpdo1Map, 0, 2, 1);
  add(kTpdo1Map, 1, 0x60410010, 4);
  add(kTpdo1Map, 2, 0x60640020, 4);
  for (std::uint8_t s = 3; s <= 8; ++s) add(kTpdo1Map, s, 0, 4);
  add(kErrorCode, 0, 0, 2, false);
  add(kControlword, 0, 0, 2);
  add(kStatusword, 0, 0, 2, false);
  add(kQuickStopOption, 0, 2, 2);
  add(kModesOfOperation, 0, 0, 1);
  add(kModesDisplay, 0, 0, 1, false);
  add(kPositionActual, 0, 0, 4, false);
  add(kFollowingWindow, 0, 10000, 4);
  add(kTargetPosition, 0, 0, 4);
  add(kProfileVelocity, 0, 10000, 4);
  add(kProfileAcceleration, 0, 50000, 4);
  add(kProfileDeceleration, 0, 50000, 4);
  add(kQuickStopDeceleration, 0, 200000, 4);
  add(kDigitalInputs, 0, 0, 4, false);
  add(kDigitalOutputs, 0, 1, 1, false);
  add(kDigitalOutputs, 1, 0, 4);
  nmt_ = NmtState::PreOperational;
  state_ = State::SwitchOnDisabled;
  controlword_ = 0;
  moving_ = false;
  velocity_ = 0;
  demand_ = actual_;
  set_point_ack_ = false;
  target_reached_ = true;
  following_error_ = false;
  consumer_last_.reset();
  consumer_tripped_ = false;
  last_tpdo_status_ = 0xFFFF;
}

std::uint32_t SimulatedDrive::get(std::uint16_t index, std::uint8_t sub) const {
  auto it = od_.find(key(index, sub));
  return it == od_.end() ? 0 : it->second.value;
}

std::uint16_t SimulatedDrive::statusword() const {
  std::uint16_t sw = encode_state(state_) | kSwRemote;
  if (target_reached_) sw |= kSwTargetReached;
  if (set_point_ack_) sw |= kSwSetPointAck;
  if (following_error_) sw |= kSwFollowingError;
  return sw;
}

std::optional<std::uint32_t> SimulatedDrive::read(std::uint16_t index, std::uint8_t sub) const {
  if (!od_.count(key(index, sub))) return std::nullopt;
  if (index == kStatusword) return statusword();
  if (index == kPositionActual)
    return static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(actual_)));
  if (index == kModesDisplay) return get(kModesOfOperation, 0);
  return get(index, sub);
}

void SimulatedDrive::fail(Failure failure, std::uint16_t code) {
  failure_ = failure;
  if (failure == Failure::Error) pending_error_ = code;
}

void SimulatedDrive::fail_at(Failure failure, std::optional<int> set_point,
                             std::optional<double> time, std::uint16_t code) {
  armed_.push_back({failure, set_point, time, code});
}

void SimulatedDrive::trigger(Failure failure, std::uint16_t code, std::vector<Frame>& out) {
  failure_ = failure;
  if (failure == Failure::Error) enter_fault(code, out);
  if (failure == Failure::Silent) {
    moving_ = false;  // a dead drive's brake holds the axis
    velocity_ = 0;
  }
}

void SimulatedDrive::enter_fault(std::uint16_t code, std::vector<Frame>& out) {
  if (state_ == State::Fault || state_ == State::FaultReactionActive) return;
  state_ = State::FaultReactionActive;
  moving_ = false;
  velocity_ = 0;
  set_point_ack_ = false;
  od_[key(kErrorCode, 0)].value = code;
  std::uint8_t reg = 0x01;                       // generic error
  if ((code >> 12) == 0x2) reg |= 0x02;          // current
  if ((code >> 12) == 0x4) reg |= 0x08;          // temperature
  if ((code >> 8) == 0x81) reg |= 0x10;          // communication
  od_[key(kErrorRegister, 0)].value = reg;
  if (failure_ == Failure::Error) failure_ = Failure::None;  // reported; a reset may clear it
  if (nmt_ != NmtState::Stopped) out.push_back(emcy(node_, code, reg));
}

void SimulatedDrive::apply_controlword(std::uint16_t cw, double /*now*/, std::vector<Frame>& out) {
  const std::uint16_t prev = controlword_;
  controlword_ = cw;
  od_[key(kControlword, 0)].value = cw;
  const State before = state_;
  state_ = next_state(state_, cw, prev);
  if (before == State::Fault && state_ == State::SwitchOnDisabled) {  // fault reset
    od_[key(kErrorCode, 0)].value = 0;
    od_[key(kErrorRegister, 0)].value = 0;
    following_error_ = false;
    if (failure_ == Failure::Blocked) failure_ = Failure::None;
    demand_ = actual_;
    consumer_tripped_ = false;
    consumer_last_.reset();
    out.push_back(emcy(node_, kEmcyNone, 0));
  }
  if (state_ != State::OperationEnabled && state_ != State::QuickStopActive) {
    moving_ = false;  // power stage off: the brake holds
    velocity_ = 0;
    demand_ = actual_;
  }
  if (state_ != State::OperationEnabled) return;
  if (static_cast<std::int8_t>(get(kModesOfOperation, 0)) != kProfilePositionMode) return;
  const bool rising = (cw & kCwNewSetPoint) && !(prev & kCwNewSetPoint);
  const bool falling = !(cw & kCwNewSetPoint) && (prev & kCwNewSetPoint);
  if (falling) set_point_ack_ = false;
  if (!rising) return;
  for (auto it = armed_.begin(); it != armed_.end();) {
    if (it->set_point && *it->set_point == set_points_ + 1) {
      trigger(it->failure, it->code, out);
      it = armed_.erase(it);
    } else {
      ++it;
    }
  }
  if (failure_ == Failure::LoseNextSetPoint) {
    failure_ = Failure::None;  // this one never arrived
    return;
  }
  if (state_ != State::OperationEnabled || failure_ == Failure::Silent) return;
  const double requested = as_signed(get(kTargetPosition, 0));
  target_ = (cw & kCwRelative) ? demand_ + requested : requested;
  set_point_ack_ = true;
  target_reached_ = false;
  moving_ = true;
  ++set_points_;
}

std::uint32_t SimulatedDrive::write(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                                    std::uint8_t size, double now, std::vector<Frame>& out) {
  auto it = od_.find(key(index, sub));
  if (it == od_.end()) {
    const bool index_exists = od_.lower_bound(key(index, 0)) != od_.end() &&
                              (od_.lower_bound(key(index, 0))->first >> 8) == index;
    return index_exists ? kAbortNoSubindex : kAbortNoObject;
  }
  Entry& e = it->second;
  if (!e.writable) return kAbortReadOnly;
  if (size != 0 && size != e.size) return kAbortLength;
  if ((index == kRpdo1Map || index == kTpdo1Map) && sub >= 1 && value != 0) {
    const auto obj = static_cast<std::uint16_t>(value >> 16);
    const auto obj_sub = static_cast<std::uint8_t>((value >> 8) & 0xFF);
    const auto bits = value & 0xFF;
    auto mapped = od_.find(key(obj, obj_sub));
    if (mapped == od_.end() || bits != 8u * mapped->second.size ||
        (index == kRpdo1Map && !mapped->second.writable))
      return 0x06040041;  // cannot be mapped
  }
  if ((index == kRpdo1Map || index == kTpdo1Map) && sub == 0) {
    unsigned bits = 0;
    for (std::uint8_t s = 1; s <= value && s <= 8; ++s) bits += get(index, s) & 0xFF;
    if (value > 8 || bits > 64) return 0x06040042;  // exceeds the PDO length
  }
  e.value = value;
  if (index == kControlword) apply_controlword(static_cast<std::uint16_t>(value), now, out);
  if (index == kConsumerHeartbeat) {
    consumer_last_.reset();
    consumer_tripped_ = false;
  }
  return 0;
}

void SimulatedDrive::on_sdo(const Frame& frame, double now, std::vector<Frame>& out) {
  auto sdo = decode_sdo(frame, /*from_server=*/false);
  if (!sdo) {
    if (frame.can_dlc == 8)  // a full frame with an unknown command: tell the client
      out.push_back(sdo_abort(node_, static_cast<std::uint16_t>(get_le(frame.data + 1, 2)),
                              frame.data[3], kAbortCommand, false));
    return;  // a short frame is not an SDO at all: ignore it
  }
  switch (sdo->kind) {
    case Sdo::Kind::UploadRequest: {
      auto v = read(sdo->index, sdo->subindex);
      if (!v) {
        out.push_back(sdo_abort(node_, sdo->index, sdo->subindex, kAbortNoObject, false));
        return;
      }
      out.push_back(sdo_upload_response(node_, sdo->index, sdo->subindex, *v,
                                        od_[key(sdo->index, sdo->subindex)].size));
      return;
    }
    case Sdo::Kind::DownloadRequest: {
      const std::uint32_t abort = write(sdo->index, sdo->subindex, sdo->value, sdo->size, now, out);
      out.push_back(abort ? sdo_abort(node_, sdo->index, sdo->subindex, abort, false)
                          : sdo_download_response(node_, sdo->index, sdo->subindex));
      return;
    }
    case Sdo::Kind::Abort: return;  // the client gave up: nothing pending here
    default:
      out.push_back(sdo_abort(node_, sdo->index, sdo->subindex, kAbortCommand, false));
  }
}

void SimulatedDrive::on_rpdo(const Frame& frame, double now, std::vector<Frame>& out) {
  const auto count = get(kRpdo1Map, 0);
  std::size_t bytes = 0;
  for (std::uint8_t s = 1; s <= count; ++s) bytes += (get(kRpdo1Map, s) & 0xFF) / 8;
  if (frame.can_dlc < bytes) {
    out.push_back(emcy(node_, kEmcyPdoLength, static_cast<std::uint8_t>(get(kErrorRegister, 0) | 0x10)));
    return;
  }
  // All mapped objects first, the controlword last: the PDO acts as one.
  std::optional<std::uint16_t> cw;
  std::size_t offset = 0;
  for (std::uint8_t s = 1; s <= count; ++s) {
    const auto m = get(kRpdo1Map, s);
    const auto obj = static_cast<std::uint16_t>(m >> 16);
    const auto obj_sub = static_cast<std::uint8_t>((m >> 8) & 0xFF);
    const std::size_t n = (m & 0xFF) / 8;
    const auto value = get_le(frame.data + offset, n);
    offset += n;
    if (obj == kControlword) {
      cw = static_cast<std::uint16_t>(value);
    } else {
      auto it = od_.find(key(obj, obj_sub));
      if (it != od_.end() && it->second.writable) it->second.value = value;
    }
  }
  if (cw) {
    od_[key(kControlword, 0)].value = *cw;
    apply_controlword(*cw, now, out);
  }
}

void SimulatedDrive::send_tpdo(std::vector<Frame>& out) {
  const auto cob = get(kTpdo1Comm, 1);
  if (cob & 0x80000000u) return;  // PDO disabled
  Frame f = make_frame(cob & CAN_SFF_MASK, {});
  const auto count = get(kTpdo1Map, 0);
  std::size_t offset = 0;
  for (std::uint8_t s = 1; s <= count; ++s) {
    const auto m = get(kTpdo1Map, s);
    const std::size_t n = (m & 0xFF) / 8;
    const auto v = read(static_cast<std::uint16_t>(m >> 16), static_cast<std::uint8_t>((m >> 8) & 0xFF));
    if (offset + n > 8) break;
    put_le(f.data + offset, v.value_or(0), n);
    offset += n;
  }
  f.can_dlc = static_cast<std::uint8_t>(offset);
  out.push_back(f);
}

void SimulatedDrive::move_profile(double dt) {
  auto stop_with = [&](double dec) {
    const double dv = dec * dt;
    if (std::abs(velocity_) <= dv) {
      velocity_ = 0;
      moving_ = false;
      target_reached_ = true;  // halted
    } else {
      velocity_ -= std::copysign(dv, velocity_);
    }
    demand_ += velocity_ * dt;
  };
  const double dec = std::max(1.0, double(get(kProfileDeceleration, 0)));
  if (state_ == State::QuickStopActive) {
    if (moving_) stop_with(std::max(1.0, double(get(kQuickStopDeceleration, 0))));
  } else if (state_ == State::OperationEnabled && moving_) {
    if (controlword_ & kCwHalt) {
      stop_with(dec);
    } else {
      const double vmax = std::max(1.0, double(get(kProfileVelocity, 0)));
      const double acc = std::max(1.0, double(get(kProfileAcceleration, 0)));
      const double remaining = target_ - demand_;
      const double dir = remaining >= 0 ? 1.0 : -1.0;
      double v = velocity_;
      if (std::abs(remaining) <= 0.5 && std::abs(v) <= dec * dt) {
        demand_ = target_;
        velocity_ = 0;
        moving_ = false;
        target_reached_ = true;
      } else {
        const double braking = v * v / (2 * dec);
        if (v * dir < 0) {
          v += dir * dec * dt;
        } else if (std::abs(remaining) <= braking + std::abs(v) * dt) {
          v -= dir * std::min(std::abs(v), dec * dt);
        } else {
          v = dir * std::min(std::abs(v) + acc * dt, vmax);
        }
        if (v * dir > 0 && std::abs(v * dt) >= std::abs(remaining)) {
          demand_ = target_;
          velocity_ = 0;
          moving_ = false;
          target_reached_ = true;
        } else {
          // Creep the last counts, never past the target: a creep step longer than
          // the gap would swing around it forever without ever arriving.
          if (v == 0) v = dir * std::min({acc * dt, vmax, std::abs(remaining) / dt});
          demand_ += v * dt;
          velocity_ = v;
        }
      }
    }
  } else {
    velocity_ = 0;
    moving_ = false;
  }
  if (failure_ != Failure::Blocked) actual_ = demand_;
}

void SimulatedDrive::tick(double now, double dt, std::vector<Frame>& out) {
  for (auto it = armed_.begin(); it != armed_.end();) {
    if (it->time && now >= *it->time) {
      trigger(it->failure, it->code, out);
      it = armed_.erase(it);
    } else {
      ++it;
    }
  }
  if (failure_ == Failure::Silent) return;
  if (boot_pending_) {
    out.push_back(heartbeat(node_, NmtState::BootUp));
    boot_pending_ = false;
  }
  if (pending_error_) {
    enter_fault(pending_error_, out);
    pending_error_ = 0;
  }
  if (state_ == State::FaultReactionActive) state_ = State::Fault;
  move_profile(dt);
  const double window = get(kFollowingWindow, 0);
  if (state_ == State::OperationEnabled && std::abs(demand_ - actual_) > window) {
    following_error_ = true;
    enter_fault(kEmcyFollowing, out);
  }
  const double hb_period = get(kProducerHeartbeat, 0) / 1000.0;
  if (hb_period > 0 && now - last_heartbeat_sent_ >= hb_period - 1e-9) {
    out.push_back(heartbeat(node_, nmt_));
    last_heartbeat_sent_ = now;
  }
  const auto consumer = get(kConsumerHeartbeat, 1);
  const double consumer_time = (consumer & 0xFFFF) / 1000.0;
  if (consumer_time > 0 && consumer_last_ && !consumer_tripped_ &&
      now - *consumer_last_ > consumer_time) {
    consumer_tripped_ = true;
    enter_fault(kEmcyHeartbeat, out);  // the host went quiet: stop on our own
  }
  if (nmt_ == NmtState::Operational) {
    const std::uint16_t sw = statusword();
    const double timer = get(kTpdo1Comm, 5) / 1000.0;
    if (sw != last_tpdo_status_ || (timer > 0 && now - last_tpdo_ >= timer - 1e-9)) {
      send_tpdo(out);
      last_tpdo_ = now;
      last_tpdo_status_ = sw;
    }
  }
}

void SimulatedDrive::on_frame(const Frame& frame, double now, std::vector<Frame>& out) {
  if (failure_ == Failure::Silent) return;
  if (frame.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) return;
  const std::uint32_t id = frame.can_id & CAN_SFF_MASK;
  if (id == kNmt) {
    if (frame.can_dlc != 2 || (frame.data[1] != 0 && frame.data[1] != node_)) return;
    switch (static_cast<NmtCommand>(frame.data[0])) {
      case NmtCommand::Start: nmt_ = NmtState::Operational; last_tpdo_status_ = 0xFFFF; break;
      case NmtCommand::Stop: nmt_ = NmtState::Stopped; break;
      case NmtCommand::EnterPreOperational: nmt_ = NmtState::PreOperational; break;
      case NmtCommand::ResetNode:
      case NmtCommand::ResetCommunication:
        reset_dictionary();
        boot_pending_ = true;
        break;
    }
    return;
  }
  const CobId cob = decode_cob_id(id);
  if (cob.function == Function::Heartbeat) {
    const auto consumer = get(kConsumerHeartbeat, 1);
    if (((consumer >> 16) & 0x7F) == cob.node && frame.can_dlc >= 1) consumer_last_ = now;
    return;
  }
  if (cob.function == Function::SdoRx && cob.node == node_) {
    if (nmt_ != NmtState::Stopped) on_sdo(frame, now, out);
    return;
  }
  const auto rpdo = get(kRpdo1Comm, 1);
  if (!(rpdo & 0x80000000u) && id == (rpdo & CAN_SFF_MASK) && nmt_ == NmtState::Operational)
    on_rpdo(frame, now, out);
}

// ----- the network -----

SimulatedNetwork::SimulatedNetwork(std::unique_ptr<CanTransport> end, Clock& clock, double step)
    : end_(std::move(end)), clock_(clock), step_(step) {}

SimulatedDrive& SimulatedNetwork::add_drive(std::uint8_t node) {
  drives_.push_back(std::make_unique<SimulatedDrive>(node));
  return *drives_.back();
}

SimulatedDrive* SimulatedNetwork::drive(std::uint8_t node) {
  for (auto& d : drives_)
    if (d->node() == node) return d.get();
  return nullptr;
}

void SimulatedNetwork::send(const std::vector<Frame>& frames) {
  for (const auto& f : frames) (void)end_->send(f);  // a full queue drops frames, like a bus
}

void SimulatedNetwork::inject(const Frame& frame) { (void)end_->send(frame); }

bool SimulatedNetwork::drain() {
  bool answered = false;
  for (;;) {
    auto got = end_->receive(0.0);
    if (!got || !got->has_value()) break;
    from_master_.push_back(**got);
    std::vector<Frame> out;
    for (auto& d : drives_) d->on_frame(**got, clock_.now(), out);
    send(out);
    answered = answered || !out.empty();
  }
  return answered;
}

void SimulatedNetwork::run_for(double max_seconds) {
  if (drain()) return;
  const double dt = std::clamp(max_seconds, 1e-6, step_);
  clock_.sleep_for(dt);
  std::vector<Frame> out;
  for (auto& d : drives_) d->tick(clock_.now(), dt, out);
  for (auto it = scheduled_.begin(); it != scheduled_.end();) {
    if (clock_.now() >= it->first) {
      out.push_back(it->second);
      it = scheduled_.erase(it);
    } else {
      ++it;
    }
  }
  send(out);
}

Result<SimulatedBus> make_simulated_bus(Clock& clock, double step) {
  auto pair = make_socketpair(clock);
  if (!pair) return pair.error();
  SimulatedBus bus;
  bus.master = std::move(pair->a);
  bus.network = std::make_shared<SimulatedNetwork>(std::move(pair->b), clock, step);
  std::weak_ptr<SimulatedNetwork> weak = bus.network;
  bus.master->set_idle([weak, &clock](double max_seconds) {
    if (auto net = weak.lock()) {
      net->run_for(max_seconds);
    } else {
      clock.sleep_for(std::min(max_seconds, 0.001));
    }
  });
  return bus;
}

}  // namespace sortcell::canopen

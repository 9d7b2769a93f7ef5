// The CANopen frame decoder. The input is a run of raw 16-byte SocketCAN
// frames, as a socket delivers them: each is decoded every way the master and
// the drives decode frames (COB-ID, SDO both ways, EMCY, description), printed
// in candump form and parsed back, and fed to a simulated CiA 402 drive. A tail
// An input that starts with '(' is read as candump -l log lines instead.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "sortcell/canopen/protocol.hpp"
#include "sortcell/canopen/simulated_drive.hpp"
#include "sortcell/canopen/transport.hpp"

namespace sortcell::fuzz {

inline int fuzz_one_can(const std::uint8_t* data, std::size_t size) {
  namespace co = canopen;
  if (size > 0 && data[0] == '(') {
    const std::string text(as_text(data, size));
    for (std::size_t start = 0; start < text.size();) {
      std::size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      auto line = co::parse_candump_line(text.substr(start, end - start));
      if (line) {
        const std::string dump = co::to_candump(line->frame);
        require(co::parse_candump(dump).ok(), "a parsed frame prints as candump text", dump);
      }
      start = end + 1;
    }
    return 0;
  }
  co::SimulatedDrive drive(1);
  std::vector<co::Frame> out;
  double now = 0.0;
  for (std::size_t offset = 0; offset + sizeof(co::Frame) <= size; offset += sizeof(co::Frame)) {
    co::Frame frame;
    std::memcpy(&frame, data + offset, sizeof frame);
    const co::CobId cob = co::decode_cob_id(frame.can_id);
    require(cob.function != co::Function::Unknown || cob.node == 0, "unknown ids name no node");
    (void)co::decode_sdo(frame, true);
    (void)co::decode_sdo(frame, false);
    if (auto e = co::decode_emcy(frame)) (void)co::describe(*e);
    (void)co::describe(frame);
    const std::string dump = co::to_candump(frame);
    if (frame.can_dlc <= CAN_MAX_DLEN && !(frame.can_id & CAN_ERR_FLAG)) {
      auto back = co::parse_candump(dump);
      require(back.ok(), "a frame's candump form parses", dump);
      // A standard frame's id has 11 bits; SocketCAN never sets the bits above them.
      co::Frame normal = frame;
      if (!(normal.can_id & CAN_EFF_FLAG)) normal.can_id &= CAN_SFF_MASK | CAN_RTR_FLAG;
      if (!(frame.can_id & CAN_RTR_FLAG))
        require(co::operator==(*back, normal), "candump round trip", dump);
    }
    drive.on_frame(frame, now, out);
    now += 0.001;
    drive.tick(now, 0.001, out);
    if (out.size() > 4096) out.clear();
  }
  return 0;
}

}  // namespace sortcell::fuzz

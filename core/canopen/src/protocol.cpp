#include "sortcell/canopen/protocol.hpp"

#include <cctype>
#include <cstdio>
#include <cstring>

namespace sortcell::canopen {

Frame make_frame(std::uint32_t cob_id, std::initializer_list<std::uint8_t> data) {
  Frame f;
  std::memset(&f, 0, sizeof f);
  f.can_id = cob_id;
  f.can_dlc = static_cast<std::uint8_t>(data.size() > CAN_MAX_DLEN ? CAN_MAX_DLEN : data.size());
  std::size_t i = 0;
  for (std::uint8_t b : data) {
    if (i == CAN_MAX_DLEN) break;
    f.data[i++] = b;
  }
  return f;
}

bool operator==(const Frame& a, const Frame& b) {
  return a.can_id == b.can_id && a.can_dlc == b.can_dlc &&
         std::memcmp(a.data, b.data, a.can_dlc > 8 ? 8 : a.can_dlc) == 0;
}

std::string to_candump(const Frame& frame) {
  char buf[32];
  int n = (frame.can_id & CAN_EFF_FLAG)
              ? std::snprintf(buf, sizeof buf, "%08X#", frame.can_id & CAN_EFF_MASK)
              : std::snprintf(buf, sizeof buf, "%03X#", frame.can_id & CAN_SFF_MASK);
  std::string out(buf, static_cast<std::size_t>(n));
  if (frame.can_id & CAN_RTR_FLAG) return out + "R";
  for (int i = 0; i < frame.can_dlc && i < 8; ++i) {
    std::snprintf(buf, sizeof buf, "%02X", frame.data[i]);
    out += buf;
  }
  return out;
}

Result<Frame> parse_candump(std::string_view text) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  auto bad = [&](const char* why) {
    std::string m = "'";
    m.append(text);
    m += "': ";
    m += why;
    return make_error(std::move(m));
  };
  const auto hash = text.find('#');
  if (hash == std::string_view::npos || hash == 0)
    return bad("expected a CAN frame as ID#DATA (e.g. 123#DEADBEEF)");
  const auto id_text = text.substr(0, hash);
  if (id_text.size() != 3 && id_text.size() != 8)
    return bad("the id must have 3 (standard) or 8 (extended) hex digits");
  std::uint32_t id = 0;
  for (char c : id_text) {
    const int v = hex(c);
    if (v < 0) return bad("the id must be hex digits");
    id = id * 16 + static_cast<std::uint32_t>(v);
  }
  if (id_text.size() == 3 && id > CAN_SFF_MASK) return bad("a standard id is at most 7FF");
  if (id_text.size() == 8) id |= CAN_EFF_FLAG;
  Frame f = make_frame(id, {});
  auto data = text.substr(hash + 1);
  if (data == "R" || data == "r") {
    f.can_id |= CAN_RTR_FLAG;
    return f;
  }
  if (data.size() % 2 != 0 || data.size() > 16)
    return bad("expected 0 to 8 data bytes as pairs of hex digits");
  for (std::size_t i = 0; i < data.size(); i += 2) {
    const int hi = hex(data[i]), lo = hex(data[i + 1]);
    if (hi < 0 || lo < 0) return bad("the data must be hex digits");
    f.data[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  f.can_dlc = static_cast<std::uint8_t>(data.size() / 2);
  return f;
}

const char* to_string(Function function) {
  switch (function) {
    case Function::Nmt: return "NMT";
    case Function::Sync: return "SYNC";
    case Function::Emcy: return "EMCY";
    case Function::Tpdo1: return "TPDO1";
    case Function::Rpdo1: return "RPDO1";
    case Function::Tpdo2: return "TPDO2";
    case Function::Rpdo2: return "RPDO2";
    case Function::Tpdo3: return "TPDO3";
    case Function::Rpdo3: return "RPDO3";
    case Function::Tpdo4: return "TPDO4";
    case Function::Rpdo4: return "RPDO4";
    case Function::SdoTx: return "SDO-tx";
    case Function::SdoRx: return "SDO-rx";
    case Function::Heartbeat: return "heartbeat";
    case Function::Unknown: return "unknown";
  }
  return "?";
}

CobId decode_cob_id(std::uint32_t can_id) {
  if (can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) return {};
  const std::uint32_t id = can_id & CAN_SFF_MASK;
  if (id == kNmt) return {Function::Nmt, 0};
  if (id == kSync) return {Function::Sync, 0};
  const auto node = static_cast<std::uint8_t>(id & 0x7F);
  if (node == 0) return {};
  static constexpr Function by_code[16] = {
      Function::Unknown, Function::Emcy,  Function::Unknown, Function::Tpdo1,
      Function::Rpdo1,   Function::Tpdo2, Function::Rpdo2,   Function::Tpdo3,
      Function::Rpdo3,   Function::Tpdo4, Function::Rpdo4,   Function::SdoTx,
      Function::SdoRx,   Function::Unknown, Function::Heartbeat, Function::Unknown};
  return {by_code[id >> 7], by_code[id >> 7] == Function::Unknown ? std::uint8_t{0} : node};
}

const char* to_string(NmtState state) {
  switch (state) {
    case NmtState::BootUp: return "boot-up";
    case NmtState::Stopped: return "stopped";
    case NmtState::Operational: return "operational";
    case NmtState::PreOperational: return "pre-operational";
  }
  return "unknown";
}

Frame nmt(NmtCommand command, std::uint8_t node) {
  return make_frame(kNmt, {static_cast<std::uint8_t>(command), node});
}

Frame heartbeat(std::uint8_t node, NmtState state) {
  return make_frame(kHeartbeat + node, {static_cast<std::uint8_t>(state)});
}

void put_le(std::uint8_t* out, std::uint32_t value, std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i) out[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

std::uint32_t get_le(const std::uint8_t* in, std::size_t bytes) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) v |= static_cast<std::uint32_t>(in[i]) << (8 * i);
  return v;
}

namespace {
Frame sdo_frame(std::uint32_t cob, std::uint8_t command, std::uint16_t index, std::uint8_t sub,
                std::uint32_t data) {
  Frame f = make_frame(cob, {command, static_cast<std::uint8_t>(index & 0xFF),
                             static_cast<std::uint8_t>(index >> 8), sub, 0, 0, 0, 0});
  put_le(f.data + 4, data, 4);
  return f;
}
// Expedited with size indicated: n = number of bytes that do NOT hold data.
std::uint8_t expedited(std::uint8_t base, std::uint8_t size) {
  if (size < 1 || size > 4) size = 4;
  return static_cast<std::uint8_t>(base | ((4 - size) << 2) | 0x03);
}
std::uint32_t mask(std::uint32_t v, std::uint8_t size) {
  return size >= 4 ? v : v & ((1u << (8 * size)) - 1);
}
}  // namespace

Frame sdo_download(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                   std::uint8_t size) {
  return sdo_frame(kSdoRx + node, expedited(0x20, size), index, sub, mask(value, size));
}
Frame sdo_upload_request(std::uint8_t node, std::uint16_t index, std::uint8_t sub) {
  return sdo_frame(kSdoRx + node, 0x40, index, sub, 0);
}
Frame sdo_upload_response(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                          std::uint32_t value, std::uint8_t size) {
  return sdo_frame(kSdoTx + node, expedited(0x40, size), index, sub, mask(value, size));
}
Frame sdo_download_response(std::uint8_t node, std::uint16_t index, std::uint8_t sub) {
  return sdo_frame(kSdoTx + node, 0x60, index, sub, 0);
}
Frame sdo_abort(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t code,
                bool to_server) {
  return sdo_frame((to_server ? kSdoRx : kSdoTx) + node, 0x80, index, sub, code);
}

Result<Sdo> decode_sdo(const Frame& frame, bool from_server) {
  const CobId cob = decode_cob_id(frame.can_id);
  const Function want = from_server ? Function::SdoTx : Function::SdoRx;
  if (cob.function != want)
    return make_error("frame " + to_candump(frame) + " is not an " + to_string(want) + " frame");
  if (frame.can_dlc != 8)
    return make_error("SDO frame " + to_candump(frame) + " has " + std::to_string(frame.can_dlc) +
                      " data bytes; an SDO has 8");
  Sdo sdo;
  const std::uint8_t cmd = frame.data[0];
  sdo.index = static_cast<std::uint16_t>(get_le(frame.data + 1, 2));
  sdo.subindex = frame.data[3];
  sdo.value = get_le(frame.data + 4, 4);
  const std::uint8_t ccs = cmd >> 5;
  if (ccs == 4) {
    sdo.kind = Sdo::Kind::Abort;
    sdo.size = 4;
    return sdo;
  }
  auto data_size = [&](void) -> std::uint8_t {
    if ((cmd & 0x01) == 0) return 0;  // size not indicated
    return static_cast<std::uint8_t>(4 - ((cmd >> 2) & 0x03));
  };
  if (from_server) {
    if (ccs == 2) {  // upload response
      if ((cmd & 0x02) == 0)
        return make_error("SDO upload response " + to_candump(frame) +
                          " is segmented; only expedited transfers (up to 4 bytes) are supported");
      sdo.kind = Sdo::Kind::UploadResponse;
      sdo.size = data_size();
      if (sdo.size) sdo.value = mask(sdo.value, sdo.size);
      return sdo;
    }
    if (ccs == 3) {
      sdo.kind = Sdo::Kind::DownloadResponse;
      sdo.value = 0;
      return sdo;
    }
  } else {
    if (ccs == 1) {  // download request
      if ((cmd & 0x02) == 0)
        return make_error("SDO download " + to_candump(frame) +
                          " is segmented; only expedited transfers (up to 4 bytes) are supported");
      sdo.kind = Sdo::Kind::DownloadRequest;
      sdo.size = data_size();
      if (sdo.size) sdo.value = mask(sdo.value, sdo.size);
      return sdo;
    }
    if (ccs == 2) {
      sdo.kind = Sdo::Kind::UploadRequest;
      sdo.value = 0;
      return sdo;
    }
  }
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", cmd);
  return make_error("SDO frame " + to_candump(frame) + " has an unknown command specifier " + buf);
}

std::string sdo_abort_text(std::uint32_t code) {
  const char* text = "unknown abort code";
  switch (code) {
    case kAbortToggle: text = "toggle bit not alternated"; break;
    case kAbortTimeout: text = "SDO protocol timed out"; break;
    case kAbortCommand: text = "command specifier not valid or unknown"; break;
    case 0x06010000: text = "unsupported access to an object"; break;
    case 0x06010001: text = "attempt to read a write-only object"; break;
    case kAbortReadOnly: text = "attempt to write a read-only object"; break;
    case kAbortNoObject: text = "object does not exist in the object dictionary"; break;
    case 0x06040041: text = "object cannot be mapped to the PDO"; break;
    case kAbortLength: text = "data type does not match, length of service parameter does not match"; break;
    case kAbortNoSubindex: text = "sub-index does not exist"; break;
    case kAbortRange: text = "invalid value for parameter"; break;
    case 0x06090031: text = "value of parameter written too high"; break;
    case 0x06090032: text = "value of parameter written too low"; break;
    case kAbortGeneral: text = "general error"; break;
    case 0x08000020: text = "data cannot be transferred or stored to the application"; break;
    case 0x08000021: text = "data cannot be transferred because of local control"; break;
    case kAbortState: text = "data cannot be transferred because of the present device state"; break;
    default: break;
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", code);
  return std::string(buf) + " (" + text + ")";
}

Frame emcy(std::uint8_t node, std::uint16_t code, std::uint8_t error_register) {
  return make_frame(kEmcy + node, {static_cast<std::uint8_t>(code & 0xFF),
                                   static_cast<std::uint8_t>(code >> 8), error_register, 0, 0, 0,
                                   0, 0});
}

Result<Emergency> decode_emcy(const Frame& frame) {
  if (decode_cob_id(frame.can_id).function != Function::Emcy)
    return make_error("frame " + to_candump(frame) + " is not an EMCY frame");
  if (frame.can_dlc != 8)
    return make_error("EMCY frame " + to_candump(frame) + " has " +
                      std::to_string(frame.can_dlc) + " data bytes; an EMCY has 8");
  Emergency e;
  e.code = static_cast<std::uint16_t>(get_le(frame.data, 2));
  e.error_register = frame.data[2];
  for (int i = 0; i < 5; ++i) e.vendor[static_cast<std::size_t>(i)] = frame.data[3 + i];
  return e;
}

std::string describe(const Emergency& e) {
  const char* text = "device specific error";
  switch (e.code) {
    case kEmcyNone: text = "error reset or no error"; break;
    case kEmcyOverCurrent: text = "continuous over-current"; break;
    case kEmcyOverTemperature: text = "drive over-temperature"; break;
    case kEmcyHeartbeat: text = "life guard or heartbeat error"; break;
    case kEmcyBusOff: text = "recovered from bus off"; break;
    case 0x8120: text = "CAN in error passive mode"; break;
    case 0x8110: text = "CAN overrun (objects lost)"; break;
    case kEmcyPdoLength: text = "PDO not processed due to length error"; break;
    case kEmcyFollowing: text = "following error"; break;
    case 0x7305: text = "incremental sensor 1 fault"; break;
    default:
      switch (e.code >> 12) {
        case 0x1: text = "generic error"; break;
        case 0x2: text = "current"; break;
        case 0x3: text = "voltage"; break;
        case 0x4: text = "temperature"; break;
        case 0x5: text = "device hardware"; break;
        case 0x6: text = "device software"; break;
        case 0x7: text = "additional modules"; break;
        case 0x8: text = "monitoring"; break;
        case 0x9: text = "external error"; break;
        default: break;
      }
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04X", e.code);
  return std::string(buf) + " " + text;
}

std::string describe(const Frame& frame) {
  const CobId cob = decode_cob_id(frame.can_id);
  std::string out = to_candump(frame) + " (" + to_string(cob.function);
  if (cob.node) out += " node " + std::to_string(cob.node);
  return out + ")";
}

}  // namespace sortcell::canopen

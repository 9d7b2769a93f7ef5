// CANopen (CiA 301) codec: frames, COB-IDs, NMT, SDO expedited transfers and
// aborts, heartbeat, EMCY, and little-endian PDO packing. Pure functions: no I/O.
#pragma once

#include <linux/can.h>

#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

#include "sortcell/result.hpp"

namespace sortcell::canopen {

using Frame = ::can_frame;  // the 16-byte SocketCAN frame

Frame make_frame(std::uint32_t cob_id, std::initializer_list<std::uint8_t> data);
bool operator==(const Frame& a, const Frame& b);  // id, length and the used data bytes

// candump's compact form "123#DEADBEEF" (11-bit ids as 3 hex digits).
std::string to_candump(const Frame& frame);
Result<Frame> parse_candump(std::string_view text);

// ----- COB-IDs of the predefined connection set -----

enum class Function { Nmt, Sync, Emcy, Tpdo1, Rpdo1, Tpdo2, Rpdo2, Tpdo3, Rpdo3, Tpdo4, Rpdo4,
                      SdoTx, SdoRx, Heartbeat, Unknown };
const char* to_string(Function function);

inline constexpr std::uint32_t kNmt = 0x000, kSync = 0x080, kEmcy = 0x080, kTpdo1 = 0x180,
                               kRpdo1 = 0x200, kSdoTx = 0x580, kSdoRx = 0x600,
                               kHeartbeat = 0x700;

struct CobId {
  Function function = Function::Unknown;
  std::uint8_t node = 0;  // 0 for broadcasts (NMT, SYNC)
};
CobId decode_cob_id(std::uint32_t can_id);

// ----- NMT and heartbeat -----

enum class NmtCommand : std::uint8_t { Start = 0x01, Stop = 0x02, EnterPreOperational = 0x80,
                                       ResetNode = 0x81, ResetCommunication = 0x82 };
enum class NmtState : std::uint8_t { BootUp = 0x00, Stopped = 0x04, Operational = 0x05,
                                     PreOperational = 0x7F };
const char* to_string(NmtState state);

Frame nmt(NmtCommand command, std::uint8_t node);  // node 0: every node
Frame heartbeat(std::uint8_t node, NmtState state);

// ----- SDO (expedited only; segmented transfers are refused with an abort) -----

struct Sdo {
  enum class Kind { UploadRequest, UploadResponse, DownloadRequest, DownloadResponse, Abort };
  Kind kind = Kind::UploadRequest;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint32_t value = 0;  // data (upload response, download request) or abort code
  std::uint8_t size = 0;    // data bytes 1..4, 0 when unspecified
};

// Client (master) to server (drive): COB-ID 0x600 + node.
Frame sdo_download(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                   std::uint8_t size);
Frame sdo_upload_request(std::uint8_t node, std::uint16_t index, std::uint8_t sub);
// Server to client: COB-ID 0x580 + node.
Frame sdo_upload_response(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                          std::uint32_t value, std::uint8_t size);
Frame sdo_download_response(std::uint8_t node, std::uint16_t index, std::uint8_t sub);
// `to_server`: the client aborts (0x600 + node), else the server does (0x580 + node).
Frame sdo_abort(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t code,
                bool to_server);

// Decodes an SDO frame; `from_server` says which direction it travelled.
Result<Sdo> decode_sdo(const Frame& frame, bool from_server);

// Abort codes used here (CiA 301 table 22).
inline constexpr std::uint32_t kAbortToggle = 0x05030000, kAbortTimeout = 0x05040000,
                               kAbortCommand = 0x05040001, kAbortReadOnly = 0x06010002,
                               kAbortNoObject = 0x06020000, kAbortLength = 0x06070010,
                               kAbortNoSubindex = 0x06090011, kAbortRange = 0x06090030,
                               kAbortGeneral = 0x08000000, kAbortState = 0x08000022;
std::string sdo_abort_text(std::uint32_t code);

// ----- EMCY -----

struct Emergency {
  std::uint16_t code = 0;       // 0x0000: error reset / no error
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> vendor{};
};
Frame emcy(std::uint8_t node, std::uint16_t code, std::uint8_t error_register);
Result<Emergency> decode_emcy(const Frame& frame);
std::string describe(const Emergency& emergency);  // "0x8611 following error"

// EMCY codes used here (CiA 301 / CiA 402).
inline constexpr std::uint16_t kEmcyNone = 0x0000, kEmcyGeneric = 0x1000,
                               kEmcyOverCurrent = 0x2310, kEmcyOverTemperature = 0x4310,
                               kEmcyHeartbeat = 0x8130, kEmcyBusOff = 0x8140,
                               kEmcyPdoLength = 0x8210, kEmcyFollowing = 0x8611;

// ----- little-endian packing for SDO values and PDOs -----

void put_le(std::uint8_t* out, std::uint32_t value, std::size_t bytes);
std::uint32_t get_le(const std::uint8_t* in, std::size_t bytes);
inline std::int32_t as_signed(std::uint32_t v) { return static_cast<std::int32_t>(v); }

// ----- a frame read back from the bus, ready for a user message -----
std::string describe(const Frame& frame);  // "SdoTx node 3 [8] 43 64 60 00 ..."

}  // namespace sortcell::canopen

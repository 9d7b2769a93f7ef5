#include <doctest/doctest.h>

#include "sortcell/canopen/fault_injection.hpp"
#include "sortcell/canopen/protocol.hpp"

using namespace sortcell::canopen;

TEST_CASE("candump text round-trips standard, extended and RTR frames") {
  const Frame f = make_frame(0x601, {0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0});
  CHECK(to_candump(f) == "601#4041600000000000");
  auto back = parse_candump("601#4041600000000000");
  REQUIRE(back.ok());
  CHECK(*back == f);
  auto ext = parse_candump("1F334455#1122");
  REQUIRE(ext.ok());
  CHECK((ext->can_id & CAN_EFF_FLAG));
  CHECK(to_candump(*ext) == "1F334455#1122");
  auto rtr = parse_candump("123#R");
  REQUIRE(rtr.ok());
  CHECK((rtr->can_id & CAN_RTR_FLAG));
  CHECK_FALSE(parse_candump("12#00").ok());
  CHECK_FALSE(parse_candump("800#00").ok());
  CHECK_FALSE(parse_candump("123#0").ok());
  CHECK_FALSE(parse_candump("123#001122334455667788").ok());
  CHECK(parse_candump("1x3#00").message().find("hex digits") != std::string::npos);
}

TEST_CASE("COB-IDs decode to function and node") {
  CHECK(decode_cob_id(0x000).function == Function::Nmt);
  CHECK(decode_cob_id(0x080).function == Function::Sync);
  CHECK(decode_cob_id(0x085).function == Function::Emcy);
  CHECK(decode_cob_id(0x085).node == 5);
  CHECK(decode_cob_id(0x183).function == Function::Tpdo1);
  CHECK(decode_cob_id(0x203).function == Function::Rpdo1);
  CHECK(decode_cob_id(0x5FF).function == Function::SdoTx);
  CHECK(decode_cob_id(0x5FF).node == 127);
  CHECK(decode_cob_id(0x601).function == Function::SdoRx);
  CHECK(decode_cob_id(0x701).function == Function::Heartbeat);
  CHECK(decode_cob_id(0x77F).function == Function::Heartbeat);
  CHECK(decode_cob_id(0x100).function == Function::Unknown);  // TIME is not used here
  CHECK(decode_cob_id(0x7FF | CAN_EFF_FLAG).function == Function::Unknown);
}

TEST_CASE("NMT and heartbeat frames follow CiA 301") {
  CHECK(to_candump(nmt(NmtCommand::Start, 0)) == "000#0100");
  CHECK(to_candump(nmt(NmtCommand::ResetNode, 3)) == "000#8103");
  CHECK(to_candump(heartbeat(4, NmtState::Operational)) == "704#05");
  CHECK(to_candump(heartbeat(4, NmtState::BootUp)) == "704#00");
}

TEST_CASE("SDO expedited download, upload and abort encode and decode") {
  // Write 0x6060:00 = 1 (one byte): command 0x2F.
  Frame w = sdo_download(2, 0x6060, 0, 1, 1);
  CHECK(to_candump(w) == "602#2F60600001000000");
  auto d = decode_sdo(w, false);
  REQUIRE(d.ok());
  CHECK(d->kind == Sdo::Kind::DownloadRequest);
  CHECK(d->index == 0x6060);
  CHECK(d->size == 1);
  CHECK(d->value == 1);
  // 4-byte write of a negative target: command 0x23.
  Frame t = sdo_download(2, 0x607A, 0, static_cast<std::uint32_t>(-1000), 4);
  CHECK(t.data[0] == 0x23);
  CHECK(as_signed(decode_sdo(t, false)->value) == -1000);
  // Upload of the statusword: request 0x40, response 0x4B (2 bytes).
  CHECK(to_candump(sdo_upload_request(2, 0x6041, 0)) == "602#4041600000000000");
  Frame r = sdo_upload_response(2, 0x6041, 0, 0x0237, 2);
  CHECK(r.data[0] == 0x4B);
  auto u = decode_sdo(r, true);
  REQUIRE(u.ok());
  CHECK(u->kind == Sdo::Kind::UploadResponse);
  CHECK(u->value == 0x0237);
  CHECK(u->size == 2);
  CHECK(decode_sdo(sdo_download_response(2, 0x6040, 0), true)->kind == Sdo::Kind::DownloadResponse);
  // Abort with its code.
  Frame a = sdo_abort(2, 0x6099, 0, kAbortNoObject, false);
  CHECK(to_candump(a) == "582#8099600000000206");
  auto ab = decode_sdo(a, true);
  REQUIRE(ab.ok());
  CHECK(ab->kind == Sdo::Kind::Abort);
  CHECK(ab->value == kAbortNoObject);
  CHECK(sdo_abort_text(kAbortNoObject).find("does not exist") != std::string::npos);
}

TEST_CASE("malformed SDO frames are refused with a reason") {
  Frame shortf = make_frame(0x582, {0x43, 0x41, 0x60});
  auto r = decode_sdo(shortf, true);
  REQUIRE_FALSE(r.ok());
  CHECK(r.message().find("8") != std::string::npos);
  CHECK_FALSE(decode_sdo(sdo_upload_request(2, 0x6041, 0), true).ok());  // wrong direction
  Frame segmented = make_frame(0x582, {0x41, 0x08, 0x10, 0x00, 0x20, 0, 0, 0});
  CHECK(decode_sdo(segmented, true).message().find("segmented") != std::string::npos);
  Frame unknown = make_frame(0x582, {0xE0, 0, 0, 0, 0, 0, 0, 0});
  CHECK(decode_sdo(unknown, true).message().find("command specifier") != std::string::npos);
}

TEST_CASE("EMCY decodes code, register and describes the class") {
  Frame f = emcy(3, kEmcyFollowing, 0x21);
  CHECK(to_candump(f) == "083#1186210000000000");
  auto e = decode_emcy(f);
  REQUIRE(e.ok());
  CHECK(e->code == 0x8611);
  CHECK(e->error_register == 0x21);
  CHECK(describe(*e).find("following error") != std::string::npos);
  CHECK(describe(Emergency{0x3210, 0, {}}).find("voltage") != std::string::npos);
  CHECK_FALSE(decode_emcy(make_frame(0x083, {0x11, 0x86})).ok());
}

TEST_CASE("little-endian packing") {
  std::uint8_t buf[4] = {};
  put_le(buf, 0x12345678, 4);
  CHECK(buf[0] == 0x78);
  CHECK(buf[3] == 0x12);
  CHECK(get_le(buf, 2) == 0x5678);
  CHECK(get_le(buf, 4) == 0x12345678);
}

TEST_CASE("injected fault lists parse and name bad entries") {
  auto ok = parse_injected_faults(
      YAML::Load("[{kind: error, joint: j2, at_command: 2, code: 0x2310}, {kind: emergency_stop, at_time: 1.5}]"),
      "faults");
  REQUIRE(ok.ok());
  REQUIRE(ok->size() == 2);
  CHECK((*ok)[0].kind == InjectedFault::Kind::Error);
  CHECK((*ok)[0].code == 0x2310);
  CHECK((*ok)[0].due(2, 0.0));
  CHECK_FALSE((*ok)[0].due(1, 99.0));
  CHECK((*ok)[1].whole_bus());
  CHECK((*ok)[1].due(1, 1.5));
  auto bad = parse_injected_faults(YAML::Load("- {kind: melt, joint: j1}"), "faults");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.message().find("line 1") != std::string::npos);
  CHECK(bad.message().find("melt") != std::string::npos);
  CHECK_FALSE(parse_injected_faults(YAML::Load("[{kind: silent}]"), "faults").ok());
  CHECK_FALSE(parse_injected_faults(YAML::Load("[{kind: error, joint: a, at_time: 1, at_command: 1}]"), "f").ok());
  CHECK_FALSE(parse_injected_faults(YAML::Load("{kind: error}"), "f").ok());
}

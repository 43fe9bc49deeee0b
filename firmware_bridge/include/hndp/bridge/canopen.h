// CANopen (CiA 301) on the wire: COB-IDs, NMT, SDO expedited transfers,
// heartbeat and EMCY, as used by the master and the simulated drive.
// Pure functions on CanFrame: no allocation, no OS calls.
#pragma once

#include <cstdint>

#include "hndp/bridge/can_frame.h"

namespace hndp::bridge::canopen {

// Predefined connection set (11-bit COB-ID = function code + node id).
inline constexpr uint32_t kNmt = 0x000;
inline constexpr uint32_t kSync = 0x080;
inline constexpr uint32_t kEmcyBase = 0x080;   // + node
inline constexpr uint32_t kTpdo1Base = 0x180;  // drive -> master
inline constexpr uint32_t kRpdo1Base = 0x200;  // master -> drive
inline constexpr uint32_t kSdoTxBase = 0x580;  // server (drive) -> client
inline constexpr uint32_t kSdoRxBase = 0x600;  // client -> server (drive)
inline constexpr uint32_t kHeartbeatBase = 0x700;

// NMT command specifiers (frame 000#<cs><node>; node 0 = all).
enum class NmtCommand : uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};
// NMT states as sent in heartbeat / boot-up (0x700+id).
enum class NmtState : uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};
const char* NmtStateName(uint8_t state);

CanFrame NmtFrame(NmtCommand cs, uint8_t node);
CanFrame SyncFrame();

// SDO expedited transfer (<= 4 bytes). Byte 0 command specifiers:
// download 0x2F/0x2B/0x27/0x23 (1..4 bytes), response 0x60;
// upload request 0x40, response 0x4F/0x4B/0x47/0x43; abort 0x80.
CanFrame SdoDownloadRequest(uint8_t node, uint16_t index, uint8_t sub, uint32_t value, int bytes);
CanFrame SdoUploadRequest(uint8_t node, uint16_t index, uint8_t sub);
// Server (drive) side: acknowledge a download; answer an upload with `bytes`
// (1..4) of `value`, size indicated, unused bytes zero.
CanFrame SdoDownloadResponse(uint8_t node, uint16_t index, uint8_t sub);
CanFrame SdoUploadResponse(uint8_t node, uint16_t index, uint8_t sub, uint32_t value, int bytes);
CanFrame SdoAbort(uint32_t cob_id, uint16_t index, uint8_t sub, uint32_t code);

enum class SdoReplyKind { kNotSdo, kDownloadOk, kUploadOk, kAbort, kUnexpected };
struct SdoReply {
  SdoReplyKind kind = SdoReplyKind::kNotSdo;
  uint16_t index = 0;
  uint8_t sub = 0;
  uint32_t value = 0;  // upload data (little-endian, zero-extended) or abort code
  int bytes = 0;       // upload: data size (0 = not indicated)
};
// Parses a server->client frame of `node`; kNotSdo if it is not 0x580+node.
SdoReply ParseSdoReply(const CanFrame& f, uint8_t node);

// CiA 301 abort codes, e.g. 0x06020000 -> "object does not exist in the object dictionary".
const char* SdoAbortText(uint32_t code);

// SDO abort codes used by the simulated drive (and recognised by the master).
inline constexpr uint32_t kAbortToggle = 0x05030000;
inline constexpr uint32_t kAbortTimeout = 0x05040000;
inline constexpr uint32_t kAbortCommand = 0x05040001;
inline constexpr uint32_t kAbortUnsupported = 0x06010000;
inline constexpr uint32_t kAbortWriteOnly = 0x06010001;
inline constexpr uint32_t kAbortReadOnly = 0x06010002;
inline constexpr uint32_t kAbortNoObject = 0x06020000;
inline constexpr uint32_t kAbortNotMappable = 0x06040041;
inline constexpr uint32_t kAbortMappingLength = 0x06040042;
inline constexpr uint32_t kAbortLength = 0x06070010;
inline constexpr uint32_t kAbortNoSubindex = 0x06090011;
inline constexpr uint32_t kAbortValueRange = 0x06090030;
inline constexpr uint32_t kAbortGeneral = 0x08000000;
inline constexpr uint32_t kAbortDeviceState = 0x08000022;

// EMCY (0x80+id): error code u16, error register u8 (0x1001), 5 vendor bytes.
struct Emcy {
  uint8_t node = 0;
  uint16_t code = 0;
  uint8_t error_register = 0;
  uint8_t vendor[5] = {};
};
CanFrame EmcyFrame(const Emcy& e);
bool ParseEmcy(const CanFrame& f, Emcy* out);  // false if not an EMCY frame
// CiA 301/402 error code classes, e.g. 0x8611 -> "following error", 0x2310 -> "continuous over
// current".
const char* EmcyText(uint16_t code);

// EMCY codes the simulated drive raises.
inline constexpr uint16_t kEmcyErrorReset = 0x0000;
inline constexpr uint16_t kEmcyOverCurrent = 0x2310;
inline constexpr uint16_t kEmcyDcOverVoltage = 0x3210;
inline constexpr uint16_t kEmcyTemperature = 0x4310;
inline constexpr uint16_t kEmcyHeartbeat = 0x8130;
inline constexpr uint16_t kEmcyFollowingError = 0x8611;

}  // namespace hndp::bridge::canopen

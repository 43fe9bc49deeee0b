#include "hndp/bridge/canopen.h"

namespace hndp::bridge::canopen {

const char* NmtStateName(uint8_t state) {
  switch (state) {
    case 0x00:
      return "boot-up";
    case 0x04:
      return "stopped";
    case 0x05:
      return "operational";
    case 0x7F:
      return "pre-operational";
  }
  return "unknown NMT state";
}

CanFrame NmtFrame(NmtCommand cs, uint8_t node) {
  const uint8_t d[2] = {static_cast<uint8_t>(cs), node};
  return CanFrame::Classic(kNmt, d, 2);
}

CanFrame SyncFrame() { return CanFrame::Classic(kSync, nullptr, 0); }

namespace {

// Every SDO frame is 8 bytes: command specifier, index (LE), sub-index, data.
CanFrame SdoFrame(uint32_t cob_id, uint8_t cs, uint16_t index, uint8_t sub) {
  CanFrame f;
  f.id = cob_id;
  f.len = 8;
  f.data[0] = cs;
  PutU16(f.data + 1, index);
  f.data[3] = sub;
  return f;
}

// Expedited, size indicated: n = 4 - bytes unused (bits 3-2), e = 1, s = 1.
CanFrame SdoExpedited(uint32_t cob_id, uint8_t cs_base, uint16_t index, uint8_t sub, uint32_t value,
                      int bytes) {
  CanFrame f =
      SdoFrame(cob_id, static_cast<uint8_t>(cs_base | ((4 - bytes) << 2) | 0x03), index, sub);
  for (int i = 0; i < bytes; ++i) f.data[4 + i] = static_cast<uint8_t>(value >> (8 * i));
  return f;
}

}  // namespace

CanFrame SdoDownloadRequest(uint8_t node, uint16_t index, uint8_t sub, uint32_t value, int bytes) {
  return SdoExpedited(kSdoRxBase + node, 0x20, index, sub, value, bytes);  // ccs = 1
}

CanFrame SdoUploadRequest(uint8_t node, uint16_t index, uint8_t sub) {
  return SdoFrame(kSdoRxBase + node, 0x40, index, sub);  // ccs = 2
}

CanFrame SdoDownloadResponse(uint8_t node, uint16_t index, uint8_t sub) {
  return SdoFrame(kSdoTxBase + node, 0x60, index, sub);  // scs = 3
}

CanFrame SdoUploadResponse(uint8_t node, uint16_t index, uint8_t sub, uint32_t value, int bytes) {
  return SdoExpedited(kSdoTxBase + node, 0x40, index, sub, value, bytes);  // scs = 2
}

CanFrame SdoAbort(uint32_t cob_id, uint16_t index, uint8_t sub, uint32_t code) {
  CanFrame f = SdoFrame(cob_id, 0x80, index, sub);
  PutU32(f.data + 4, code);
  return f;
}

SdoReply ParseSdoReply(const CanFrame& f, uint8_t node) {
  SdoReply r;
  if (f.error() || f.extended() || f.id != kSdoTxBase + node) return r;
  if (f.len < 8) {
    r.kind = SdoReplyKind::kUnexpected;
    return r;
  }
  r.index = GetU16(f.data + 1);
  r.sub = f.data[3];
  const uint8_t cs = f.data[0];
  const uint8_t scs = cs >> 5;
  if (cs == 0x80) {
    r.kind = SdoReplyKind::kAbort;
    r.value = GetU32(f.data + 4);
  } else if (scs == 3) {
    r.kind = SdoReplyKind::kDownloadOk;
  } else if (scs == 2 && (cs & 0x02)) {  // expedited upload response
    r.kind = SdoReplyKind::kUploadOk;
    r.bytes = (cs & 0x01) ? 4 - ((cs >> 2) & 0x03) : 0;
    const int n = r.bytes ? r.bytes : 4;
    for (int i = 0; i < n; ++i) r.value |= static_cast<uint32_t>(f.data[4 + i]) << (8 * i);
  } else {
    r.kind = SdoReplyKind::kUnexpected;  // e.g. segmented upload: not supported by this master
  }
  return r;
}

const char* SdoAbortText(uint32_t code) {
  switch (code) {
    case 0x05030000:
      return "toggle bit not alternated";
    case 0x05040000:
      return "SDO protocol timed out";
    case 0x05040001:
      return "client/server command specifier not valid or unknown";
    case 0x05040005:
      return "out of memory";
    case 0x06010000:
      return "unsupported access to an object";
    case 0x06010001:
      return "attempt to read a write only object";
    case 0x06010002:
      return "attempt to write a read only object";
    case 0x06020000:
      return "object does not exist in the object dictionary";
    case 0x06040041:
      return "object cannot be mapped to the PDO";
    case 0x06040042:
      return "number and length of objects to be mapped would exceed PDO length";
    case 0x06040043:
      return "general parameter incompatibility";
    case 0x06060000:
      return "access failed due to a hardware error";
    case 0x06070010:
      return "data type does not match, length of service parameter does not match";
    case 0x06070012:
      return "data type does not match, length of service parameter too high";
    case 0x06070013:
      return "data type does not match, length of service parameter too low";
    case 0x06090011:
      return "sub-index does not exist";
    case 0x06090030:
      return "invalid value for parameter (download only)";
    case 0x06090031:
      return "value of parameter written too high";
    case 0x06090032:
      return "value of parameter written too low";
    case 0x08000000:
      return "general error";
    case 0x08000020:
      return "data cannot be transferred or stored to the application";
    case 0x08000021:
      return "data cannot be transferred because of local control";
    case 0x08000022:
      return "data cannot be transferred because of the present device state";
  }
  return "unknown abort code";
}

CanFrame EmcyFrame(const Emcy& e) {
  CanFrame f;
  f.id = kEmcyBase + e.node;
  f.len = 8;
  PutU16(f.data, e.code);
  f.data[2] = e.error_register;
  for (int i = 0; i < 5; ++i) f.data[3 + i] = e.vendor[i];
  return f;
}

bool ParseEmcy(const CanFrame& f, Emcy* out) {
  if (f.error() || f.extended() || f.id <= kEmcyBase || f.id > kEmcyBase + 127 || f.len < 3)
    return false;
  out->node = static_cast<uint8_t>(f.id - kEmcyBase);
  out->code = GetU16(f.data);
  out->error_register = f.data[2];
  for (int i = 0; i < 5; ++i) out->vendor[i] = (3 + i < f.len) ? f.data[3 + i] : 0;
  return true;
}

const char* EmcyText(uint16_t code) {
  switch (code) {
    case 0x0000:
      return "error reset or no error";
    case 0x2310:
      return "continuous over current";
    case 0x3210:
      return "DC link over voltage";
    case 0x3220:
      return "DC link under voltage";
    case 0x4310:
      return "drive temperature too high";
    case 0x5000:
      return "device hardware";
    case 0x7305:
      return "incremental sensor 1 fault";
    case 0x8110:
      return "CAN overrun (objects lost)";
    case 0x8120:
      return "CAN in error passive mode";
    case 0x8130:
      return "life guard error or heartbeat error";
    case 0x8140:
      return "recovered from bus off";
    case 0x8611:
      return "following error";
    case 0xFF00:
      return "manufacturer specific";
  }
  switch (code & 0xF000) {
    case 0x1000:
      return "generic error";
    case 0x2000:
      return "current";
    case 0x3000:
      return "voltage";
    case 0x4000:
      return "temperature";
    case 0x5000:
      return "device hardware";
    case 0x6000:
      return "device software";
    case 0x7000:
      return "additional modules";
    case 0x8000:
      return "monitoring";
    case 0x9000:
      return "external error";
    case 0xF000:
      return "additional functions";
  }
  return "unknown error code";
}

}  // namespace hndp::bridge::canopen

#include "hndp/bridge/master.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hndp/bridge/bus_load.h"
#include "hndp/bridge/canopen.h"

namespace hndp::bridge {

using namespace canopen;
using cia402::State;

CanopenMaster::CanopenMaster(CanEndpoint& port, Clock& clock, const BusConfig& config,
                             const JointLimits* limits, double rate_hz)
    : port_(port), clock_(clock), cfg_(config), period_(1.0 / rate_hz) {
  std::memset(node_joint_, -1, sizeof node_joint_);
  for (int j = 0; j < cfg_.joints; ++j) {
    limits_[j] = limits[j];
    node_joint_[cfg_.joint[j].node_id] = static_cast<int8_t>(j);
    guard_[j].Configure(cfg_.joint[j], limits_[j], period_);
  }
}

void CanopenMaster::Fail(FaultCause cause, int joint, const char* fmt, ...) {
  if (faulted()) return;  // keep the first cause: later ones are usually consequences
  fault_.cause = cause;
  fault_.joint = joint;
  fault_.node = joint >= 0 ? cfg_.joint[joint].node_id : 0;
  fault_.cycle = cycles_;
  int n = 0;
  if (joint >= 0)
    n = std::snprintf(fault_.message, sizeof fault_.message, "node %u (%s): ", fault_.node,
                      cfg_.joint[joint].name);
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(fault_.message + n, sizeof fault_.message - static_cast<size_t>(n), fmt, ap);
  va_end(ap);
}

bool CanopenMaster::Send(const CanFrame& f) {
  const TxStatus s = port_.Send(f);
  switch (s) {
    case TxStatus::kSent:
    case TxStatus::kQueued:
      return true;
    case TxStatus::kDropped:
      ++warnings_;
      return true;  // policy of the transport (newest wins); the next cycle resends anyway
    case TxStatus::kBusOff:
      Fail(FaultCause::kBusOff, -1,
           "CAN controller is bus-off (frame 0x%03X not sent); "
           "check wiring/termination, then restart the interface (ip link set can0 type can "
           "restart-ms 100)",
           f.id);
      return false;
    case TxStatus::kError:
      Fail(FaultCause::kTxFailure, -1, "transport refused frame 0x%03X", f.id);
      return false;
  }
  return false;
}

// SDO client -----------------------------------------------------------------

// Waits for the drive's reply on index:sub, handling every other frame that
// arrives meanwhile (heartbeats, EMCY); stale replies to earlier requests are
// skipped. False (a kSdoTimeout fault) if none came within sdo_timeout_ms.
bool CanopenMaster::AwaitSdoReply(int j, uint16_t index, uint8_t sub, const char* doing,
                                  SdoReply* reply, CanFrame* frame) {
  const uint8_t node = cfg_.joint[j].node_id;
  const int64_t deadline = clock_.Now() + cfg_.sdo_timeout_ms * kNsPerMs;
  while (port_.Receive(frame, deadline, clock_)) {
    *reply = ParseSdoReply(*frame, node);
    if (reply->kind == SdoReplyKind::kNotSdo) {
      Handle(*frame);
      continue;
    }
    if (reply->index == index && reply->sub == sub) return true;
  }
  Fail(FaultCause::kSdoTimeout, j, "no SDO reply within %u ms %s 0x%04X:%02X", cfg_.sdo_timeout_ms,
       doing, index, sub);
  return false;
}

bool CanopenMaster::SdoWrite(int j, uint16_t index, uint8_t sub, uint32_t value, int bytes) {
  if (!Send(SdoDownloadRequest(cfg_.joint[j].node_id, index, sub, value, bytes))) return false;
  SdoReply r;
  CanFrame f;
  if (!AwaitSdoReply(j, index, sub, "writing", &r, &f)) return false;
  if (r.kind == SdoReplyKind::kDownloadOk) return true;
  if (r.kind == SdoReplyKind::kAbort) {
    Fail(FaultCause::kSdoAbort, j, "SDO write 0x%04X:%02X = 0x%X aborted: 0x%08X %s", index, sub,
         value, r.value, SdoAbortText(r.value));
    fault_.sdo_abort = r.value;
    return false;
  }
  Fail(FaultCause::kSdoAbort, j, "SDO write 0x%04X:%02X: unexpected reply 0x%02X", index, sub,
       f.data[0]);
  return false;
}

bool CanopenMaster::SdoRead(int j, uint16_t index, uint8_t sub, uint32_t* value) {
  if (!Send(SdoUploadRequest(cfg_.joint[j].node_id, index, sub))) return false;
  SdoReply r;
  CanFrame f;
  if (!AwaitSdoReply(j, index, sub, "reading", &r, &f)) return false;
  if (r.kind == SdoReplyKind::kUploadOk) {
    *value = r.value;
    return true;
  }
  if (r.kind == SdoReplyKind::kAbort) {
    Fail(FaultCause::kSdoAbort, j, "SDO read 0x%04X:%02X aborted: 0x%08X %s", index, sub, r.value,
         SdoAbortText(r.value));
    fault_.sdo_abort = r.value;
    return false;
  }
  Fail(FaultCause::kSdoAbort, j,
       "SDO read 0x%04X:%02X: unexpected reply 0x%02X (segmented "
       "transfers are not supported)",
       index, sub, f.data[0]);
  return false;
}

// Bring-up -------------------------------------------------------------------

bool CanopenMaster::WaitBootUp(int j, int64_t deadline) {
  const uint8_t node = cfg_.joint[j].node_id;
  CanFrame f;
  while (port_.Receive(&f, deadline, clock_)) {
    if (!f.error() && f.id == kHeartbeatBase + node && f.len >= 1 && f.data[0] == 0x00) return true;
    Handle(f);
    if (faulted()) return false;
  }
  Fail(FaultCause::kBootTimeout, j,
       "no boot-up message (0x%03X#00) within %u ms after NMT reset "
       "communication; is the drive powered and set to node id %u?",
       kHeartbeatBase + node, cfg_.boot_timeout_ms, node);
  return false;
}

bool CanopenMaster::ConfigurePdo(int j, uint16_t comm, uint16_t map, uint32_t cob,
                                 const uint32_t* entries, int n) {
  // CiA 301 procedure: invalidate, clear mapping, write entries, set count, validate.
  if (!SdoWrite(j, comm, 1, cob | 0x80000000u, 4)) return false;
  if (!SdoWrite(j, map, 0, 0, 1)) return false;
  for (int i = 0; i < n; ++i)
    if (!SdoWrite(j, map, static_cast<uint8_t>(i + 1), entries[i], 4)) return false;
  if (!SdoWrite(j, map, 0, static_cast<uint32_t>(n), 1)) return false;
  if (!SdoWrite(j, comm, 2, 1, 1)) return false;  // synchronous, every SYNC
  return SdoWrite(j, comm, 1, cob, 4);
}

bool CanopenMaster::Expect(int j, uint16_t cw, State want) {
  if (!SdoWrite(j, cia402::kControlword, 0, cw, 2)) return false;
  uint32_t sw = 0;
  if (!SdoRead(j, cia402::kStatusword, 0, &sw)) return false;
  status_[j] = static_cast<uint16_t>(sw);
  const State got = cia402::DecodeStatusword(static_cast<uint16_t>(sw));
  if (got != want) {
    Fail(FaultCause::kStateMachine, j,
         "controlword 0x%04X should give '%s' but statusword is 0x%04X ('%s')", cw,
         cia402::StateName(want), sw, cia402::StateName(got));
    return false;
  }
  return true;
}

static void InterpolationPeriod(double period, uint8_t* value, int8_t* exponent) {
  // 0x60C2: period = value * 10^exponent s; pick the finest exact (or closest) encoding.
  for (int e = -3; e >= -6; --e) {
    const double v = period / std::pow(10.0, e);
    if (v > 255.5) break;
    *value = static_cast<uint8_t>(std::lround(v));
    *exponent = static_cast<int8_t>(e);
    if (std::fabs(v - std::round(v)) < 1e-6) return;
  }
}

bool CanopenMaster::BringUpNode(int j) {
  const uint8_t node = cfg_.joint[j].node_id;
  // Boot-up may already be queued from power-on; drop old traffic first.
  CanFrame f;
  while (port_.Receive(&f, clock_.Now(), clock_)) Handle(f);
  if (faulted()) return false;
  if (!Send(NmtFrame(NmtCommand::kResetCommunication, node))) return false;
  if (!WaitBootUp(j, clock_.Now() + cfg_.boot_timeout_ms * kNsPerMs)) return false;

  uint32_t v = 0;
  if (!SdoRead(j, cia402::kDeviceType, 0, &v)) return false;
  if ((v & 0xFFFF) != 0x0192) {
    Fail(FaultCause::kWrongDevice, j,
         "0x1000 device type is 0x%08X, not a CiA 402 drive (profile 0x0192)", v);
    return false;
  }
  if (!SdoRead(j, cia402::kStatusword, 0, &v)) return false;
  if (cia402::DecodeStatusword(static_cast<uint16_t>(v)) == State::kFault) {
    uint32_t code = 0;
    SdoRead(j, cia402::kErrorCode, 0, &code);
    std::fprintf(stderr,
                 "hndp bridge: node %u (%s) starts in Fault (0x603F = 0x%04X %s): fault reset\n",
                 node, cfg_.joint[j].name, code, EmcyText(static_cast<uint16_t>(code)));
    if (!SdoWrite(j, cia402::kControlword, 0, 0x0000, 2)) return false;  // bit 7 edge: 0 -> 1
    if (!SdoWrite(j, cia402::kControlword, 0, cia402::kCwFaultReset, 2)) return false;
    if (!SdoRead(j, cia402::kStatusword, 0, &v)) return false;
    if (cia402::DecodeStatusword(static_cast<uint16_t>(v)) == State::kFault) {
      Fail(FaultCause::kDriveFault, j,
           "fault reset failed, drive stays in Fault (error code 0x%04X %s)", code,
           EmcyText(static_cast<uint16_t>(code)));
      return false;
    }
  }
  uint8_t ip_value = 0;
  int8_t ip_exp = -3;
  InterpolationPeriod(period_, &ip_value, &ip_exp);
  if (!SdoWrite(j, cia402::kModesOfOperation, 0,
                static_cast<uint8_t>(cia402::kModeCyclicSyncPosition), 1) ||
      !SdoWrite(j, cia402::kInterpolationPeriod, 1, ip_value, 1) ||
      !SdoWrite(j, cia402::kInterpolationPeriod, 2, static_cast<uint8_t>(ip_exp), 1) ||
      !SdoWrite(j, cia402::kCyclePeriod, 0, static_cast<uint32_t>(std::lround(period_ * 1e6)), 4) ||
      !SdoWrite(j, cia402::kHeartbeatTime, 0, cfg_.heartbeat_ms, 2))
    return false;
  static constexpr uint32_t kRx[] = {0x607A0020, 0x60400010};
  static constexpr uint32_t kTx[] = {0x60640020, 0x60410010};
  if (!ConfigurePdo(j, cia402::kRpdo1Comm, cia402::kRpdo1Map, kRpdo1Base + node, kRx, 2) ||
      !ConfigurePdo(j, cia402::kTpdo1Comm, cia402::kTpdo1Map, kTpdo1Base + node, kTx, 2))
    return false;
  if (!SdoRead(j, cia402::kModesDisplay, 0, &v)) return false;
  if (static_cast<int8_t>(v) != cia402::kModeCyclicSyncPosition) {
    Fail(FaultCause::kStateMachine, j, "0x6061 modes display is %d after writing 0x6060 = 8 (CSP)",
         static_cast<int8_t>(v));
    return false;
  }
  if (!SdoRead(j, cia402::kPositionActual, 0, &v)) return false;
  measured_[j] = actual_[j] = static_cast<int32_t>(v);
  if (!guard_[j].Reset(measured_[j])) {
    Fail(FaultCause::kOutOfLimits, j,
         "measured position %.4f rad is outside the joint limits [%.4f, %.4f]",
         CountsToRad(cfg_.joint[j], measured_[j]), limits_[j].q_min, limits_[j].q_max);
    return false;
  }
  return SdoWrite(j, cia402::kTargetPosition, 0, static_cast<uint32_t>(measured_[j]), 4);
}

bool CanopenMaster::Connect() {
  const BusLoad load = EstimateBusLoad(cfg_, 1.0 / period_);
  bus_load_ = load.load;
  if (load.load > cfg_.max_bus_load) {
    Fail(FaultCause::kBusLoad, -1,
         "estimated bus load %.1f%% (worst-case stuffing: %d nodes, %.0f Hz, %.0f bit/cycle, "
         "%u kbit/s) exceeds the allowed %.0f%%; lower --rate or raise max_bus_load",
         100.0 * load.load, cfg_.joints, 1.0 / period_, load.bits_per_cycle, cfg_.bitrate / 1000,
         100.0 * cfg_.max_bus_load);
    return false;
  }
  for (int j = 0; j < cfg_.joints; ++j)
    if (!BringUpNode(j)) return false;
  connected_ = true;
  return true;
}

bool CanopenMaster::Enable() {
  if (!connected_) {
    Fail(FaultCause::kStateMachine, -1, "Enable() before a successful Connect()");
    return false;
  }
  for (int j = 0; j < cfg_.joints; ++j)
    if (!Send(NmtFrame(NmtCommand::kStart, cfg_.joint[j].node_id))) return false;
  const int64_t now = clock_.Now();
  for (int j = 0; j < cfg_.joints; ++j) {
    if (!Expect(j, cia402::kCwShutdown, State::kReadyToSwitchOn) ||
        !Expect(j, cia402::kCwSwitchOn, State::kSwitchedOn) ||
        !Expect(j, cia402::kCwEnableOperation, State::kOperationEnabled))
      return false;
    last_heartbeat_[j] = now;
    sent_prev_[j] = active_[j] = measured_[j];
    got_tpdo_[j] = true;
    missed_[j] = 0;
  }
  streaming_ = true;
  return true;
}

bool CanopenMaster::BringUp() { return Connect() && Enable(); }

// Cyclic operation -----------------------------------------------------------

void CanopenMaster::Handle(const CanFrame& f) {
  if (f.error()) {
    const CanErrorInfo e = DecodeErrorFrame(f);
    char text[160];
    DescribeError(e, text, sizeof text);
    if (e.bus_off) {
      Fail(FaultCause::kBusOff, -1,
           "CAN controller is bus-off (%s); restart the interface "
           "(ip link set can0 type can restart-ms 100)",
           text);
    } else if (e.error_passive || e.no_ack) {
      Fail(FaultCause::kBusError, -1, "CAN controller: %s", text);
    } else if (!e.restarted) {
      ++warnings_;
    }
    return;
  }
  if (f.extended() || f.remote()) return;
  const uint32_t fn = f.id & 0x780;
  const uint8_t node = static_cast<uint8_t>(f.id & 0x7F);
  const int j = JointOfNode(node);
  if (j < 0) return;
  if (fn == kTpdo1Base && f.len >= 6) {
    actual_[j] = static_cast<int32_t>(GetU32(f.data));
    status_[j] = GetU16(f.data + 4);
    got_tpdo_[j] = true;
  } else if (fn == kHeartbeatBase && f.len >= 1) {
    last_heartbeat_[j] = clock_.Now();
    if (streaming_ && f.data[0] != static_cast<uint8_t>(NmtState::kOperational)) {
      Fail(FaultCause::kNmtState, j, "%s (heartbeat 0x%02X) while streaming",
           f.data[0] == 0 ? "drive rebooted" : NmtStateName(f.data[0]), f.data[0]);
    }
  } else if (fn == kEmcyBase) {
    Emcy e;
    if (ParseEmcy(f, &e) && e.code != kEmcyErrorReset) {
      Fail(FaultCause::kEmcy, j, "EMCY 0x%04X %s (error register 0x%02X)", e.code, EmcyText(e.code),
           e.error_register);
      fault_.emcy_code = e.code;
    }
  }
}

void CanopenMaster::Drain() {
  CanFrame f;
  const int64_t now = clock_.Now();
  while (port_.Receive(&f, now, clock_)) Handle(f);
}

CanFrame CanopenMaster::RpdoFrame(int j, int32_t counts, uint16_t cw) const {
  CanFrame f;
  f.id = kRpdo1Base + cfg_.joint[j].node_id;
  f.len = 6;
  PutU32(f.data, static_cast<uint32_t>(counts));
  PutU16(f.data + 4, cw);
  return f;
}

bool CanopenMaster::Cycle(const double* q) {
  if (faulted()) {
    QuickStopAll();
    return false;
  }
  Drain();
  const int64_t now = clock_.Now();
  for (int j = 0; j < cfg_.joints && !faulted(); ++j) {
    if (now - last_heartbeat_[j] > cfg_.heartbeat_timeout_ms * kNsPerMs) {
      Fail(FaultCause::kHeartbeatLost, j, "no heartbeat for %.0f ms (timeout %u ms)",
           static_cast<double>(now - last_heartbeat_[j]) / kNsPerMs, cfg_.heartbeat_timeout_ms);
      break;
    }
    if (!got_tpdo_[j]) {
      if (++missed_[j] > cfg_.max_missed_tpdo) {
        Fail(FaultCause::kNoFeedback, j, "no TPDO (0x%03X) after %d SYNC(s)",
             kTpdo1Base + cfg_.joint[j].node_id, missed_[j]);
        break;
      }
      continue;  // tolerated miss: skip the checks on stale feedback
    }
    missed_[j] = 0;
    const State s = cia402::DecodeStatusword(status_[j]);
    if (s == State::kFault || s == State::kFaultReactionActive) {
      Fail(FaultCause::kDriveFault, j, "statusword 0x%04X: drive in %s", status_[j],
           cia402::StateName(s));
      break;
    }
    if (s != State::kOperationEnabled) {
      Fail(FaultCause::kStateMachine, j, "statusword 0x%04X: drive left Operation enabled ('%s')",
           status_[j], cia402::StateName(s));
      break;
    }
    const double err =
        std::fabs(static_cast<double>(active_[j]) - actual_[j]) / cfg_.joint[j].counts_per_rad;
    if (err > cfg_.following_error_rad) {
      Fail(FaultCause::kFollowingError, j,
           "following error %.4f rad > window %.4f rad (target %d, actual %d counts)", err,
           cfg_.following_error_rad, active_[j], actual_[j]);
      break;
    }
  }
  if (faulted()) {
    QuickStopAll();
    return false;
  }
  for (int j = 0; j < cfg_.joints; ++j) {
    bool clamped = false;
    const int32_t c = guard_[j].Next(q[j], &clamped);
    if (clamped) ++clamped_;
    // The drive will follow sent_prev_ during the next cycle; its TPDO then reports that motion.
    active_[j] = sent_prev_[j];
    sent_prev_[j] = c;
    got_tpdo_[j] = false;
    if (!Send(RpdoFrame(j, c, cia402::kCwEnableOperation))) break;
  }
  if (!faulted()) Send(SyncFrame());
  ++cycles_;
  if (faulted()) {
    QuickStopAll();
    return false;
  }
  return true;
}

void CanopenMaster::SendControlwordAll(uint16_t cw) {
  for (int j = 0; j < cfg_.joints; ++j) port_.Send(RpdoFrame(j, guard_[j].last(), cw));
  port_.Send(SyncFrame());
}

void CanopenMaster::QuickStopAll() {
  Drain();  // keep consuming feedback so reports stay current
  SendControlwordAll(cia402::kCwQuickStop);
}

void CanopenMaster::Abort(FaultCause cause, const char* message) {
  if (!faulted()) {
    fault_.cause = cause;
    fault_.cycle = cycles_;
    std::snprintf(fault_.message, sizeof fault_.message, "%s", message);
  }
  QuickStopAll();
}

}  // namespace hndp::bridge

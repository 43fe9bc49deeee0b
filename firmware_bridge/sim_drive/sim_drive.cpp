// Simulated CiA 402 drive. Written as slave firmware would be: no heap, no
// OS calls, no exceptions; every input is a frame or the current time.
#include "hndp/bridge/sim_drive.h"

#include <cmath>

namespace hndp::bridge {

using namespace canopen;
using cia402::State;

SimDrive::SimDrive(const SimDriveParams& params, FrameSink* sink)
    : p_(params), sink_(sink), qs_decel_(params.quick_stop_deceleration) {
  pos_ = params.initial_position;
  target_ = active_target_ = params.initial_position;
}

void SimDrive::Emit(const CanFrame& f) {
  if (drop_frames_ || sink_ == nullptr) return;
  sink_->Emit(f);
}

int32_t SimDrive::position() const { return static_cast<int32_t>(std::lround(pos_)); }

uint16_t SimDrive::statusword() const {
  uint16_t sw = cia402::StatuswordFor(state_) | cia402::kSwRemote;
  if (state_ == State::kOperationEnabled && mode_ == cia402::kModeCyclicSyncPosition)
    sw |= cia402::kSwFollowing;
  if (fe_since_ >= 0) sw |= cia402::kSwFollowingError;
  return sw;
}

void SimDrive::ResetCommunication() {
  heartbeat_ms_ = 0;
  cycle_us_ = 0;
  rpdo_ = Pdo{};
  rpdo_.cob_id = kRpdo1Base + p_.node_id;
  rpdo_.transmission = 0xFF;
  rpdo_.count = 2;
  rpdo_.map[0] = 0x60400010;  // default mapping: controlword, target position
  rpdo_.map[1] = 0x607A0020;
  tpdo_ = Pdo{};
  tpdo_.cob_id = kTpdo1Base + p_.node_id;
  tpdo_.transmission = 0xFF;
  tpdo_.count = 1;
  tpdo_.map[0] = 0x60410010;
  rpdo_pending_ = false;
}

void SimDrive::ResetApplication() {
  mode_ = 0;
  ip_value_ = 0;
  ip_exponent_ = -3;
  fe_window_ = 0xFFFFFFFF;
  fe_timeout_ms_ = 0;
  fe_since_ = -1;
  qs_decel_ = p_.quick_stop_deceleration;
  controlword_ = 0;
  vel_ = 0;
  target_ = active_target_ = position();
  if (p_.start_in_fault) {
    state_ = State::kFault;
    error_code_ = 0x5000;
    error_register_ = 0x01;
  } else if (state_ != State::kFault) {
    state_ = State::kSwitchOnDisabled;  // transition 1 after self test
  }
}

void SimDrive::BootUp(int64_t now_ns) {
  nmt_ = NmtState::kPreOperational;
  const uint8_t b = 0x00;
  Emit(CanFrame::Classic(kHeartbeatBase + p_.node_id, &b, 1));
  next_heartbeat_ =
      now_ns;  // first heartbeat one period after boot-up (set when 0x1017 is written)
}

void SimDrive::PowerOn(int64_t now_ns) {
  powered_ = true;
  nmt_ = NmtState::kBootUp;
  ResetCommunication();
  ResetApplication();
  if (p_.start_in_fault) p_.start_in_fault = false;  // latched once, cleared by fault reset
  boot_at_ = now_ns + p_.boot_time_ns;
}

void SimDrive::OnTime(int64_t now_ns) {
  if (!powered_) return;
  if (boot_at_ >= 0 && now_ns >= boot_at_) {
    boot_at_ = -1;
    BootUp(now_ns);
  }
  if (nmt_ != NmtState::kBootUp && heartbeat_ms_ > 0 && !stop_heartbeat_) {
    const int64_t period = static_cast<int64_t>(heartbeat_ms_) * 1000000;
    while (now_ns >= next_heartbeat_ + period) {
      next_heartbeat_ += period;
      const uint8_t s = static_cast<uint8_t>(nmt_);
      Emit(CanFrame::Classic(kHeartbeatBase + p_.node_id, &s, 1));
    }
  }
}

void SimDrive::OnFrame(const CanFrame& f, int64_t now_ns) {
  if (!powered_ || drop_frames_ || f.error() || f.extended() || f.fd() || f.remote()) return;
  if (f.id == kNmt) {
    HandleNmt(f, now_ns);
    return;
  }
  if (nmt_ == NmtState::kBootUp) return;
  if (f.id == kSdoRxBase + p_.node_id && nmt_ != NmtState::kStopped) {
    HandleSdo(f, now_ns);
  } else if (f.id == kSync && nmt_ == NmtState::kOperational) {
    HandleSync(now_ns);
  } else if (nmt_ == NmtState::kOperational && !(rpdo_.cob_id & 0x80000000u) &&
             f.id == (rpdo_.cob_id & 0x7FF)) {
    if (rpdo_.transmission <= 240) {  // synchronous: takes effect at the next SYNC
      for (int i = 0; i < f.len && i < 8; ++i) rpdo_buffer_[i] = f.data[i];
      rpdo_buffer_len_ = f.len;
      rpdo_pending_ = true;
    } else {
      ApplyRpdo(f.data, f.len, now_ns);
    }
  }
}

void SimDrive::HandleNmt(const CanFrame& f, int64_t now_ns) {
  if (f.len < 2 || (f.data[1] != 0 && f.data[1] != p_.node_id)) return;
  switch (static_cast<NmtCommand>(f.data[0])) {
    case NmtCommand::kStart:
      if (nmt_ != NmtState::kBootUp) nmt_ = NmtState::kOperational;
      break;
    case NmtCommand::kStop:
      if (nmt_ != NmtState::kBootUp) nmt_ = NmtState::kStopped;
      break;
    case NmtCommand::kEnterPreOperational:
      if (nmt_ != NmtState::kBootUp) nmt_ = NmtState::kPreOperational;
      break;
    case NmtCommand::kResetNode:
      nmt_ = NmtState::kBootUp;
      ResetCommunication();
      ResetApplication();
      boot_at_ = now_ns + p_.boot_time_ns;
      break;
    case NmtCommand::kResetCommunication:
      nmt_ = NmtState::kBootUp;
      ResetCommunication();
      boot_at_ = now_ns + p_.boot_time_ns / 4;
      break;
  }
}

void SimDrive::HandleSdo(const CanFrame& f, int64_t now_ns) {
  const uint32_t tx = kSdoTxBase + p_.node_id;
  if (f.len != 8) return;  // CiA 301: SDO frames are always 8 bytes
  const uint8_t cs = f.data[0];
  const uint16_t index = GetU16(f.data + 1);
  const uint8_t sub = f.data[3];
  const uint8_t ccs = cs >> 5;
  if (ccs == 4) return;  // abort from the client: nothing to clean up for expedited transfers
  if (ccs == 1) {        // initiate download
    if (!(cs & 0x02)) {  // segmented: not supported
      Emit(SdoAbort(tx, index, sub, kAbortCommand));
      return;
    }
    const int bytes = (cs & 0x01) ? 4 - ((cs >> 2) & 0x03) : 4;
    const uint32_t value =
        GetU32(f.data + 4) & (bytes == 4 ? 0xFFFFFFFFu : ((1u << (8 * bytes)) - 1));
    const uint32_t abort = Write(index, sub, value, (cs & 0x01) ? bytes : 0, now_ns);
    if (abort != 0) {
      Emit(SdoAbort(tx, index, sub, abort));
      return;
    }
    Emit(SdoDownloadResponse(p_.node_id, index, sub));
  } else if (ccs == 2) {  // initiate upload
    uint32_t value = 0;
    int bytes = 0;
    const uint32_t abort = Read(index, sub, &value, &bytes);
    if (abort != 0) {
      Emit(SdoAbort(tx, index, sub, abort));
      return;
    }
    Emit(SdoUploadResponse(p_.node_id, index, sub, value, bytes));
  } else {
    Emit(SdoAbort(tx, index, sub, kAbortCommand));
  }
}

// Object dictionary ----------------------------------------------------------

static bool MappableRx(uint32_t entry) {
  return entry == 0x607A0020 || entry == 0x60400010 || entry == 0x60600008;
}
static bool MappableTx(uint32_t entry) {
  return entry == 0x60640020 || entry == 0x60410010 || entry == 0x60610008 || entry == 0x603F0010;
}

uint32_t SimDrive::Read(uint16_t index, uint8_t sub, uint32_t* v, int* n) const {
  auto out = [&](uint32_t value, int bytes) {
    *v = value;
    *n = bytes;
    return 0u;
  };
  auto pdo_read = [&](const Pdo& pdo, bool map) -> uint32_t {
    if (map) {
      if (sub == 0) return out(pdo.count, 1);
      if (sub <= 8) return out(pdo.map[sub - 1], 4);
      return kAbortNoSubindex;
    }
    if (sub == 0) return out(2, 1);
    if (sub == 1) return out(pdo.cob_id, 4);
    if (sub == 2) return out(pdo.transmission, 1);
    return kAbortNoSubindex;
  };
  switch (index) {
    case cia402::kDeviceType:
      return sub == 0 ? out(cia402::kDeviceTypeServo, 4) : kAbortNoSubindex;
    case cia402::kErrorRegister:
      return sub == 0 ? out(error_register_, 1) : kAbortNoSubindex;
    case cia402::kCyclePeriod:
      return sub == 0 ? out(cycle_us_, 4) : kAbortNoSubindex;
    case cia402::kHeartbeatTime:
      return sub == 0 ? out(heartbeat_ms_, 2) : kAbortNoSubindex;
    case cia402::kRpdo1Comm:
      return pdo_read(rpdo_, false);
    case cia402::kRpdo1Map:
      return pdo_read(rpdo_, true);
    case cia402::kTpdo1Comm:
      return pdo_read(tpdo_, false);
    case cia402::kTpdo1Map:
      return pdo_read(tpdo_, true);
    case cia402::kErrorCode:
      return sub == 0 ? out(error_code_, 2) : kAbortNoSubindex;
    case cia402::kControlword:
      return sub == 0 ? out(controlword_, 2) : kAbortNoSubindex;
    case cia402::kStatusword:
      return sub == 0 ? out(statusword(), 2) : kAbortNoSubindex;
    case cia402::kModesOfOperation:
    case cia402::kModesDisplay:
      return sub == 0 ? out(static_cast<uint8_t>(mode_), 1) : kAbortNoSubindex;
    case cia402::kPositionActual:
      return sub == 0 ? out(static_cast<uint32_t>(position()), 4) : kAbortNoSubindex;
    case cia402::kFollowingErrorWindow:
      return sub == 0 ? out(fe_window_, 4) : kAbortNoSubindex;
    case cia402::kFollowingErrorTimeout:
      return sub == 0 ? out(fe_timeout_ms_, 2) : kAbortNoSubindex;
    case cia402::kTargetPosition:
      return sub == 0 ? out(static_cast<uint32_t>(target_), 4) : kAbortNoSubindex;
    case cia402::kQuickStopDeceleration:
      return sub == 0 ? out(qs_decel_, 4) : kAbortNoSubindex;
    case cia402::kInterpolationPeriod:
      if (sub == 0) return out(2, 1);
      if (sub == 1) return out(ip_value_, 1);
      if (sub == 2) return out(static_cast<uint8_t>(ip_exponent_), 1);
      return kAbortNoSubindex;
  }
  return kAbortNoObject;
}

uint32_t SimDrive::CheckMapping(const Pdo& pdo, bool receive) const {
  int bits = 0;
  for (int i = 0; i < pdo.count; ++i) {
    const uint32_t e = pdo.map[i];
    if (!(receive ? MappableRx(e) : MappableTx(e))) return kAbortNotMappable;
    bits += static_cast<int>(e & 0xFF);
  }
  return bits > 64 ? kAbortMappingLength : 0;
}

uint32_t SimDrive::Write(uint16_t index, uint8_t sub, uint32_t value, int bytes, int64_t now_ns) {
  // `bytes` = 0 means the client did not indicate the size.
  auto size_ok = [&](int expected) { return bytes == 0 || bytes == expected; };
  // A scalar object (sub-index 0 only) of `expected` bytes: 0, or the abort code.
  auto scalar = [&](int expected) -> uint32_t {
    if (sub != 0) return kAbortNoSubindex;
    return size_ok(expected) ? 0u : kAbortLength;
  };
  auto pdo_write = [&](Pdo& pdo, bool map, bool receive) -> uint32_t {
    const bool enabled = !(pdo.cob_id & 0x80000000u);
    if (map) {
      if (sub == 0) {
        if (!size_ok(1)) return kAbortLength;
        if (enabled) return kAbortDeviceState;  // CiA 301: disable the PDO before remapping
        if (value > 8) return kAbortValueRange;
        Pdo trial = pdo;
        trial.count = static_cast<uint8_t>(value);
        const uint32_t a = CheckMapping(trial, receive);
        if (a) return a;
        pdo.count = trial.count;
        return 0u;
      }
      if (sub > 8) return kAbortNoSubindex;
      if (!size_ok(4)) return kAbortLength;
      if (enabled || pdo.count != 0) return kAbortDeviceState;
      if (!(receive ? MappableRx(value) : MappableTx(value))) return kAbortNotMappable;
      pdo.map[sub - 1] = value;
      return 0u;
    }
    if (sub == 0) return kAbortReadOnly;
    if (sub == 1) {
      if (!size_ok(4)) return kAbortLength;
      if (enabled && !(value & 0x80000000u) && (value & 0x7FF) != (pdo.cob_id & 0x7FF))
        return kAbortValueRange;  // change the COB-ID only while disabled
      pdo.cob_id = value;
      return 0u;
    }
    if (sub == 2) {
      if (!size_ok(1)) return kAbortLength;
      if (value > 240 && value < 254) return kAbortValueRange;
      pdo.transmission = static_cast<uint8_t>(value);
      return 0u;
    }
    return kAbortNoSubindex;
  };
  switch (index) {
    case cia402::kDeviceType:
    case cia402::kErrorRegister:
    case cia402::kErrorCode:
    case cia402::kStatusword:
    case cia402::kModesDisplay:
    case cia402::kPositionActual:
      return sub == 0 ? kAbortReadOnly : kAbortNoSubindex;
    case cia402::kCyclePeriod:
      if (const uint32_t a = scalar(4)) return a;
      cycle_us_ = value;
      return 0;
    case cia402::kHeartbeatTime:
      if (const uint32_t a = scalar(2)) return a;
      heartbeat_ms_ = static_cast<uint16_t>(value);
      next_heartbeat_ = now_ns;
      return 0;
    case cia402::kRpdo1Comm:
      return pdo_write(rpdo_, false, true);
    case cia402::kRpdo1Map:
      return pdo_write(rpdo_, true, true);
    case cia402::kTpdo1Comm:
      return pdo_write(tpdo_, false, false);
    case cia402::kTpdo1Map:
      return pdo_write(tpdo_, true, false);
    case cia402::kControlword:
      if (const uint32_t a = scalar(2)) return a;
      WriteControlword(static_cast<uint16_t>(value), now_ns);
      return 0;
    case cia402::kModesOfOperation: {
      if (const uint32_t a = scalar(1)) return a;
      const int8_t m = static_cast<int8_t>(value);
      if (m != 0 && m != cia402::kModeCyclicSyncPosition) return kAbortValueRange;  // only CSP here
      mode_ = m;
      return 0;
    }
    case cia402::kFollowingErrorWindow:
      if (const uint32_t a = scalar(4)) return a;
      fe_window_ = value;
      return 0;
    case cia402::kFollowingErrorTimeout:
      if (const uint32_t a = scalar(2)) return a;
      fe_timeout_ms_ = static_cast<uint16_t>(value);
      return 0;
    case cia402::kTargetPosition:
      if (const uint32_t a = scalar(4)) return a;
      target_ = static_cast<int32_t>(value);
      if (state_ != State::kOperationEnabled) active_target_ = target_;
      return 0;
    case cia402::kQuickStopDeceleration:
      if (const uint32_t a = scalar(4)) return a;
      if (value == 0) return kAbortValueRange;
      qs_decel_ = value;
      return 0;
    case cia402::kInterpolationPeriod:
      if (sub == 0) return kAbortReadOnly;
      if (sub == 1) {
        if (!size_ok(1)) return kAbortLength;
        ip_value_ = static_cast<uint8_t>(value);
        return 0;
      }
      if (sub == 2) {
        if (!size_ok(1)) return kAbortLength;
        const int8_t e = static_cast<int8_t>(value);
        if (e < -6 || e > 0) return kAbortValueRange;
        ip_exponent_ = e;
        return 0;
      }
      return kAbortNoSubindex;
  }
  return kAbortNoObject;
}

void SimDrive::WriteControlword(uint16_t cw, int64_t now_ns) {
  const State before = state_;
  const State next = cia402::NextState(state_, cw, controlword_);
  controlword_ = cw;
  if (before == State::kFault && next != State::kFault) {
    error_code_ = 0;
    error_register_ = 0;
    fe_since_ = -1;
    Emcy e;
    e.node = p_.node_id;
    e.code = kEmcyErrorReset;
    Emit(EmcyFrame(e));
  }
  if (next == State::kOperationEnabled && before != State::kOperationEnabled) {
    // Enabling must not jump: hold the current position until new targets arrive.
    active_target_ = target_ = position();
  }
  state_ = next;
  (void)now_ns;
}

void SimDrive::RaiseFault(uint16_t code, int64_t now_ns) {
  (void)now_ns;
  if (state_ == State::kFault) return;
  state_ = State::kFault;  // fault reaction (quick-stop ramp) runs in StepMotion
  error_code_ = code;
  // 0x1001 bits: 0 generic, 1 current, 2 voltage, 3 temperature, 4 communication, 5 profile.
  uint8_t reg = 0x01;
  switch (code & 0xF000) {
    case 0x2000:
      reg |= 0x02;
      break;
    case 0x3000:
      reg |= 0x04;
      break;
    case 0x4000:
      reg |= 0x08;
      break;
    case 0x8000:
      reg |= (code & 0xFF00) == 0x8100 ? 0x10 : 0x20;
      break;
    default:
      break;
  }
  error_register_ = reg;
  Emcy e;
  e.node = p_.node_id;
  e.code = code;
  e.error_register = error_register_;
  Emit(EmcyFrame(e));
}

void SimDrive::InjectEmcy(uint16_t code, int64_t now_ns) { RaiseFault(code, now_ns); }

double SimDrive::Period() const {
  if (ip_value_ != 0) return ip_value_ * std::pow(10.0, ip_exponent_);
  if (cycle_us_ != 0) return cycle_us_ * 1e-6;
  return 0.001;
}

void SimDrive::ApplyRpdo(const uint8_t* data, int len, int64_t now_ns) {
  int bit = 0;
  for (int i = 0; i < rpdo_.count; ++i) {
    const uint32_t e = rpdo_.map[i];
    const int nbits = static_cast<int>(e & 0xFF);
    if ((bit + nbits) / 8 > len) return;  // short PDO: CiA 301 says ignore (and EMCY 0x8210)
    uint32_t v = 0;
    for (int b = 0; b < nbits / 8; ++b) v |= static_cast<uint32_t>(data[bit / 8 + b]) << (8 * b);
    bit += nbits;
    const uint16_t index = static_cast<uint16_t>(e >> 16);
    if (index == cia402::kControlword) {
      if (static_cast<uint16_t>(v) != controlword_)
        WriteControlword(static_cast<uint16_t>(v), now_ns);
    } else if (index == cia402::kTargetPosition) {
      target_ = static_cast<int32_t>(v);
    } else if (index == cia402::kModesOfOperation) {
      mode_ = static_cast<int8_t>(v);
    }
  }
}

void SimDrive::StepMotion(double dt, int64_t now_ns) {
  const bool following =
      state_ == State::kOperationEnabled && mode_ == cia402::kModeCyclicSyncPosition;
  if (freeze_) {
    vel_ = 0;
  } else if (following) {
    // Follow the target: braking-curve velocity command, then velocity and
    // acceleration limits (a stiff position loop with saturation).
    const double err = active_target_ - pos_;
    double v = err / dt;
    const double brake = std::sqrt(2.0 * p_.max_acceleration * std::fabs(err));
    if (std::fabs(v) > brake && std::fabs(err) > 1.0) v = std::copysign(brake, err);
    if (v > p_.max_velocity) v = p_.max_velocity;
    if (v < -p_.max_velocity) v = -p_.max_velocity;
    const double dv_max = p_.max_acceleration * dt;
    if (v > vel_ + dv_max) v = vel_ + dv_max;
    if (v < vel_ - dv_max) v = vel_ - dv_max;
    vel_ = v;
    pos_ += vel_ * dt;
    if (std::fabs(active_target_ - pos_) < 1e-6) pos_ = active_target_;
  } else {
    // Quick stop, fault reaction, disabled: ramp the speed down.
    const double dv = static_cast<double>(qs_decel_) * dt;
    if (std::fabs(vel_) <= dv)
      vel_ = 0;
    else
      vel_ -= std::copysign(dv, vel_);
    pos_ += vel_ * dt;
  }
  // Following error window (0x6065/0x6066), only while following.
  if (following && fe_window_ != 0xFFFFFFFF) {
    if (std::fabs(active_target_ - pos_) > fe_window_) {
      if (fe_since_ < 0) fe_since_ = now_ns;
      if (now_ns - fe_since_ >= static_cast<int64_t>(fe_timeout_ms_) * 1000000)
        RaiseFault(kEmcyFollowingError, now_ns);
    } else {
      fe_since_ = -1;
    }
  }
}

void SimDrive::HandleSync(int64_t now_ns) {
  ++syncs_;
  // 1) move for one interpolation period toward the target active since the
  //    previous SYNC, 2) sample and send TPDO, 3) latch the RPDO received
  //    before this SYNC.
  StepMotion(Period(), now_ns);
  if (!(tpdo_.cob_id & 0x80000000u) && tpdo_.transmission >= 1 && tpdo_.transmission <= 240 &&
      syncs_ % tpdo_.transmission == 0)
    SendTpdo();
  if (rpdo_pending_) {
    rpdo_pending_ = false;
    ApplyRpdo(rpdo_buffer_, rpdo_buffer_len_, now_ns);
  }
  if (state_ == State::kOperationEnabled) active_target_ = target_;
}

void SimDrive::SendTpdo() {
  CanFrame f;
  f.id = tpdo_.cob_id & 0x7FF;
  int bit = 0;
  for (int i = 0; i < tpdo_.count; ++i) {
    const uint32_t e = tpdo_.map[i];
    const int nbits = static_cast<int>(e & 0xFF);
    uint32_t v = 0;
    int n = 0;
    Read(static_cast<uint16_t>(e >> 16), static_cast<uint8_t>(e >> 8), &v, &n);
    for (int b = 0; b < nbits / 8; ++b) f.data[bit / 8 + b] = static_cast<uint8_t>(v >> (8 * b));
    bit += nbits;
  }
  f.len = static_cast<uint8_t>(bit / 8);
  Emit(f);
}

}  // namespace hndp::bridge

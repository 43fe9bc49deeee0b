// A simulated CiA 402 servo drive (CANopen slave), written like joint
// firmware: fixed-size state, no allocation, no OS calls, time passed in.
//
// Supported: NMT (boot-up, start/stop/pre-op, reset node/communication),
// SDO server (expedited only; segmented transfers are aborted 0x05040001),
// heartbeat producer (0x1017), RPDO1/TPDO1 with configurable mapping and
// synchronous transmission types (RPDO applied at SYNC, TPDO sent on SYNC),
// the CiA 402 power state machine, mode 8 (cyclic synchronous position) with a
// follower limited in velocity and acceleration, quick stop ramp (0x6085),
// following-error window (0x6065/0x6066), EMCY on faults and on fault reset.
//
// Fault injection: stop heartbeat, raise EMCY (drive goes to Fault), freeze
// position (motor stalls), drop frames (deaf and mute), start in Fault.
#pragma once

#include <cstdint>

#include "hndp/bridge/canopen.h"
#include "hndp/bridge/cia402.h"

namespace hndp::bridge {

// Where the drive's outgoing frames go (a bus port, a firmware CAN driver).
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void Emit(const CanFrame& frame) = 0;
};

struct SimDriveParams {
  uint8_t node_id = 1;
  int32_t initial_position = 0;                // [counts]
  double max_velocity = 1e6;                   // [counts/s]
  double max_acceleration = 1e7;               // [counts/s^2]
  uint32_t quick_stop_deceleration = 5000000;  // [counts/s^2] default of 0x6085
  int64_t boot_time_ns = 2000000;              // power-on / reset to boot-up message
  bool start_in_fault = false;  // boots with a latched fault (EMCY 0x5000 "device hardware")
};

class SimDrive {
 public:
  SimDrive(const SimDriveParams& params, FrameSink* sink);

  // Power applied at `now_ns`: the boot-up message follows after boot_time_ns.
  void PowerOn(int64_t now_ns);
  void OnFrame(const CanFrame& frame, int64_t now_ns);
  void OnTime(int64_t now_ns);

  // Fault injection.
  void InjectStopHeartbeat(bool on) { stop_heartbeat_ = on; }
  void InjectEmcy(uint16_t code, int64_t now_ns);  // latches a fault with this code
  void InjectFreezePosition(bool on) { freeze_ = on; }
  void InjectDropFrames(bool on) { drop_frames_ = on; }

  // Observation (for tests; a real drive shows these through the OD).
  uint8_t node_id() const { return p_.node_id; }
  int32_t position() const;
  int32_t target() const { return active_target_; }
  uint16_t statusword() const;
  cia402::State state() const { return state_; }
  uint8_t nmt_state() const { return static_cast<uint8_t>(nmt_); }
  int8_t mode() const { return mode_; }
  uint16_t error_code() const { return error_code_; }
  uint32_t syncs_seen() const { return syncs_; }
  double velocity() const { return vel_; }

 private:
  struct Pdo {
    uint32_t cob_id = 0;
    uint8_t transmission = 0xFF;
    uint8_t count = 0;
    uint32_t map[8] = {};
  };
  void Emit(const CanFrame& f);
  void ResetCommunication();
  void ResetApplication();
  void BootUp(int64_t now_ns);
  void HandleNmt(const CanFrame& f, int64_t now_ns);
  void HandleSdo(const CanFrame& f, int64_t now_ns);
  void HandleSync(int64_t now_ns);
  void ApplyRpdo(const uint8_t* data, int len, int64_t now_ns);
  void SendTpdo();
  // Object dictionary access; return 0 or an SDO abort code.
  uint32_t Read(uint16_t index, uint8_t sub, uint32_t* value, int* bytes) const;
  uint32_t Write(uint16_t index, uint8_t sub, uint32_t value, int bytes, int64_t now_ns);
  uint32_t CheckMapping(const Pdo& pdo, bool receive) const;
  void WriteControlword(uint16_t cw, int64_t now_ns);
  void RaiseFault(uint16_t code, int64_t now_ns);
  void StepMotion(double dt, int64_t now_ns);
  double Period() const;

  SimDriveParams p_;
  FrameSink* sink_;
  // NMT and communication.
  canopen::NmtState nmt_ = canopen::NmtState::kBootUp;
  bool powered_ = false;
  int64_t boot_at_ = -1;
  uint16_t heartbeat_ms_ = 0;
  int64_t next_heartbeat_ = 0;
  uint32_t cycle_us_ = 0;
  uint8_t ip_value_ = 0;
  int8_t ip_exponent_ = -3;
  Pdo rpdo_, tpdo_;
  uint8_t rpdo_buffer_[8] = {};
  int rpdo_buffer_len_ = 0;
  bool rpdo_pending_ = false;
  uint32_t syncs_ = 0;
  // Drive.
  cia402::State state_ = cia402::State::kNotReadyToSwitchOn;
  uint16_t controlword_ = 0;
  int8_t mode_ = 0;
  int32_t target_ = 0;         // 0x607A as last written
  int32_t active_target_ = 0;  // latched at SYNC
  double pos_ = 0, vel_ = 0;   // [counts], [counts/s]
  uint32_t fe_window_ = 0xFFFFFFFF;
  uint16_t fe_timeout_ms_ = 0;
  int64_t fe_since_ = -1;
  uint32_t qs_decel_;
  uint16_t error_code_ = 0;
  uint8_t error_register_ = 0;
  // Injected faults.
  bool stop_heartbeat_ = false, freeze_ = false, drop_frames_ = false;
};

}  // namespace hndp::bridge

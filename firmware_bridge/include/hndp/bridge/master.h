// Minimal CANopen master for CiA 402 cyclic synchronous position (mode 8).
//
//   CanopenMaster master(port, clock, bus_config, limits, 50.0);
//   if (!master.BringUp()) die(master.fault().message);
//   while (...) if (!master.Cycle(q_target_rad)) break;   // quick stop already sent
//
// BringUp: refuses if the estimated bus load exceeds max_bus_load; then per node: NMT reset
// communication, wait for boot-up, check 0x1000, fault reset if the drive is in Fault,
// SDO-configure 0x6060=8, 0x60C2, 0x1006, 0x1017, RPDO1 = 0x607A+0x6040 and TPDO1 = 0x6064+0x6041
// (both synchronous), read the position, set 0x607A to it; then NMT start and the controlword
// sequence 0x06, 0x07, 0x0F with statusword checks.
//
// Cycle: read everything received since the last cycle (TPDO feedback,
// heartbeats, EMCY, error frames), check heartbeat consumer, feedback,
// statusword, following error; then send one RPDO per node and SYNC. On any
// fault it sends quick stop to all nodes, fills fault() and returns false.
// Cycle() never allocates.
#pragma once

#include <cstdint>

#include "hndp/bridge/bus_config.h"
#include "hndp/bridge/can_endpoint.h"
#include "hndp/bridge/cia402.h"
#include "hndp/bridge/fault.h"
#include "hndp/bridge/target_guard.h"
#include "hndp/robot.h"

namespace hndp::bridge {

namespace canopen {
struct SdoReply;  // canopen.h
}  // namespace canopen

class CanopenMaster {
 public:
  // `limits` has config.joints entries (same order as config.joint).
  CanopenMaster(CanEndpoint& port, Clock& clock, const BusConfig& config, const JointLimits* limits,
                double rate_hz);

  // Connect() + Enable().
  bool BringUp();
  // Everything up to reading the positions; drives stay disabled (so the
  // caller can plan from the measured state and check it before enabling).
  bool Connect();
  // NMT start and controlword sequence to Operation enabled.
  bool Enable();
  bool Cycle(const double* q_target_rad);
  // Quick stop (controlword 0x02) to every node as RPDO + SYNC. Safe to repeat.
  void QuickStopAll();
  // Controlword `cw` (e.g. cia402::kCwShutdown, kCwDisableVoltage) to every node as RPDO + SYNC.
  void SendControlwordAll(uint16_t cw);
  // Records a fault found outside the master (producer stall, operator stop) and quick-stops.
  void Abort(FaultCause cause, const char* message);

  const FaultReport& fault() const { return fault_; }
  bool faulted() const { return !fault_.ok(); }
  int joints() const { return cfg_.joints; }
  double period() const { return period_; }
  uint64_t cycles() const { return cycles_; }
  uint64_t clamped_targets() const { return clamped_; }
  // Position measured at bring-up [rad].
  double measured_rad(int j) const { return CountsToRad(cfg_.joint[j], measured_[j]); }
  // Latest feedback.
  int32_t actual_counts(int j) const { return actual_[j]; }
  double actual_rad(int j) const { return CountsToRad(cfg_.joint[j], actual_[j]); }
  uint16_t statusword(int j) const { return status_[j]; }
  int32_t sent_counts(int j) const { return guard_[j].last(); }
  const TargetGuard& guard(int j) const { return guard_[j]; }
  uint64_t warnings() const { return warnings_; }
  // Estimated bus load (fraction of the bit rate), computed by BringUp (which
  // refuses to start above BusConfig::max_bus_load).
  double bus_load() const { return bus_load_; }

  // Expedited SDO client (also used by tools). False + fault() on abort or timeout.
  bool SdoWrite(int joint, uint16_t index, uint8_t sub, uint32_t value, int bytes);
  bool SdoRead(int joint, uint16_t index, uint8_t sub, uint32_t* value);

  // The RPDO frame this master sends for joint j with `counts` and controlword `cw`
  // (COB-ID 0x200+node, 6 bytes: i32 target, u16 controlword).
  CanFrame RpdoFrame(int j, int32_t counts, uint16_t cw) const;

 private:
  bool BringUpNode(int j);
  bool ConfigurePdo(int j, uint16_t comm, uint16_t map, uint32_t cob, const uint32_t* entries,
                    int n);
  bool WaitBootUp(int j, int64_t deadline);
  bool AwaitSdoReply(int j, uint16_t index, uint8_t sub, const char* doing,
                     canopen::SdoReply* reply, CanFrame* frame);
  bool Expect(int j, uint16_t cw, cia402::State want);
  void Drain();
  void Handle(const CanFrame& f);
  bool Send(const CanFrame& f);
  void Fail(FaultCause cause, int joint, const char* fmt, ...)
      __attribute__((format(printf, 4, 5)));
  int JointOfNode(uint8_t node) const { return node < 128 ? node_joint_[node] : -1; }

  CanEndpoint& port_;
  Clock& clock_;
  BusConfig cfg_;
  JointLimits limits_[kMaxNodes];
  double period_;
  TargetGuard guard_[kMaxNodes];
  int8_t node_joint_[128];
  int32_t measured_[kMaxNodes] = {};
  int32_t actual_[kMaxNodes] = {};
  uint16_t status_[kMaxNodes] = {};
  int32_t sent_prev_[kMaxNodes] = {};  // target sent in the previous cycle
  int32_t active_[kMaxNodes] = {};     // target the drive followed while producing the latest TPDO
  bool got_tpdo_[kMaxNodes] = {};
  int missed_[kMaxNodes] = {};
  int64_t last_heartbeat_[kMaxNodes] = {};
  uint64_t cycles_ = 0;
  uint64_t clamped_ = 0;
  uint64_t warnings_ = 0;
  bool streaming_ = false;
  bool connected_ = false;
  double bus_load_ = 0;
  FaultReport fault_;
};

}  // namespace hndp::bridge

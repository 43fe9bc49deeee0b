// Why the bridge stopped: one cause, the node and joint it concerns, and a
// one-line message an operator can act on.
#pragma once

#include <cstdint>

namespace hndp::bridge {

enum class FaultCause : uint8_t {
  kNone,
  kBootTimeout,      // no boot-up message after NMT reset
  kSdoTimeout,       // no SDO reply
  kSdoAbort,         // SDO aborted by the drive (code in sdo_abort)
  kWrongDevice,      // 0x1000 is not a CiA 402 drive
  kStateMachine,     // controlword sequence did not reach the expected state / drive left Operation
                     // enabled
  kDriveFault,       // statusword shows Fault
  kEmcy,             // EMCY received (code in emcy_code)
  kHeartbeatLost,    // no heartbeat within heartbeat_timeout_ms
  kNmtState,         // heartbeat shows the node left Operational (or rebooted)
  kNoFeedback,       // TPDO missing for more than max_missed_tpdo cycles
  kFollowingError,   // |target - actual| over the window
  kBusOff,           // our CAN controller is bus-off
  kBusError,         // error-passive, no ACK or other controller error
  kTxFailure,        // the transport refused a frame
  kProducerStalled,  // the trajectory producer did not deliver the next point in time
  kOutOfLimits,      // measured start position outside the joint limits
  kBusLoad,          // configuration over the allowed bus load
  kOperatorStop,     // SIGINT / stop request
};
const char* FaultCauseName(FaultCause c);

struct FaultReport {
  FaultCause cause = FaultCause::kNone;
  uint8_t node = 0;    // 0 = not node specific
  int joint = -1;      // index into the bus config, -1 = none
  uint64_t cycle = 0;  // cycle in which it was detected
  uint16_t emcy_code = 0;
  uint32_t sdo_abort = 0;
  char message[200] = {};  // "node 3 (j3): EMCY 0x2310 continuous over current"
  bool ok() const { return cause == FaultCause::kNone; }
};

}  // namespace hndp::bridge

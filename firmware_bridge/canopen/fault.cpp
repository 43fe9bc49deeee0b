#include "hndp/bridge/fault.h"

namespace hndp::bridge {

const char* FaultCauseName(FaultCause c) {
  switch (c) {
    case FaultCause::kNone:
      return "none";
    case FaultCause::kBootTimeout:
      return "boot-up timeout";
    case FaultCause::kSdoTimeout:
      return "SDO timeout";
    case FaultCause::kSdoAbort:
      return "SDO abort";
    case FaultCause::kWrongDevice:
      return "not a CiA 402 drive";
    case FaultCause::kStateMachine:
      return "CiA 402 state machine";
    case FaultCause::kDriveFault:
      return "drive fault";
    case FaultCause::kEmcy:
      return "EMCY";
    case FaultCause::kHeartbeatLost:
      return "heartbeat lost";
    case FaultCause::kNmtState:
      return "NMT state";
    case FaultCause::kNoFeedback:
      return "no TPDO feedback";
    case FaultCause::kFollowingError:
      return "following error";
    case FaultCause::kBusOff:
      return "bus-off";
    case FaultCause::kBusError:
      return "CAN bus error";
    case FaultCause::kTxFailure:
      return "transmit failure";
    case FaultCause::kProducerStalled:
      return "trajectory producer stalled";
    case FaultCause::kOutOfLimits:
      return "outside joint limits";
    case FaultCause::kBusLoad:
      return "bus load";
    case FaultCause::kOperatorStop:
      return "operator stop";
  }
  return "?";
}

}  // namespace hndp::bridge

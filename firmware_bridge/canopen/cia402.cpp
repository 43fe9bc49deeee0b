#include "hndp/bridge/cia402.h"

namespace hndp::bridge::cia402 {

const char* StateName(State s) {
  switch (s) {
    case State::kNotReadyToSwitchOn:
      return "Not ready to switch on";
    case State::kSwitchOnDisabled:
      return "Switch on disabled";
    case State::kReadyToSwitchOn:
      return "Ready to switch on";
    case State::kSwitchedOn:
      return "Switched on";
    case State::kOperationEnabled:
      return "Operation enabled";
    case State::kQuickStopActive:
      return "Quick stop active";
    case State::kFaultReactionActive:
      return "Fault reaction active";
    case State::kFault:
      return "Fault";
    case State::kUnknown:
      return "unknown";
  }
  return "unknown";
}

State DecodeStatusword(uint16_t sw) {
  switch (sw & 0x4F) {
    case 0x00:
      return State::kNotReadyToSwitchOn;
    case 0x40:
      return State::kSwitchOnDisabled;
    case 0x0F:
      return State::kFaultReactionActive;
    case 0x08:
      return State::kFault;
  }
  switch (sw & 0x6F) {
    case 0x21:
      return State::kReadyToSwitchOn;
    case 0x23:
      return State::kSwitchedOn;
    case 0x27:
      return State::kOperationEnabled;
    case 0x07:
      return State::kQuickStopActive;
  }
  return State::kUnknown;
}

uint16_t StatuswordFor(State s) {
  switch (s) {
    case State::kNotReadyToSwitchOn:
      return 0x0000;
    case State::kSwitchOnDisabled:
      return 0x0040;
    case State::kReadyToSwitchOn:
      return 0x0031;
    case State::kSwitchedOn:
      return 0x0033;
    case State::kOperationEnabled:
      return 0x0037;
    case State::kQuickStopActive:
      return 0x0017;
    case State::kFaultReactionActive:
      return 0x001F;
    case State::kFault:
      return 0x0008;
    case State::kUnknown:
      return 0x0000;
  }
  return 0;
}

State NextState(State s, uint16_t cw, uint16_t prev) {
  if (s == State::kFault) {
    // Transition 15: rising edge of bit 7.
    return ((cw & 0x80) && !(prev & 0x80)) ? State::kSwitchOnDisabled : State::kFault;
  }
  if (s == State::kFaultReactionActive || s == State::kNotReadyToSwitchOn) return s;
  const bool enable_voltage = cw & 0x02;
  const bool quick_stop_off = cw & 0x04;  // bit 2 is active low
  const bool switch_on = cw & 0x01;
  const bool enable_op = cw & 0x08;
  if (!enable_voltage) return State::kSwitchOnDisabled;  // disable voltage (7, 9, 10, 12)
  if (!quick_stop_off) {
    if (s == State::kOperationEnabled) return State::kQuickStopActive;  // 11
    if (s == State::kQuickStopActive) return s;
    return State::kSwitchOnDisabled;  // 7, 10
  }
  // bits 1 and 2 set from here on.
  if (!switch_on) {  // shutdown (2, 6, 8)
    if (s == State::kQuickStopActive) return s;
    return State::kReadyToSwitchOn;
  }
  switch (s) {
    case State::kSwitchOnDisabled:
      return s;  // needs shutdown first
    case State::kReadyToSwitchOn:
      return enable_op ? State::kOperationEnabled : State::kSwitchedOn;  // 3 (+4)
    case State::kSwitchedOn:
      return enable_op ? State::kOperationEnabled : s;  // 4
    case State::kOperationEnabled:
      return enable_op ? s : State::kSwitchedOn;  // 5
    case State::kQuickStopActive:
      return enable_op ? State::kOperationEnabled : s;  // 16
    default:
      return s;
  }
}

}  // namespace hndp::bridge::cia402

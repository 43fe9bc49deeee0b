// SocketCAN error frames (linux/can/error.h) decoded into what an operator
// needs: is the controller bus-off, error-passive, is anybody ACKing?
// Error frames only arrive after CAN_RAW_ERR_FILTER is set on the socket.
#pragma once

#include <cstdint>

#include "hndp/bridge/can_frame.h"

namespace hndp::bridge {

enum class CanBusState { kErrorActive, kErrorWarning, kErrorPassive, kBusOff };
const char* CanBusStateName(CanBusState s);

struct CanErrorInfo {
  bool bus_off = false;
  bool error_passive = false;  // tx or rx error counter > 127
  bool error_warning = false;  // tx or rx error counter > 95
  bool no_ack = false;         // nobody acknowledged our frame (drives unpowered?)
  bool tx_timeout = false;
  bool lost_arbitration = false;
  bool controller_overflow = false;  // rx/tx buffer overflow in the controller
  bool protocol_violation = false;
  bool transceiver = false;
  bool bus_error = false;
  bool restarted = false;                // controller came back after bus-off
  uint8_t tx_errors = 0, rx_errors = 0;  // counters if the driver reports them (data[6], data[7])
  CanBusState state = CanBusState::kErrorActive;
};

// `frame` must be an error frame (flags & kError); id holds the CAN_ERR_* class bits.
CanErrorInfo DecodeErrorFrame(const CanFrame& frame);
// "bus-off; no ACK; tx errors 255" — for logs and fault reports. Writes into buf.
const char* DescribeError(const CanErrorInfo& e, char* buf, int size);

}  // namespace hndp::bridge

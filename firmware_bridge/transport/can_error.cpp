#include "hndp/bridge/can_error.h"

#include <linux/can/error.h>

#include <cstdio>
#include <cstring>

namespace hndp::bridge {

const char* CanBusStateName(CanBusState s) {
  switch (s) {
    case CanBusState::kErrorActive:
      return "error-active";
    case CanBusState::kErrorWarning:
      return "error-warning";
    case CanBusState::kErrorPassive:
      return "error-passive";
    case CanBusState::kBusOff:
      return "bus-off";
  }
  return "?";
}

CanErrorInfo DecodeErrorFrame(const CanFrame& f) {
  CanErrorInfo e;
  const uint32_t cls = f.id;
  const uint8_t* d = f.data;
  e.tx_timeout = (cls & CAN_ERR_TX_TIMEOUT) != 0;
  e.lost_arbitration = (cls & CAN_ERR_LOSTARB) != 0;
  e.no_ack = (cls & CAN_ERR_ACK) != 0;
  e.bus_off = (cls & CAN_ERR_BUSOFF) != 0;
  e.bus_error = (cls & CAN_ERR_BUSERROR) != 0;
  e.restarted = (cls & CAN_ERR_RESTARTED) != 0;
  e.protocol_violation = (cls & CAN_ERR_PROT) != 0;
  e.transceiver = (cls & CAN_ERR_TRX) != 0;
  if (cls & CAN_ERR_CRTL) {
    const uint8_t c = d[1];
    e.controller_overflow = (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0;
    e.error_warning = (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    e.error_passive = (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
  }
  if (cls & CAN_ERR_CNT) {
    e.tx_errors = d[6];
    e.rx_errors = d[7];
  }
  if (e.bus_off)
    e.state = CanBusState::kBusOff;
  else if (e.error_passive)
    e.state = CanBusState::kErrorPassive;
  else if (e.error_warning)
    e.state = CanBusState::kErrorWarning;
  else
    e.state = CanBusState::kErrorActive;
  return e;
}

const char* DescribeError(const CanErrorInfo& e, char* buf, int size) {
  if (size <= 0) return buf;
  buf[0] = '\0';
  int n = 0;
  auto add = [&](const char* s) {
    if (n >= size - 1) return;
    int w = std::snprintf(buf + n, static_cast<size_t>(size - n), "%s%s", n ? "; " : "", s);
    if (w > 0) n += w;
  };
  if (e.bus_off) add("bus-off");
  if (e.error_passive) add("error-passive");
  if (e.error_warning && !e.error_passive) add("error-warning");
  if (e.no_ack) add("no ACK (is any drive powered and on the bus?)");
  if (e.tx_timeout) add("tx timeout");
  if (e.lost_arbitration) add("lost arbitration");
  if (e.controller_overflow) add("controller buffer overflow");
  if (e.protocol_violation) add("protocol violation");
  if (e.transceiver) add("transceiver problem");
  if (e.bus_error) add("bus error");
  if (e.restarted) add("controller restarted");
  if (e.tx_errors || e.rx_errors) {
    char c[40];
    std::snprintf(c, sizeof c, "tx errors %u, rx errors %u", e.tx_errors, e.rx_errors);
    add(c);
  }
  if (n == 0) add("unspecified error");
  return buf;
}

}  // namespace hndp::bridge

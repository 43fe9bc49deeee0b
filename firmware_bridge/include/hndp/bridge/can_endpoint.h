// A place frames go out and come in: a SocketCAN socket or a port on the
// in-process bus. The CANopen master only talks to this interface.
#pragma once

#include <cstdint>

#include "hndp/bridge/can_error.h"
#include "hndp/bridge/can_frame.h"
#include "hndp/bridge/clock.h"

namespace hndp::bridge {

enum class TxStatus {
  kSent,     // handed to the controller / bus
  kQueued,   // controller queue full (ENOBUFS): kept in the bounded retry queue
  kDropped,  // retry queue full or replaced: an older frame was discarded (see counters)
  kBusOff,   // controller is bus-off: nothing can be sent until it restarts
  kError,    // any other failure (interface down, ...)
};

const char* TxStatusName(TxStatus s);

struct EndpointCounters {
  uint64_t tx_frames = 0;
  uint64_t rx_frames = 0;
  uint64_t tx_queued = 0;    // ENOBUFS: frames parked in the retry queue
  uint64_t tx_replaced = 0;  // queued frame superseded by a newer one with the same id
  uint64_t tx_dropped = 0;   // queue full: oldest discarded
  uint64_t rx_overruns = 0;  // frames lost because our receive queue was full
  uint64_t error_frames = 0;
};

class CanEndpoint {
 public:
  virtual ~CanEndpoint() = default;
  virtual TxStatus Send(const CanFrame& frame) = 0;
  // Next received frame (data or error frame), waiting until `deadline_ns`
  // of `clock` at most. Returns false on timeout. deadline <= now polls.
  virtual bool Receive(CanFrame* out, int64_t deadline_ns, Clock& clock) = 0;
  // Latest controller state learnt from error frames or the transport.
  virtual CanBusState bus_state() const = 0;
  virtual const EndpointCounters& counters() const = 0;
};

}  // namespace hndp::bridge

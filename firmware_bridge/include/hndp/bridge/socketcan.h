// SocketCAN raw transport (Linux): classic and CAN FD frames, receive
// filters, error frames (CAN_RAW_ERR_FILTER) decoded into the bus state,
// non-blocking with poll() timeouts, kernel receive timestamps.
//
// ENOBUFS policy: the kernel's tx queue is full (typically nobody ACKs and
// the controller retransmits forever). We never block the control loop:
// the frame goes into a small bounded retry queue; a queued frame with the
// same CAN id is replaced (the newest target wins: an old position target
// is worthless); when the queue is full the oldest frame is dropped and
// counted. The queue is flushed before each new send and on Receive().
#pragma once

#include <array>
#include <string>

#include "hndp/bridge/can_endpoint.h"
#include "hndp/bridge/tx_retry_queue.h"

namespace hndp::bridge {

struct SocketCanOptions {
  bool fd = false;           // enable CAN_RAW_FD_FRAMES
  bool error_frames = true;  // CAN_RAW_ERR_FILTER: bus-off, passive, no-ACK, restarted, ...
  bool receive_own = false;  // CAN_RAW_RECV_OWN_MSGS
  bool timestamps = true;    // SO_TIMESTAMPING (software rx) or SO_TIMESTAMP fallback
  // Receive filters (id, mask) as in struct can_filter; empty = everything.
  int filter_count = 0;
  std::array<uint32_t, 16> filter_id{}, filter_mask{};
};

class SocketCanEndpoint final : public CanEndpoint {
 public:
  SocketCanEndpoint() = default;
  ~SocketCanEndpoint() override;
  SocketCanEndpoint(const SocketCanEndpoint&) = delete;
  SocketCanEndpoint& operator=(const SocketCanEndpoint&) = delete;

  // Opens and binds `iface`. Errors name the interface and the failing call,
  // e.g. "can0: socket(PF_CAN, SOCK_RAW, CAN_RAW): Address family not supported
  // by protocol (kernel without CAN support? modprobe can_raw)".
  bool Open(const std::string& iface, const SocketCanOptions& options, std::string* error);
  void Close();
  bool is_open() const { return fd_ >= 0; }

  TxStatus Send(const CanFrame& frame) override;
  bool Receive(CanFrame* out, int64_t deadline_ns, Clock& clock) override;
  CanBusState bus_state() const override { return state_; }
  const EndpointCounters& counters() const override { return counters_; }
  int queued() const { return queue_.size(); }
  int fd() const { return fd_; }

  // True if this kernel can create a CAN socket at all (for tests and --bus checks).
  static bool KernelHasCan(std::string* why);

 private:
  int Write(const CanFrame& f);  // 0, or errno
  void Flush();
  TxStatus Enqueue(const CanFrame& f);
  int fd_ = -1;
  bool fd_frames_ = false;
  std::string iface_;
  CanBusState state_ = CanBusState::kErrorActive;
  EndpointCounters counters_{};
  TxRetryQueue queue_;
};

}  // namespace hndp::bridge

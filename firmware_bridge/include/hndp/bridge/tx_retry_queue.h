// The ENOBUFS policy of the SocketCAN transport as a data structure: a
// bounded FIFO of frames the kernel could not take yet. A frame whose CAN id
// is already queued replaces the queued one in place (the newest target
// wins: a stale position target is worthless, and order on the bus is kept);
// when full, the oldest frame is dropped. Fixed capacity, no allocation.
#pragma once

#include <array>

#include "hndp/bridge/can_frame.h"

namespace hndp::bridge {

class TxRetryQueue {
 public:
  static constexpr int kCapacity = 32;
  enum class Result { kQueued, kReplaced, kDroppedOldest };

  Result Push(const CanFrame& f) {
    for (int i = 0; i < count_; ++i) {
      CanFrame& q = frames_[static_cast<size_t>((head_ + i) % kCapacity)];
      if (q.id == f.id && q.flags == f.flags) {
        q = f;
        return Result::kReplaced;
      }
    }
    Result r = Result::kQueued;
    if (count_ == kCapacity) {
      Pop();
      r = Result::kDroppedOldest;
    }
    frames_[static_cast<size_t>((head_ + count_) % kCapacity)] = f;
    ++count_;
    return r;
  }
  const CanFrame& front() const { return frames_[static_cast<size_t>(head_)]; }
  void Pop() {
    head_ = (head_ + 1) % kCapacity;
    --count_;
  }
  int size() const { return count_; }
  bool empty() const { return count_ == 0; }

 private:
  std::array<CanFrame, kCapacity> frames_{};
  int head_ = 0, count_ = 0;
};

}  // namespace hndp::bridge

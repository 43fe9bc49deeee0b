// An in-process CAN bus for tests and `--bus sim`: any number of endpoints
// and attached nodes (simulated drives), single-threaded, deterministic:
// frames are delivered in send order, to receivers in attach order.
// Faults can be injected per receiver: loss, delay, corruption, bus-off.
// Fixed-capacity queues: no allocation after construction.
#pragma once

#include <array>
#include <cstdint>

#include "hndp/bridge/can_endpoint.h"

namespace hndp::bridge {

class InProcBus;

// Something on the bus that reacts to frames synchronously (a simulated drive).
class BusNode {
 public:
  virtual ~BusNode() = default;
  // Called for every frame delivered to this node; may Send() through `port`.
  virtual void OnFrame(const CanFrame& frame, int64_t now_ns) = 0;
  // Called whenever bus time advances.
  virtual void OnTime(int64_t now_ns) = 0;
};

// Faults applied to frames arriving at one receiver.
struct LinkFaults {
  uint32_t id_mask = 0, id_match = 0;  // applies to frames with (id & mask) == match (0/0 = all)
  double loss_probability = 0;         // drop
  double corrupt_probability = 0;      // flip one bit of the payload
  int64_t delay_ns = 0;                // deliver later
  uint32_t seed = 1;
};

class InProcPort final : public CanEndpoint {
 public:
  TxStatus Send(const CanFrame& frame) override;
  bool Receive(CanFrame* out, int64_t deadline_ns, Clock& clock) override;
  CanBusState bus_state() const override { return state_; }
  const EndpointCounters& counters() const override { return counters_; }
  int index() const { return index_; }
  bool Empty() const { return head_ == tail_; }

 private:
  friend class InProcBus;
  static constexpr int kQueue = 512;
  void Push(const CanFrame& f);
  InProcBus* bus_ = nullptr;
  BusNode* node_ = nullptr;  // set: frames go to the node instead of the queue
  int index_ = -1;
  std::array<CanFrame, kQueue> queue_{};
  int head_ = 0, tail_ = 0;
  CanBusState state_ = CanBusState::kErrorActive;
  int64_t bus_off_until_ = -1;
  EndpointCounters counters_{};
};

class InProcBus {
 public:
  static constexpr int kMaxPorts = 24;
  InProcBus();
  InProcBus(const InProcBus&) = delete;
  InProcBus& operator=(const InProcBus&) = delete;

  // A port whose frames are read with Receive() (the master, a logger).
  InProcPort* AddEndpoint();
  // A port whose received frames are handed to `node` synchronously.
  InProcPort* Attach(BusNode* node);

  int64_t now() const { return now_; }
  // Advances bus time: delivers delayed frames, ends bus-off periods, ticks nodes.
  void AdvanceTo(int64_t now_ns);
  // Makes the clock advance the bus (every SleepUntil ends in AdvanceTo).
  void DriveWith(VirtualClock& clock);

  void SetFaults(const InProcPort* receiver, const LinkFaults& faults);
  void ClearFaults(const InProcPort* receiver);
  // Drops the next `count` frames with this id, for every receiver.
  void DropNext(uint32_t id, int count);
  // The port's controller goes bus-off for `duration_ns` (sends fail with
  // kBusOff) and receives a SocketCAN-style bus-off error frame; when the
  // period ends it receives a "restarted" error frame (like restart-ms).
  void InjectBusOff(InProcPort* port, int64_t duration_ns);

  uint64_t frames_on_bus() const { return frames_on_bus_; }

 private:
  friend class InProcPort;
  struct Pending {
    CanFrame frame;
    int from = -1;
    int to = -1;  // -1 = broadcast (not yet fanned out)
    int64_t at = 0;
  };
  static constexpr int kPending = 1024;
  TxStatus Submit(InProcPort* from, const CanFrame& frame);
  void Pump();
  void Deliver(const CanFrame& frame, int to);
  bool Matches(const LinkFaults& f, uint32_t id) const { return (id & f.id_mask) == f.id_match; }
  double NextRandom(int port);

  std::array<InProcPort, kMaxPorts> ports_{};
  std::array<LinkFaults, kMaxPorts> faults_{};
  std::array<bool, kMaxPorts> has_faults_{};
  std::array<uint64_t, kMaxPorts> rng_{};
  int port_count_ = 0;
  std::array<Pending, kPending> pending_{};
  int pending_count_ = 0;
  bool pumping_ = false;
  int64_t now_ = 0;
  uint32_t drop_id_ = 0;
  int drop_count_ = 0;
  uint64_t frames_on_bus_ = 0;
};

// A real clock that also advances the bus: `hndp stream --bus sim` runs the
// simulated drives in real time.
class InProcBusClock final : public Clock {
 public:
  InProcBusClock(Clock& inner, InProcBus& bus) : inner_(inner), bus_(bus) {
    bus.AdvanceTo(inner.Now());
  }
  int64_t Now() override { return inner_.Now(); }
  void SleepUntil(int64_t t) override {
    inner_.SleepUntil(t);
    bus_.AdvanceTo(inner_.Now());
  }

 private:
  Clock& inner_;
  InProcBus& bus_;
};

}  // namespace hndp::bridge

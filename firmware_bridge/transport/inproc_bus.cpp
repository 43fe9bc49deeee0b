#include "hndp/bridge/inproc_bus.h"

#include <linux/can/error.h>

#include <algorithm>

namespace hndp::bridge {

const char* TxStatusName(TxStatus s) {
  switch (s) {
    case TxStatus::kSent:
      return "sent";
    case TxStatus::kQueued:
      return "queued (ENOBUFS)";
    case TxStatus::kDropped:
      return "dropped";
    case TxStatus::kBusOff:
      return "bus-off";
    case TxStatus::kError:
      return "error";
  }
  return "?";
}

TxStatus InProcPort::Send(const CanFrame& frame) { return bus_->Submit(this, frame); }

bool InProcPort::Receive(CanFrame* out, int64_t deadline_ns, Clock& clock) {
  for (;;) {
    if (head_ != tail_) {
      *out = queue_[static_cast<size_t>(head_)];
      head_ = (head_ + 1) % kQueue;
      ++counters_.rx_frames;
      if (out->error()) {
        ++counters_.error_frames;
        state_ = DecodeErrorFrame(*out).state;
      }
      return true;
    }
    const int64_t now = clock.Now();
    if (now >= deadline_ns) return false;
    // Nothing yet: let time pass in small steps so drives can answer.
    clock.SleepUntil(std::min(deadline_ns, now + 100000));
  }
}

void InProcPort::Push(const CanFrame& f) {
  const int next = (tail_ + 1) % kQueue;
  if (next == head_) {
    ++counters_.rx_overruns;
    return;
  }
  queue_[static_cast<size_t>(tail_)] = f;
  tail_ = next;
}

InProcBus::InProcBus() {
  for (int i = 0; i < kMaxPorts; ++i)
    rng_[static_cast<size_t>(i)] = 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(i);
}

InProcPort* InProcBus::AddEndpoint() { return Attach(nullptr); }

InProcPort* InProcBus::Attach(BusNode* node) {
  if (port_count_ >= kMaxPorts) return nullptr;
  InProcPort& p = ports_[static_cast<size_t>(port_count_)];
  p.bus_ = this;
  p.node_ = node;
  p.index_ = port_count_++;
  return &p;
}

static void AdvanceHook(void* ctx, int64_t now) { static_cast<InProcBus*>(ctx)->AdvanceTo(now); }

void InProcBus::DriveWith(VirtualClock& clock) { clock.set_hook(&AdvanceHook, this); }

void InProcBus::SetFaults(const InProcPort* receiver, const LinkFaults& faults) {
  const auto i = static_cast<size_t>(receiver->index());
  faults_[i] = faults;
  has_faults_[i] = true;
  rng_[i] = faults.seed * 0x9E3779B97F4A7C15ull + 1;
}

void InProcBus::ClearFaults(const InProcPort* receiver) {
  has_faults_[static_cast<size_t>(receiver->index())] = false;
}

void InProcBus::DropNext(uint32_t id, int count) {
  drop_id_ = id;
  drop_count_ = count;
}

double InProcBus::NextRandom(int port) {
  // xorshift64*: deterministic per receiver.
  uint64_t& x = rng_[static_cast<size_t>(port)];
  x ^= x >> 12;
  x ^= x << 25;
  x ^= x >> 27;
  return static_cast<double>((x * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

static CanFrame ErrorFrame(uint32_t cls, uint8_t ctrl) {
  CanFrame f;
  f.flags = CanFrame::kError;
  f.id = cls;
  f.len = 8;
  f.data[1] = ctrl;
  return f;
}

void InProcBus::InjectBusOff(InProcPort* port, int64_t duration_ns) {
  port->state_ = CanBusState::kBusOff;
  port->bus_off_until_ = now_ + duration_ns;
  CanFrame e = ErrorFrame(CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_PASSIVE);
  e.data[6] = 255;
  e.timestamp_ns = now_;
  if (port->node_ == nullptr) port->Push(e);
}

TxStatus InProcBus::Submit(InProcPort* from, const CanFrame& frame) {
  if (from->state_ == CanBusState::kBusOff) return TxStatus::kBusOff;
  if (pending_count_ >= kPending) {
    ++from->counters_.tx_dropped;
    return TxStatus::kDropped;
  }
  Pending& p = pending_[static_cast<size_t>(pending_count_++)];
  p.frame = frame;
  p.frame.timestamp_ns = now_;
  p.from = from->index();
  p.to = -1;
  p.at = now_;
  ++from->counters_.tx_frames;
  ++frames_on_bus_;
  Pump();
  return TxStatus::kSent;
}

void InProcBus::Deliver(const CanFrame& frame, int to) {
  InProcPort& p = ports_[static_cast<size_t>(to)];
  if (p.state_ == CanBusState::kBusOff) return;
  CanFrame f = frame;
  f.timestamp_ns = now_;
  if (p.node_ != nullptr)
    p.node_->OnFrame(f, now_);
  else
    p.Push(f);
}

void InProcBus::Pump() {
  if (pumping_) return;  // frames sent from inside a node's OnFrame are handled by this loop
  pumping_ = true;
  for (;;) {
    int pick = -1;
    for (int i = 0; i < pending_count_; ++i) {
      if (pending_[static_cast<size_t>(i)].at <= now_) {
        pick = i;
        break;
      }
    }
    if (pick < 0) break;
    const Pending item = pending_[static_cast<size_t>(pick)];
    std::copy(pending_.begin() + pick + 1, pending_.begin() + pending_count_,
              pending_.begin() + pick);
    --pending_count_;
    if (item.to >= 0) {
      Deliver(item.frame, item.to);
      continue;
    }
    if (drop_count_ > 0 && item.frame.id == drop_id_ && !item.frame.error()) {
      --drop_count_;
      continue;
    }
    for (int to = 0; to < port_count_; ++to) {
      if (to == item.from) continue;
      const auto ti = static_cast<size_t>(to);
      CanFrame f = item.frame;
      if (has_faults_[ti] && Matches(faults_[ti], f.id)) {
        const LinkFaults& lf = faults_[ti];
        if (lf.loss_probability > 0 && NextRandom(to) < lf.loss_probability) continue;
        if (lf.corrupt_probability > 0 && f.len > 0 && NextRandom(to) < lf.corrupt_probability) {
          const int bit = static_cast<int>(NextRandom(to) * f.len * 8) % (f.len * 8);
          f.data[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
        }
        if (lf.delay_ns > 0 && pending_count_ < kPending) {
          Pending& d = pending_[static_cast<size_t>(pending_count_++)];
          d.frame = f;
          d.from = item.from;
          d.to = to;
          d.at = now_ + lf.delay_ns;
          continue;
        }
      }
      Deliver(f, to);
    }
  }
  pumping_ = false;
}

void InProcBus::AdvanceTo(int64_t now_ns) {
  if (now_ns < now_) return;
  now_ = now_ns;
  for (int i = 0; i < port_count_; ++i) {
    InProcPort& p = ports_[static_cast<size_t>(i)];
    if (p.bus_off_until_ >= 0 && now_ >= p.bus_off_until_) {
      p.bus_off_until_ = -1;
      p.state_ = CanBusState::kErrorActive;
      CanFrame e = ErrorFrame(CAN_ERR_RESTARTED, 0);
      e.timestamp_ns = now_;
      if (p.node_ == nullptr) p.Push(e);
    }
  }
  Pump();
  for (int i = 0; i < port_count_; ++i) {
    InProcPort& p = ports_[static_cast<size_t>(i)];
    if (p.node_ != nullptr) p.node_->OnTime(now_);
  }
  Pump();
}

}  // namespace hndp::bridge

#include "hndp/bridge/streamer.h"

#include <cmath>
#include <cstdio>

namespace hndp::bridge {

Streamer::Streamer(CanopenMaster& master, Clock& clock, const StreamOptions& options)
    : master_(master), clock_(clock), opt_(options) {}

void Streamer::Start(const TrajectoryFeed& feed) {
  feed_ = &feed;
  double start[16];
  for (int j = 0; j < master_.joints(); ++j) start[j] = q_[j] = master_.measured_rad(j);
  sampler_.Reset(feed.view(), start);
  period_ns_ = static_cast<int64_t>(std::llround(master_.period() * 1e9));
  traj_cycles_ = static_cast<uint64_t>(std::ceil(sampler_.duration() / master_.period() - 1e-9));
  hold_cycles_ = static_cast<uint64_t>(std::ceil(opt_.hold_s / master_.period() - 1e-9));
  jitter_.Reserve(static_cast<int64_t>(traj_cycles_ + hold_cycles_ + opt_.stop_cycles + 8),
                  period_ns_);
  cycle_ = 0;
  t0_ = clock_.Now();
  stop_requested_.store(false);
  state_ = StreamState::kRunning;
}

void Streamer::Finish(bool fault) {
  if (fault) {
    // The quick stop went out in this cycle; repeat it, then disable.
    stop_left_ = opt_.stop_cycles;
    state_ = StreamState::kStopping;
    if (stop_left_ == 0) Stopping();
  } else {
    master_.SendControlwordAll(cia402::kCwShutdown);
    state_ = StreamState::kDone;
  }
}

void Streamer::Stopping() {
  if (stop_left_ > 0) {
    --stop_left_;
    master_.QuickStopAll();
    return;
  }
  master_.SendControlwordAll(cia402::kCwDisableVoltage);
  state_ = StreamState::kFaulted;
}

StreamState Streamer::Step() {
  if (state_ != StreamState::kRunning && state_ != StreamState::kStopping) return state_;
  const int64_t deadline = t0_ + static_cast<int64_t>(cycle_ + 1) * period_ns_;
  clock_.SleepUntil(deadline);
  jitter_.Add(clock_.Now() - deadline);
  ++cycle_;
  if (state_ == StreamState::kStopping) {
    Stopping();
    return state_;
  }
  if (stop_requested_.load(std::memory_order_relaxed)) {
    master_.Abort(FaultCause::kOperatorStop, "stop requested (SIGINT): quick stop");
    Finish(true);
    return state_;
  }
  const double t = static_cast<double>(cycle_) * master_.period();
  const int needed = sampler_.KnotsNeeded(t);
  if (!feed_->closed() && feed_->published() < needed) {
    char msg[160];
    std::snprintf(msg, sizeof msg,
                  "trajectory producer stalled: point %d not available at cycle %llu "
                  "(t = %.3f s, %d published)",
                  needed, static_cast<unsigned long long>(cycle_), t, feed_->published());
    master_.Abort(FaultCause::kProducerStalled, msg);
    Finish(true);
    return state_;
  }
  sampler_.Sample(t, q_);
  if (!master_.Cycle(q_)) {
    Finish(true);
    return state_;
  }
  if (cycle_ >= traj_cycles_ + hold_cycles_) Finish(false);
  return state_;
}

StreamState Streamer::Run() {
  while (Step() == StreamState::kRunning || state_ == StreamState::kStopping) {
  }
  return state_;
}

}  // namespace hndp::bridge

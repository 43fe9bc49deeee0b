// The streaming loop: at every absolute deadline (CLOCK_MONOTONIC,
// clock_nanosleep TIMER_ABSTIME — or a VirtualClock in tests) sample the
// trajectory, run one master cycle (RPDOs + SYNC), record the wake-up
// lateness. After the last point it holds the final target for `hold_s`,
// then switches the drives off (controlword 0x06). On a fault or a stop
// request the quick stop goes out in the same cycle; the loop then goes on
// (state kStopping) repeating quick stop for `stop_cycles` cycles, in case a
// frame was lost, and finally disables voltage (0x00): state kFaulted.
//
//   Streamer s(master, clock, opts);
//   s.Start(feed);
//   while (s.Step() == StreamState::kRunning) {}   // then s.Run() finishes a stop
//
// Step() is the unit of work: tests drive it with a VirtualClock, one cycle
// per call, no real time passes.
#pragma once

#include <atomic>
#include <cstdint>

#include "hndp/bridge/clock.h"
#include "hndp/bridge/hermite.h"
#include "hndp/bridge/jitter.h"
#include "hndp/bridge/master.h"
#include "hndp/trajectory.h"

namespace hndp::bridge {

// A trajectory whose points may be published progressively by a producer
// thread (e.g. a model that emits chunks). The consumer reads points
// [0, published()); Close() marks the end. Single producer, single consumer.
class TrajectoryFeed {
 public:
  explicit TrajectoryFeed(const TrajectoryView& view, int published = -1)
      : view_(view), published_(published < 0 ? view.points : published), closed_(published < 0) {}
  const TrajectoryView& view() const { return view_; }
  int published() const { return published_.load(std::memory_order_acquire); }
  bool closed() const { return closed_.load(std::memory_order_acquire); }
  void Publish(int points) { published_.store(points, std::memory_order_release); }
  void Close() {
    published_.store(view_.points, std::memory_order_release);
    closed_.store(true, std::memory_order_release);
  }

 private:
  TrajectoryView view_;
  std::atomic<int> published_;
  std::atomic<bool> closed_;
};

struct StreamOptions {
  double hold_s = 0.5;  // hold the final target this long
  int stop_cycles = 5;  // quick-stop repetitions after a fault
};

enum class StreamState { kIdle, kRunning, kStopping, kDone, kFaulted };

class Streamer {
 public:
  Streamer(CanopenMaster& master, Clock& clock, const StreamOptions& options = {});
  // The trajectory starts at the drives' measured position; the first
  // deadline is one period from now.
  void Start(const TrajectoryFeed& feed);
  StreamState Step();
  StreamState Run();
  // Thread/signal safe: the next Step quick-stops with kOperatorStop.
  void RequestStop() { stop_requested_.store(true, std::memory_order_relaxed); }

  StreamState state() const { return state_; }
  uint64_t cycle() const { return cycle_; }
  JitterSummary jitter() const { return jitter_.Summarize(); }
  // Target of the last cycle [rad].
  const double* last_target() const { return q_; }

 private:
  void Finish(bool fault);
  void Stopping();
  int stop_left_ = 0;
  CanopenMaster& master_;
  Clock& clock_;
  StreamOptions opt_;
  const TrajectoryFeed* feed_ = nullptr;
  HermiteSampler sampler_;
  JitterStats jitter_;
  std::atomic<bool> stop_requested_{false};
  StreamState state_ = StreamState::kIdle;
  int64_t t0_ = 0, period_ns_ = 0;
  uint64_t cycle_ = 0, hold_cycles_ = 0, traj_cycles_ = 0;
  double q_[16] = {};
};

}  // namespace hndp::bridge

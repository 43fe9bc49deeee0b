// Jitter of the streaming loop on this machine: MonotonicClock +
// clock_nanosleep(TIMER_ABSTIME), one master cycle per deadline (7 RPDOs +
// SYNC, 7 simulated drives answering over the in-process bus). Counters:
// wake-up lateness min/median/p99/max [us], overruns. Normal scheduling
// unless HNDP_BENCH_RT_PRIORITY is set (SCHED_FIFO needs CAP_SYS_NICE).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>

#include "hndp/bridge/realtime.h"
#include "sim_rig.h"

namespace hndp::bridge::test {
namespace {

const double kGoal[7] = {0.4, -0.3, 0.2, -1.9, 0.1, 1.9, 0.5};

void BM_StreamJitter(benchmark::State& state) {
  const double rate = static_cast<double>(state.range(0));
  const double seconds = 2.0;
  const char* prio = std::getenv("HNDP_BENCH_RT_PRIORITY");
  const RealtimeResult rt = EnterRealtime(prio ? std::atoi(prio) : 0, prio != nullptr);
  for (auto _ : state) {
    BusConfig cfg = PandaConfig();
    cfg.max_bus_load = 2.0;  // in-process bus: no bit rate (1 kHz x 7 nodes needs 167% of 1 Mbit/s)
    auto bus = std::make_unique<InProcBus>();
    MonotonicClock mono;
    InProcBusClock clock(mono, *bus);
    const std::vector<JointLimits> lim = PandaLimits();
    SimDriveBank drives(*bus, cfg, lim.data(), kPandaHome);
    drives.PowerOn(clock.Now());
    InProcPort* port = bus->AddEndpoint();
    CanopenMaster master(*port, clock, cfg, lim.data(), rate);
    if (!master.BringUp()) {
      state.SkipWithError(master.fault().message);
      return;
    }
    const int points = static_cast<int>(seconds / 0.02);
    std::vector<float> q = MinJerk(kPandaHome, kGoal, 7, points);
    TrajectoryView view{points, 7, 0.02, q.data(), nullptr, nullptr};
    TrajectoryFeed feed(view);
    Streamer s(master, clock, {0.0, 0});
    s.Start(feed);
    if (s.Run() != StreamState::kDone) {
      state.SkipWithError(master.fault().message);
      return;
    }
    const JitterSummary j = s.jitter();
    state.counters["cycles"] = static_cast<double>(j.count);
    state.counters["min_us"] = j.min_us;
    state.counters["median_us"] = j.median_us;
    state.counters["p99_us"] = j.p99_us;
    state.counters["max_us"] = j.max_us;
    state.counters["overruns"] = static_cast<double>(j.overruns);
  }
  state.SetLabel(rt.fifo ? "SCHED_FIFO" : "SCHED_OTHER");
}
BENCHMARK(BM_StreamJitter)
    ->Arg(50)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The floor: a bare absolute-deadline loop doing nothing, same clock and
// sleep call, measured in the same run (the machine's own wake-up latency).
void BM_BareSleepJitter(benchmark::State& state) {
  const int64_t period = static_cast<int64_t>(1e9 / static_cast<double>(state.range(0)));
  const int64_t cycles = static_cast<int64_t>(2e9 / static_cast<double>(period));
  for (auto _ : state) {
    MonotonicClock clock;
    JitterStats js;
    js.Reserve(cycles, period);
    int64_t deadline = clock.Now();
    for (int64_t i = 0; i < cycles; ++i) {
      deadline += period;
      clock.SleepUntil(deadline);
      js.Add(clock.Now() - deadline);
    }
    const JitterSummary j = js.Summarize();
    state.counters["cycles"] = static_cast<double>(j.count);
    state.counters["min_us"] = j.min_us;
    state.counters["median_us"] = j.median_us;
    state.counters["p99_us"] = j.p99_us;
    state.counters["max_us"] = j.max_us;
    state.counters["overruns"] = static_cast<double>(j.overruns);
  }
}
BENCHMARK(BM_BareSleepJitter)
    ->Arg(50)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// CPU cost of one master cycle incl. the 7 simulated drives' replies.
void BM_MasterCycle(benchmark::State& state) {
  auto rig = std::make_unique<Rig>(50.0);
  if (!rig->master->BringUp()) {
    state.SkipWithError(rig->master->fault().message);
    return;
  }
  double q[7];
  for (int j = 0; j < 7; ++j) q[j] = kPandaHome[j];
  int64_t t = rig->clock.Now();
  for (auto _ : state) {
    t += 20 * kNsPerMs;
    rig->clock.SleepUntil(t);
    if (!rig->master->Cycle(q)) state.SkipWithError(rig->master->fault().message);
  }
}
BENCHMARK(BM_MasterCycle);

}  // namespace
}  // namespace hndp::bridge::test

BENCHMARK_MAIN();

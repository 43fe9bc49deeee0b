// The paper's Fig. 7 (docs/RL.md, "Fig. 7"): every method on every task with
// several seeds at one env-step budget, as TrainingRuns in
// OUT/<task>/<method>/seed<k> (a finished run is reused, an unfinished one
// resumed), then per task a PNG of evaluation success vs env steps (mean
// over seeds, the seeds' min and max dashed) and a markdown table of the
// mean (and spread) success at 25, 50, 75 and 100 % of the budget, with the
// final success pooled over seeds and its 95 % Wilson interval.
#ifndef HNDP_RL_RL_BENCH_H_
#define HNDP_RL_RL_BENCH_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hndp/rl/rl_method.h"

namespace hndp::rl {

struct RlBenchOptions {
  std::vector<std::string> tasks = {"throw", "pick", "catch"};
  std::vector<RlMethod> methods = {RlMethod::kHndp, RlMethod::kNdp, RlMethod::kPpo, RlMethod::kDnc};
  int seeds = 3;  // 1..seeds
  int64_t steps = 100'000;
  int eval_episodes = 20;
  std::string out;
  std::function<void(const std::string&)> log;  // one line per chunk (may be empty)
};

inline constexpr int kMaxBenchSeeds = 100;

struct RlBenchResult {
  std::string table;               // markdown (also OUT/fig7_table.md)
  std::vector<std::string> files;  // written: fig7_<task>.png, fig7_table.md
};

// RunError (training_run.h) on bad options or folders.
RlBenchResult RunRlBench(const RlBenchOptions& options);

}  // namespace hndp::rl

#endif  // HNDP_RL_RL_BENCH_H_

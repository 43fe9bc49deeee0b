#include "hndp/rl/rl_bench.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "hndp/rl/success_interval.h"
#include "hndp/rl/training_run.h"
#include "hndp/trainer/atomic_file.h"
#include "hndp/trainer/plot.h"

namespace hndp::rl {

namespace {

struct Curves {
  std::vector<double> steps;
  std::vector<std::vector<double>> success;  // [seed][row]
  std::vector<double> final_return;          // [seed]
  int final_successes = 0, final_trials = 0;
};

std::string Percent(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f", 100 * v);
  return b;
}

}  // namespace

RlBenchResult RunRlBench(const RlBenchOptions& o) {
  if (o.tasks.empty() || o.methods.empty()) throw RunError("bench rl: no tasks or no methods");
  if (o.seeds < 1 || o.seeds > kMaxBenchSeeds)
    throw RunError("bench rl: seeds " + std::to_string(o.seeds) + " is outside [1, 100]");
  if (o.out.empty()) throw RunError("bench rl: no output folder");
  RlBenchResult result;
  std::string& t = result.table;
  t += "| task | method | success @25% | @50% | @75% | @100% | final success [95% CI] | final "
       "return |\n|---|---|---|---|---|---|---|---|\n";
  for (const std::string& task : o.tasks) {
    trainer::Figure fig;
    fig.columns = 1;
    fig.panel_width = 640;
    fig.panel_height = 400;
    trainer::Panel& panel = fig.panels.emplace_back();
    panel.title =
        task + ": success, mean of " + std::to_string(o.seeds) + " seeds (dashed: min, max)";
    panel.x_label = "env steps";
    panel.y_label = "success";
    for (size_t mi = 0; mi < o.methods.size(); ++mi) {
      const RlMethod method = o.methods[mi];
      Curves c;
      for (int seed = 1; seed <= o.seeds; ++seed) {
        RunSettings s;
        s.task = task;
        s.method = method;
        s.steps = o.steps;
        s.seed = uint64_t(seed);
        s.eval_episodes = o.eval_episodes;
        const std::string dir =
            o.out + "/" + task + "/" + RlMethodName(method) + "/seed" + std::to_string(seed);
        const bool resume = std::filesystem::exists(dir + "/run.json");
        TrainingRun run(s, dir, resume);
        while (!run.finished()) {
          const RunLogRow r = run.Advance();
          if (o.log)
            o.log(task + " " + RlMethodName(method) + " seed " + std::to_string(seed) + ": " +
                  std::to_string(r.env_steps) + " steps, success " + Percent(r.eval_success) +
                  " %, return " + std::to_string(r.eval_return));
        }
        std::vector<double> succ;
        c.steps.clear();
        for (const RunLogRow& r : run.log()) {
          c.steps.push_back(double(r.env_steps));
          succ.push_back(r.eval_success);
        }
        c.success.push_back(succ);
        c.final_return.push_back(run.log().back().eval_return);
        c.final_successes += int(std::lround(run.log().back().eval_success * o.eval_episodes));
        c.final_trials += o.eval_episodes;
      }
      const size_t n = c.steps.size();
      std::vector<double> mean(n), lo(n), hi(n);
      for (size_t i = 0; i < n; ++i) {
        lo[i] = 1, hi[i] = 0;
        for (const auto& s : c.success) {
          mean[i] += s[i] / double(c.success.size());
          lo[i] = std::min(lo[i], s[i]);
          hi[i] = std::max(hi[i], s[i]);
        }
      }
      const trainer::PlotColor colour = trainer::PlotCycleColor(int(mi));
      panel.series.push_back({RlMethodName(method), c.steps, mean, colour, 2, false, false});
      if (o.seeds > 1) {
        panel.series.push_back({"", c.steps, lo, colour, 1, true, false});
        panel.series.push_back({"", c.steps, hi, colour, 1, true, false});
      }
      // The table: the last row at or before each fraction of the budget.
      t += "| " + task + " | " + RlMethodName(method) + " |";
      for (double f : {0.25, 0.5, 0.75, 1.0}) {
        const double target = f * double(o.steps);
        int row = -1;
        for (size_t i = 0; i < n; ++i)
          if (c.steps[i] <= target + 0.5) row = int(i);
        if (f == 1.0) row = int(n) - 1;
        if (row < 0) {
          t += " – |";
          continue;
        }
        double m = 0, var = 0;
        for (const auto& s : c.success) m += s[size_t(row)] / double(c.success.size());
        for (const auto& s : c.success) var += (s[size_t(row)] - m) * (s[size_t(row)] - m);
        const double sd = c.success.size() > 1 ? std::sqrt(var / double(c.success.size() - 1)) : 0;
        t += " " + Percent(m) + " ± " + Percent(sd) + " % |";
      }
      const SuccessInterval ci = WilsonInterval(c.final_successes, c.final_trials);
      double ret = 0;
      for (double r : c.final_return) ret += r / double(c.final_return.size());
      char b[160];
      std::snprintf(b, sizeof b, " %d/%d = %s %% [%s, %s] | %.2f |\n", c.final_successes,
                    c.final_trials, Percent(ci.rate).c_str(), Percent(ci.low).c_str(),
                    Percent(ci.high).c_str(), ret);
      t += b;
    }
    const std::string png = o.out + "/fig7_" + task + ".png";
    trainer::SaveFigurePng(fig, png);
    result.files.push_back(png);
  }
  t += "\nBudget " + std::to_string(o.steps) + " env steps per run (all learners), " +
       std::to_string(o.seeds) + " seeds, success over " + std::to_string(o.eval_episodes) +
       " deterministic evaluation episodes at fixed contexts; mean ± sd over seeds.\n";
  const std::string md = o.out + "/fig7_table.md";
  trainer::WriteFileAtomically(md, t);
  result.files.push_back(md);
  return result;
}

}  // namespace hndp::rl

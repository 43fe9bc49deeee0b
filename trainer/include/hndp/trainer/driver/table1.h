// The paper's Table I on the built-in simulated tasks: every method trained
// with the same trunk, observation and epoch budget, evaluated the same way
// (runtime Policy on held-out test scenes, the task's judge).
//
//   method            demos iters  config
//   NDP               1x    1      ndp head, no local-to-global
//   Vanilla NN        1x    1      vanilla head, no local-to-global
//   NDP               5x    1      ndp, 5 demos per region
//   Vanilla NN        5x    1
//   GPS               5x    1      vanilla head, local-to-global (free-trajectory locals)
//   H-NDP             5x    1      ndp, local-to-global, 5 demos per region
//   GPS               1x    K      vanilla, local-to-global, K rounds
//   H-NDP             1x    K      ndp, local-to-global, K rounds  (the paper's method)
//
// Budget parity: a 1-iteration method sees K x obs_per_region observations
// per region in its one round and trains K x epochs epochs.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "hndp/trainer/driver/evaluate.h"
#include "hndp/trainer/driver/train_config.h"

namespace hndp::trainer::driver {

struct Table1Method {
  std::string group;  // the paper's section row, e.g. "No local-to-global structure"
  std::string name;   // "NDP", "Vanilla NN", "GPS", "H-NDP"
  std::string head;   // "ndp" | "vanilla"
  bool local_to_global = false;
  int demos = 1;           // demos per region (1x / 5x)
  bool iterative = false;  // K rounds (else 1)
};
std::vector<Table1Method> Table1Methods();
// The method's config derived from the budget's base config.
TrainConfig MethodConfig(const Table1Method& m, const TrainConfig& base);

struct Table1Cell {
  std::string task, method;
  EvalResult test;
  std::vector<double> train_success, test_success;  // per round (iterative methods)
  double seconds = 0;
};

struct Table1Options {
  std::vector<std::string> tasks{"write", "scoop", "pour"};
  int trials = 10;
  std::string budget = "small";  // tiny | small | paper
  uint64_t seed = 1;
  std::string out_dir;  // PNGs + table1.md + table1.json ("" = none)
  bool progress = false;
  std::function<void(const std::string&)> log;
};

struct Table1Result {
  std::vector<Table1Method> methods;
  std::vector<std::string> tasks;
  std::vector<Table1Cell> cells;  // methods x tasks, row-major
  const Table1Cell* Cell(int method, int task) const {
    return &cells[size_t(method) * tasks.size() + task];
  }
};

Table1Result RunTable1(const Table1Options& options);
// Markdown in the paper's layout: success rate with 95% CI per task, then the
// same layout for the RMS jerk [rad/s^3].
std::string FormatTable1(const Table1Result& r, int trials);

}  // namespace hndp::trainer::driver

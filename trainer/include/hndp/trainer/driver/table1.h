// The paper's Table I on the built-in simulated tasks: every method trained
// with the same trunk, observation and epoch budget, evaluated the same way
// (runtime Policy on held-out test scenes, the task's judge). Its figures are
// the protocol's test scenes (scene_seeds.h), measured on each cell's model
// every run; the `trials` validation scenes training watched are shown apart.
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
//
// Resumable (a paper-budget table takes a day): with an out_dir every finished
// cell is kept in out_dir/cells/<task>-<method key>.json (+ its .hndp model)
// and reused by the next run with the same budget, seed and trials; a cell
// being trained checkpoints every epoch in out_dir/cells/<task>-<key>.work/
// and continues from there, giving the bytes of an uninterrupted run.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hndp/io/error.h"
#include "hndp/trainer/driver/evaluate.h"
#include "hndp/trainer/driver/scene_seeds.h"
#include "hndp/trainer/driver/train_config.h"

namespace hndp::trainer::driver {

struct Table1Method {
  std::string key;    // "hndp-1x-k", "ndp-5x", ... (`--methods`)
  std::string group;  // the paper's section row, e.g. "No local-to-global structure"
  std::string name;   // "NDP", "Vanilla NN", "GPS", "H-NDP"
  nn::HeadType head = nn::HeadType::kNdp;  // kNdp | kVanilla
  bool local_to_global = false;
  int demos = 1;           // demos per region (1x / 5x)
  bool iterative = false;  // K rounds (else 1)
};
std::vector<Table1Method> Table1Methods();
// The method's config derived from the budget's base config.
TrainConfig MethodConfig(const Table1Method& m, const TrainConfig& base);

struct Table1Cell {
  bool done = false;    // false: not run (filtered out by `methods`, or stopped)
  bool reused = false;  // read from out_dir/cells instead of trained by this run
  std::string task, method;
  std::string finished_utc;  // when training finished (kept cells: provenance)
  // TrainerSourceFingerprint() of the build that trained it ("" in cells kept
  // before it was recorded): a table built over weeks shows its code per cell.
  std::string trainer_source;
  // The reported figure: the model on Table1Options::test_seeds, measured on
  // the kept model each run (trials 0: no model kept).
  EvalResult test;
  // The first `trials` validation scenes (seed 0), judged when training
  // finished and kept in the cell's JSON: what the presets were tuned on.
  EvalResult validation;
  // The test with the task's rate-limit check off (`hndp eval
  // --ignore-rate-limits`, a diagnostic): the motion judged alone, and its
  // over_rate_limits.
  EvalResult rates_off;
  // Per round (iterative methods): train regions, validation scenes.
  std::vector<double> train_success, test_success;
  double seconds = 0;
};

struct Table1Options {
  std::vector<std::string> tasks{"write", "scoop", "pour"};
  int trials = 10;  // validation scenes judged after each round (the kept cells' signature)
  // The scenes the table reports (`--test-scenes`), one per seed: the
  // protocol's test set unless asked otherwise; not part of the signature.
  std::vector<uint64_t> test_seeds = ParseSceneSeeds("test");
  std::string budget = "small";  // tiny | small | paper
  // Base config instead of the budget's preset (`--config`); its "budget"
  // field names the preset it started from.
  const TrainConfig* config = nullptr;
  std::vector<std::string> methods;  // keys to run (empty = all); others print as "-"
  // false: train nothing, the table from the cells kept in out_dir (one built
  // a task at a time, shown whole; `--report`). Needs out_dir.
  bool train = true;
  // A cell that trains this many epochs in this call stops there, and so does
  // the table (0 = no limit); the next call continues it from its checkpoint.
  int max_epochs = 0;
  uint64_t seed = 1;
  std::string out_dir;  // PNGs + table1.md + table1.json ("" = none)
  bool progress = false;
  std::function<void(const std::string&)> log;
};

struct Table1Result {
  std::vector<Table1Method> methods;
  // The table's: options.tasks, and in a training run with an out_dir every
  // other task with a cell kept there (shown, never trained; paper order).
  std::vector<std::string> tasks;
  std::vector<Table1Cell> cells;  // methods x tasks, row-major
  std::string test_scenes;        // SceneSeedsText of the test seeds
  bool complete = false;          // every cell is done
  bool stopped = false;           // a cell reached max_epochs (continue with another call)
  const Table1Cell* Cell(int method, int task) const {
    return &cells[size_t(method) * tasks.size() + task];
  }
};

// Throws Table1Error for an unknown method key, a kept cell made with another
// budget, config, seed or trials (naming the file and the field), or
// train = false without an out_dir.
struct Table1Error : hndp::InputError {
  using hndp::InputError::InputError;
};
Table1Result RunTable1(const Table1Options& options);
// Markdown in the paper's layout: test success rate with 95% CI per task, then
// the same layout for the RMS jerk [rad/s^3], for the success with the
// rate-limit check off (+ how many trajectories exceed a limit) and for the
// validation success (`trials` validation scenes per cell), then which
// trainer source trained the cells (one line when all agree, else one per cell).
std::string FormatTable1(const Table1Result& r, int trials);

}  // namespace hndp::trainer::driver

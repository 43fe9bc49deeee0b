// `hndp bench table1`: the paper's Table I on the built-in simulated tasks
// (docs/HNDP.md). Trains every method at the chosen budget, evaluates on
// held-out scenes, prints the table, writes PNGs (Fig. 4, Fig. 6) and JSON.
// Finished cells are kept in DIR/cells and reused; an interrupted cell
// continues from its checkpoint when the same command runs again. The table
// reports each cell's model on --test-scenes (default the protocol's test
// set, 100 scenes; docs/TASKS.md "Evaluation protocol"); --trials validation
// scenes are what training watched.
//   hndp bench table1 [--tasks write,scoop,pour] [--trials N] [--budget tiny|small|paper]
//                     [--config cfg.json] [--methods hndp-1x-k,...] [--out DIR] [--seed S]
//                     [--max-epochs N] [--progress] [--report] [--test-scenes test|LIST]
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include "cli.h"
#include "hndp/trainer/comm.h"
#include "hndp/trainer/driver/table1.h"
#include "hndp/trainer/task.h"

namespace {

using namespace hndp::trainer;
using namespace hndp::trainer::driver;

struct BenchOptions {
  std::string tasks = "write,scoop,pour";
  int trials = 10;
  std::string budget = "small";
  std::string config, methods;
  std::string out = "build/table1";
  std::string test_scenes = "test";
  uint64_t seed = 1;
  int max_epochs = 0;
  bool progress = false;
  bool report = false;
};

void RunTable1Cmd(const BenchOptions& o) {
  Table1Options t;
  t.tasks.clear();
  std::stringstream ss(o.tasks);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (!HasTask(name)) throw hndp::cli::UserError("--tasks: " + UnknownTaskMessage(name));
    t.tasks.push_back(name);
  }
  if (t.tasks.empty()) throw hndp::cli::UserError("--tasks: empty");
  if (o.trials < 1) throw hndp::cli::UserError("--trials must be >= 1");
  try {
    (void)BudgetPreset(o.budget);
  } catch (const ConfigError& e) {
    throw hndp::cli::UserError(std::string("--budget: ") + e.what());
  }
  TrainConfig cfg;
  if (!o.config.empty()) {
    cfg = ReadTrainConfig(o.config);
    t.config = &cfg;
  }
  std::stringstream ms(o.methods);
  while (std::getline(ms, name, ',')) t.methods.push_back(name);
  t.trials = o.trials;
  try {
    t.test_seeds = ParseSceneSeeds(o.test_scenes);
  } catch (const SceneSeedError& e) {
    throw hndp::cli::UserError(std::string("--test-scenes: ") + e.what());
  }
  if (CountValidationSeeds(t.test_seeds) > 0)
    throw hndp::cli::UserError("--test-scenes: " + SceneSeedsText(t.test_seeds) +
                               " includes validation seeds (0-99999); the table reports "
                               "scenes nothing tuned on");
  t.budget = o.config.empty() ? o.budget : cfg.budget;
  t.seed = o.seed;
  t.max_epochs = o.max_epochs;
  t.train = !o.report;
  if (o.report && o.out.empty())
    throw hndp::cli::UserError("--report: the table comes from the cells kept in --out; give one");
  t.out_dir = o.out;
  t.progress = o.progress || isatty(STDERR_FILENO);
  t.log = [](const std::string& l) { std::fprintf(stderr, "%s\n", l.c_str()); };
  // Under mpirun the cells are shared among the ranks; rank 0 prints the table.
  const bool lead = TrainingComm().lead();
  if (!lead) t.progress = false;
  const Table1Result r = RunTable1(t);
  if (!lead) return;
  std::printf("%s", FormatTable1(r, o.trials).c_str());
  if (!o.out.empty())
    std::printf(
        "wrote %s/table1.md, table1.json, fig6_success_vs_round.png, fig4_<task>_joints.png\n",
        o.out.c_str());
}

hndp::cli::Registrar reg("bench", [](CLI::App& app) {
  auto* b = app.add_subcommand("bench", "training benchmarks (the paper's Table I)");
  b->require_subcommand(1);
  auto o = std::make_shared<BenchOptions>();
  auto* t = b->add_subcommand("table1", "train every Table I method, evaluate on held-out scenes");
  t->add_option("--tasks", o->tasks, "comma-separated: write,scoop,pour")->capture_default_str();
  t->add_option("--trials", o->trials,
                "validation scenes judged after each round (kept cells' signature)")
      ->capture_default_str();
  t->add_option("--budget", o->budget, "tiny | small | paper")->capture_default_str();
  t->add_option("--config", o->config, "base training config JSON instead of --budget's preset");
  t->add_option("--methods", o->methods,
                "comma-separated keys to train (default all): ndp-1x, vanilla-1x, ndp-5x, "
                "vanilla-5x, gps-5x, hndp-5x, gps-1x-k, hndp-1x-k");
  t->add_option("--out", o->out,
                "folder for table1.md/json, the PNGs and the kept cells (\"\" = none)")
      ->capture_default_str();
  t->add_option("--seed", o->seed, "seed")->capture_default_str();
  t->add_option("--test-scenes", o->test_scenes,
                "the scenes the table reports: test (seeds 100000-100099) or seeds like "
                "100000-100299")
      ->capture_default_str();
  t->add_option("--max-epochs", o->max_epochs,
                "stop a cell after N epochs of this call (the same command continues it)");
  t->add_flag("--progress", o->progress, "progress bars on stderr");
  t->add_flag("--report", o->report,
              "train nothing: the table, JSON and Fig. 6 from the cells kept in --out (a table "
              "built one task at a time, shown whole)");
  t->callback([o] { hndp::cli::RunMpiJob([&] { RunTable1Cmd(*o); }); });
});

}  // namespace

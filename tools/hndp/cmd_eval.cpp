// `hndp eval`: judge trajectories on held-out scenes of a simulated task.
//   hndp eval --task scoop --split test --trajectories DIR [--trials N] [--plots DIR]
// DIR holds one CSV per scene, named <split>-<region>-<trial>.csv (e.g.
// test-03-0.csv; t,j1..j7, 350 points at 50 Hz, optional t = 0 row); trial t
// is the scene SampleScene(split, region, round 0, seed t). Prints the success
// rate with a 95 % Wilson interval and the failure reasons; exit 1 if any
// scene fails. Running a model (--model m.hndp) is not wired up yet.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "cli.h"
#include "hndp/trainer/dataset.h"
#include "hndp/trainer/demo_csv.h"
#include "hndp/trainer/task.h"

namespace {

using namespace hndp::trainer;
namespace fs = std::filesystem;

struct EvalOptions {
  std::string task = "scoop";
  std::string split = "test";
  std::string model;
  std::string trajectories;
  std::string plots;
  int trials = 1;
};

// Wilson score interval for k successes in n trials, z = 1.96.
std::pair<double, double> Wilson(int k, int n) {
  if (n == 0) return {0, 1};
  const double z = 1.959964, p = static_cast<double>(k) / n;
  const double den = 1 + z * z / n;
  const double mid = (p + z * z / (2 * n)) / den;
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / den;
  return {std::max(0.0, mid - half), std::min(1.0, mid + half)};
}

void RunEval(const EvalOptions& o) {
  std::unique_ptr<Task> task;
  try {
    task = MakeTask(o.task);
  } catch (const std::invalid_argument& e) {
    throw hndp::cli::UserError(std::string("--task: ") + e.what());
  }
  Split split;
  try {
    split = ParseSplit(o.split);
  } catch (const std::invalid_argument& e) {
    throw hndp::cli::UserError(std::string("--split: ") + e.what());
  }
  if (!o.model.empty()) {
    throw hndp::cli::UserError(
        "--model: running a model inside eval is not implemented yet; run the model, write one "
        "CSV per scene and pass --trajectories DIR");
  }
  if (o.trajectories.empty()) throw hndp::cli::UserError("--trajectories DIR is required");
  if (o.trials < 1) throw hndp::cli::UserError("--trials must be >= 1");
  if (!o.plots.empty()) fs::create_directories(o.plots);
  int ok = 0, n = 0;
  std::map<std::string, int> reasons;
  for (int r = 0; r < task->RegionCount(split); ++r) {
    for (int t = 0; t < o.trials; ++t) {
      char name[64];
      std::snprintf(name, sizeof name, "%s-%02d-%d.csv", SplitName(split), r, t);
      const std::string path = (fs::path(o.trajectories) / name).string();
      const Scene scene = task->SampleScene(split, r, 0, static_cast<uint64_t>(t));
      JointTrajectory traj;
      try {
        traj = ReadTrajectoryCsv(path, scene);
      } catch (const FileFormatError& e) {
        throw hndp::cli::UserError(e.what());
      }
      const Verdict v = task->Judge(scene, traj);
      ++n;
      ok += v.success ? 1 : 0;
      std::printf("%s %s: %s%s%s\n", SplitName(split), name, v.success ? "success" : "FAILURE",
                  v.success ? "" : " - ", v.success ? "" : v.reasons.front().c_str());
      if (!v.success) {
        // Group reasons by their text before the first number.
        const std::string& first = v.reasons.front();
        reasons[first.substr(0, first.find_first_of("0123456789"))]++;
      }
      if (!o.plots.empty()) {
        cv::Mat pic = task->RenderOutcome(scene, traj);
        if (!pic.empty()) {
          std::string png = name;
          png.replace(png.size() - 4, 4, ".png");
          WriteImageAtomically((fs::path(o.plots) / png).string(), pic);
        }
      }
    }
  }
  const auto [lo, hi] = Wilson(ok, n);
  std::printf("%s %s: %d/%d succeeded = %.0f%% (95%% CI %.0f-%.0f%%, Wilson)\n",
              task->Name().c_str(), SplitName(split), ok, n, 100.0 * ok / n, 100 * lo, 100 * hi);
  for (const auto& [text, count] : reasons) std::printf("  %3d x %s...\n", count, text.c_str());
  if (ok < n) throw hndp::cli::ExitWith{hndp::cli::kExitFailure};
}

hndp::cli::Registrar reg("eval", [](CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  auto* s = app.add_subcommand("eval", "judge trajectories on a simulated task's scenes");
  s->add_option("--task", o->task, "scoop | pour | write")->capture_default_str();
  s->add_option("--split", o->split, "train | test")->capture_default_str();
  s->add_option("--model", o->model, "model file (not wired up yet: use --trajectories)");
  s->add_option("--trajectories", o->trajectories, "folder of <split>-<region>-<trial>.csv");
  s->add_option("--trials", o->trials, "trials (scene seeds) per region")->capture_default_str();
  s->add_option("--plots", o->plots, "write the tool path over each scene as PNG here");
  s->callback([o] { RunEval(*o); });
});

}  // namespace

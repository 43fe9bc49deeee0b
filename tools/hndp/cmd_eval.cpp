// `hndp eval`: judge a model, or recorded trajectories, on scenes of a simulated task.
//   hndp eval --task scoop --model m.hndp --split test --trials N [--plots DIR]
//     runs the model through the runtime (Model + Policy, exactly as on the
//     robot) on N scenes per region of the split, judges each, prints the
//     success rate with a 95 % Wilson interval, the failure reasons and the RMS
//     jerk; --plots writes per scene the joint trajectory vs the expert's and
//     the task's outcome picture (tool path over the scene / digit beside the
//     input). --scene-seed S draws other scenes of the same regions (camera,
//     light, object jitter; writing: other writers) than the default 0, which
//     the validation set starts with.
//   hndp eval --task pour --model m.hndp --scene-seeds test|validation|LIST
//     one scene per seed (LIST: "100000-100099", "3,5,7-9"; at most 10000),
//     seed s at held-out location s % locations: the evaluation protocol's
//     named sets (docs/TASKS.md, "Evaluation protocol"; `test` is what the
//     docs report, nothing tunes on it). Reports per location and overall.
//     --scenes-csv FILE (with --model on simulated scenes): per scene its
//     draw, verdict, metrics and the tool's lowest point vs the expert's.
//   hndp eval --task scoop --split test --trajectories DIR [--trials N] [--plots DIR]
//     DIR holds one CSV per scene, named <split>-<region>-<trial>.csv (e.g.
//     test-03-0.csv; t,j1..j7, 350 points at 50 Hz, optional t = 0 row), each
//     judged on the scene `--model` names the same way (its seed is printed;
//     `hndp sim render --split test --region 3 --seed S` draws it).
//   hndp eval --task write --model m.hndp --images DIR [--plots DIR]
//     runs the model on a folder of digit images from outside the simulator
//     (DIR/<digit>/*.png or DIR/<digit>_*.png; photos, scans, MNIST PNGs),
//     each converted as docs/WRITING.md "Outside images" says, and judges
//     that the robot wrote that digit.
//   Every form: exit 0 when every scene succeeded, 1 if any failed (the report
//   is printed either way), 2 on bad input (docs/FORMATS.md).
//   Under mpirun/srun the ranks share the scenes and rank 0 alone prints and
//   writes (docs/SCALE.md); the verdicts are those of one process.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "cli.h"
#include "hndp/model.h"
#include "hndp/trainer/atomic_file.h"
#include "hndp/trainer/comm.h"
#include "hndp/trainer/dataset.h"
#include "hndp/trainer/demo_csv.h"
#include "hndp/trainer/driver/evaluate.h"
#include "hndp/trainer/driver/hndp_driver.h"
#include "hndp/trainer/driver/scene_diagnostics.h"
#include "hndp/trainer/driver/scene_seeds.h"
#include "hndp/trainer/plot.h"
#include "hndp/trainer/task.h"
#include "hndp/trainer/writing/digit_photo.h"

namespace {

using namespace hndp::trainer;
namespace fs = std::filesystem;

// Rank 0 of an MPI job (or the one process) prints and writes.
bool Lead() { return TrainingComm().lead(); }

struct EvalOptions {
  std::string task = "scoop";
  std::string split = "test";
  std::string model;
  std::string trajectories;
  std::string plots;
  std::string images;
  int trials = 1;
  uint64_t scene_seed = driver::kHeldOutSeed;
  std::string scene_seeds;  // the protocol's sets or a list (overrides trials, scene_seed)
  std::string scenes_csv;   // per-scene diagnostics (SceneDiagnosticsCsv)
  bool trials_given = false;
  bool ignore_rate_limits = false;  // diagnostic: judge the motion, not its rates
};

// Why a scene failed, grouped by the text before the first number.
std::string ReasonKey(const Verdict& v) {
  const std::string& first = v.reasons.empty() ? std::string("no reason given") : v.reasons.front();
  return first.substr(0, first.find_first_of("0123456789"));
}

// Per joint: the model's trajectory against the expert's for the same scene.
void PlotAgainstExpert(const Task& task, const Scene& scene, const JointTrajectory& executed,
                       const std::string& path) {
  JointTrajectory expert;
  try {
    expert = task.ExpertDemo(scene);
  } catch (const std::exception&) {
    // The expert cannot plan every perturbed scene; plot the model alone then.
  }
  Figure fig;
  fig.title = task.Name() + " " + SplitName(scene.split) + " region " +
              std::to_string(scene.region) + ": model (blue) vs expert (orange)";
  fig.columns = 4;
  fig.panel_width = 360;
  fig.panel_height = 240;
  for (int j = 0; j < executed.dof; ++j) {
    Panel& p = fig.panels.emplace_back();
    p.title = "j" + std::to_string(j + 1);
    p.x_label = "t [s]";
    p.y_label = "q [rad]";
    auto series = [&](const JointTrajectory& tr, const char* label, PlotColor c) {
      Series s{label, {}, {}, c};
      s.x.push_back(0);
      s.y.push_back(scene.start_q[j]);
      for (int k = 0; k < tr.points(); ++k) {
        s.x.push_back((k + 1) * tr.period);
        s.y.push_back(tr.point(k)[j]);
      }
      return s;
    };
    p.series.push_back(series(executed, "model", kPlotBlue));
    if (expert.points() > 0) p.series.push_back(series(expert, "expert", kPlotOrange));
  }
  SaveFigurePng(fig, path);
}

// The model's bytes, checked by the runtime's loader first (a bad file is named
// the way every hndp command names it).
std::vector<uint8_t> ReadModel(const std::string& path) {
  const std::shared_ptr<hndp::Model> model = hndp::cli::LoadModel(path);
  return std::vector<uint8_t>(model->file_data(), model->file_data() + model->file_bytes());
}

// The runtime's refusal to run the model on the task's images, naming the
// model file, and the task the model was trained for when it is another.
hndp::cli::UserError RunFailure(const EvalOptions& o, const Task& task,
                                const std::vector<uint8_t>& bytes, const std::exception& e) {
  std::string msg = o.model + ": " + e.what();
  hndp::Model model;
  if (hndp::Model::LoadBytes(bytes.data(), bytes.size(), &model).ok()) {
    const std::string trained = model.provenance().task;
    if (!trained.empty() && trained != task.Name())
      msg += " (the model was trained for task '" + trained + "', --task is '" + task.Name() + "')";
  }
  return hndp::cli::UserError(msg);
}

// Runs the model through `evaluate`; the runtime's refusal becomes RunFailure.
driver::EvalResult RunModel(const EvalOptions& o, const Task& task,
                            const std::vector<uint8_t>& bytes,
                            const std::function<driver::EvalResult()>& evaluate) {
  try {
    return evaluate();
  } catch (const std::runtime_error& e) {
    throw RunFailure(o, task, bytes, e);
  }
}

// "test" or "test, scene seed 7": the summary line's name of the scenes.
std::string SceneSetName(const EvalOptions& o, Split split) {
  std::string what = SplitName(split);
  if (o.scene_seed != driver::kHeldOutSeed) what += ", scene seed " + std::to_string(o.scene_seed);
  return what;
}

// Simulated scenes at more than one location (writing: digit): each one's
// rate with its interval (a model that fails one place shows it here).
void ReportPerLocation(const Task& task, const driver::EvalResult& result) {
  std::map<int, std::pair<int, int>> tally;  // location -> successes, trials
  for (const driver::EvalTrial& t : result.details) {
    tally[t.scene.region].first += t.verdict.success ? 1 : 0;
    tally[t.scene.region].second += 1;
  }
  if (tally.size() < 2) return;
  std::printf("%s:", driver::WritesDigits(task) ? "per digit" : "per location");
  for (const auto& [region, st] : tally) {
    double lo = 0, hi = 1;
    driver::WilsonInterval(st.first, st.second, &lo, &hi);
    std::printf(" %02d %d/%d (%.0f-%.0f%%)%s", region, st.first, st.second, 100 * lo, 100 * hi,
                region == tally.rbegin()->first ? "\n" : ",");
  }
}

// Per trial a line, the plots, then the rate with its interval and the
// failure reasons grouped. `names[t]` names trial t in lines and plot files
// ("test-03-0.csv, scene seed 3" -> test-03-0_outcome.png).
void Report(const EvalOptions& o, const Task& task, const std::string& what,
            const driver::EvalResult& result, const std::vector<std::string>& names) {
  if (!o.plots.empty()) fs::create_directories(o.plots);
  std::map<std::string, int> reasons;
  for (size_t t = 0; t < result.details.size(); ++t) {
    const driver::EvalTrial& trial = result.details[t];
    const std::string& label = names[t];
    std::string file = label.substr(0, label.find(", "));
    std::replace(file.begin(), file.end(), '/', '_');
    const size_t dot = file.rfind('.');
    if (dot != std::string::npos && dot > 0) file.resize(dot);
    const char* name = label.c_str();
    std::printf("%s: %s%s%s (RMS jerk %.1f rad/s^3)\n", name,
                trial.verdict.success ? "success" : "FAILURE", trial.verdict.success ? "" : " - ",
                trial.verdict.success || trial.verdict.reasons.empty()
                    ? ""
                    : trial.verdict.reasons.front().c_str(),
                trial.rms_jerk);
    if (!trial.verdict.success) reasons[ReasonKey(trial.verdict)]++;
    if (!o.plots.empty()) {
      PlotAgainstExpert(task, trial.scene, trial.executed,
                        (fs::path(o.plots) / (file + "_joints.png")).string());
      cv::Mat pic = task.RenderOutcome(trial.scene, trial.executed);
      if (!pic.empty())
        WriteImageAtomically((fs::path(o.plots) / (file + "_outcome.png")).string(), pic);
    }
  }
  double lo = 0, hi = 1;
  driver::WilsonInterval(result.successes, result.trials, &lo, &hi);
  std::printf(
      "%s %s: %d/%d succeeded = %.0f%% (95%% CI %.0f-%.0f%%, Wilson), mean RMS jerk %.1f rad/s^3\n",
      task.Name().c_str(), what.c_str(), result.successes, result.trials, 100.0 * result.rate(),
      100 * lo, 100 * hi, result.rms_jerk);
  for (const auto& [text, count] : reasons) std::printf("  %3d x %s...\n", count, text.c_str());
  if (o.ignore_rate_limits) {
    if (result.over_rate_limits == 0)
      std::printf(
          "rate-limit check off: every trajectory is inside the velocity, acceleration "
          "and jerk limits\n");
    else
      std::printf(
          "rate-limit check off: %d/%d trajectories exceed a velocity, acceleration or jerk "
          "limit (%d of them succeeded); the runtime and the bridge refuse them\n",
          result.over_rate_limits, result.trials, result.over_rate_limits_succeeded);
  }
}

void WriteScenesCsv(const EvalOptions& o, const Task& task, const driver::EvalResult& result) {
  if (o.scenes_csv.empty()) return;
  WriteFileAtomically(o.scenes_csv, driver::SceneDiagnosticsCsv(task, result));
  std::printf("wrote %s (%zu scenes)\n", o.scenes_csv.c_str(), result.details.size());
}

void EvalModel(const EvalOptions& o, const Task& task, Split split) {
  const std::vector<uint8_t> bytes = ReadModel(o.model);
  const int regions = task.RegionCount(split);
  const driver::EvalResult result = RunModel(o, task, bytes, [&] {
    return driver::EvaluateModel(task, bytes, split, o.trials * regions, o.scene_seed);
  });
  std::vector<std::string> names;
  for (size_t t = 0; t < result.details.size(); ++t) {
    char name[64];
    std::snprintf(name, sizeof name, "%s-%02d-%zu", SplitName(split),
                  result.details[t].scene.region, t / regions);
    names.push_back(name);
  }
  if (Lead()) {
    Report(o, task, SceneSetName(o, split), result, names);
    ReportPerLocation(task, result);
    WriteScenesCsv(o, task, result);
  }
  if (result.successes < result.trials) throw hndp::cli::ExitWith{hndp::cli::kExitFailure};
}

// The model on the protocol's scenes: one per seed, named <split>-<location>-<k>
// for the k-th seed at that location.
void EvalSceneSeeds(const EvalOptions& o, const Task& task, Split split) {
  std::vector<uint64_t> seeds;
  try {
    seeds = driver::ParseSceneSeeds(o.scene_seeds);
  } catch (const driver::SceneSeedError& e) {
    throw hndp::cli::UserError(std::string("--scene-seeds: ") + e.what());
  }
  const std::vector<uint8_t> bytes = ReadModel(o.model);
  const driver::EvalResult result = RunModel(
      o, task, bytes, [&] { return driver::EvaluateSceneSeeds(task, bytes, split, seeds); });
  std::map<int, int> seen;  // location -> scenes so far
  std::vector<std::string> names;
  for (size_t t = 0; t < result.details.size(); ++t) {
    const int region = result.details[t].scene.region;
    names.push_back(hndp::cli::Format("%s-%02d-%d, scene seed %llu", SplitName(split), region,
                                      seen[region]++, (unsigned long long)seeds[t]));
  }
  std::string what =
      std::string(SplitName(split)) + ", scene seeds " + driver::SceneSeedsText(seeds);
  if (o.scene_seeds == "test" || o.scene_seeds == "validation")
    what += " (" + o.scene_seeds + " set)";
  if (Lead()) {
    Report(o, task, what, result, names);
    ReportPerLocation(task, result);
    WriteScenesCsv(o, task, result);
    const size_t tuned = driver::CountValidationSeeds(seeds);
    if (tuned > 0 && o.scene_seeds != "validation")
      std::printf(
          "note: %zu of these scenes have validation seeds (0-99999, what presets and A/B tests "
          "tune on); a figure to report uses --scene-seeds test\n",
          tuned);
  }
  if (result.successes < result.trials) throw hndp::cli::ExitWith{hndp::cli::kExitFailure};
}

// The model on a folder of outside digit images (writing).
void EvalImages(const EvalOptions& o, const Task& task) {
  std::vector<hndp::trainer::writing::DigitImageFile> files;
  std::vector<Scene> scenes;
  std::vector<std::string> names;
  try {
    files = hndp::trainer::writing::ListDigitImages(o.images);
    for (const auto& f : files) {
      scenes.push_back(task.SceneFromImage(f.path, f.digit));
      (void)task.RenderObservation(scenes.back());  // unreadable or blank: say so before running
      names.push_back(f.relative);
    }
  } catch (const std::exception& e) {
    throw hndp::cli::UserError(std::string("--images: ") + e.what());
  }
  const std::vector<uint8_t> bytes = ReadModel(o.model);
  const driver::EvalResult result =
      RunModel(o, task, bytes, [&] { return driver::EvaluateScenes(task, bytes, scenes); });
  if (Lead()) Report(o, task, "images", result, names);
  if (result.successes < result.trials) throw hndp::cli::ExitWith{hndp::cli::kExitFailure};
}

// Recorded trajectories, each judged on the scene `--model` names the same way.
void EvalTrajectories(const EvalOptions& o, const Task& task, Split split) {
  std::vector<driver::EvalTrial> trials;
  std::vector<std::string> names;
  const int regions = task.RegionCount(split);
  for (int r = 0; r < regions; ++r) {
    for (int t = 0; t < o.trials; ++t) {
      char name[64];
      std::snprintf(name, sizeof name, "%s-%02d-%d.csv", SplitName(split), r, t);
      driver::EvalTrial trial;
      // Printed, so `hndp sim render --split S --region R --seed N` draws the scene.
      const uint64_t seed = driver::EvalSceneSeed(o.scene_seed, r, t, regions);
      trial.scene = task.SampleScene(split, r, 0, seed);
      trial.executed = ReadTrajectoryCsv((fs::path(o.trajectories) / name).string(), trial.scene);
      trials.push_back(std::move(trial));
      names.push_back(std::string(name) + ", scene seed " + std::to_string(seed));
    }
  }
  const driver::EvalResult result = driver::JudgeTrials(task, std::move(trials));
  if (Lead()) Report(o, task, SceneSetName(o, split), result, names);
  if (result.successes < result.trials) throw hndp::cli::ExitWith{hndp::cli::kExitFailure};
}

void RunEval(const EvalOptions& o) {
  const std::unique_ptr<Task> task = hndp::cli::TaskFromFlag(o.task);
  task->SetRateLimitCheck(!o.ignore_rate_limits);
  const Split split = hndp::cli::SplitFromFlag(o.split);
  if (o.trials < 1 || o.trials > 1000)
    throw hndp::cli::UserError("--trials: must be in [1, 1000], got " + std::to_string(o.trials));
  if (!o.scenes_csv.empty()) hndp::cli::CheckOutputPath(o.scenes_csv, "--scenes-csv");
  if (!o.scene_seeds.empty()) {
    if (o.trials_given || o.scene_seed != driver::kHeldOutSeed)
      throw hndp::cli::UserError(
          "--scene-seeds lists the scenes; it does not take --trials or --scene-seed");
    if (o.model.empty() || !o.trajectories.empty() || !o.images.empty())
      throw hndp::cli::UserError("--scene-seeds runs a --model on simulated scenes only");
    return EvalSceneSeeds(o, *task, split);
  }
  if (!o.model.empty() && !o.trajectories.empty())
    throw hndp::cli::UserError("give either --model or --trajectories, not both");
  if (o.scene_seed != driver::kHeldOutSeed && !o.images.empty())
    throw hndp::cli::UserError("--scene-seed draws simulated scenes; --images are the scenes");
  if (!o.scenes_csv.empty() && (o.model.empty() || !o.images.empty()))
    throw hndp::cli::UserError("--scenes-csv describes a --model's simulated scenes only");
  if (!o.images.empty()) {
    if (o.model.empty()) throw hndp::cli::UserError("--images needs --model FILE");
    if (!o.trajectories.empty())
      throw hndp::cli::UserError("--images runs a model; it does not take --trajectories");
    return EvalImages(o, *task);
  }
  if (!o.model.empty()) return EvalModel(o, *task, split);
  if (o.trajectories.empty())
    throw hndp::cli::UserError("--model FILE or --trajectories DIR is required");
  return EvalTrajectories(o, *task, split);
}

hndp::cli::Registrar reg("eval", [](CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  auto* s = app.add_subcommand("eval",
                               "run a model (or judge trajectories) on a simulated task's scenes");
  s->add_option("--task", o->task, "scoop | pour | write")->capture_default_str();
  s->add_option("--split", o->split, "train | test")->capture_default_str();
  s->add_option("--model", o->model, "model file (.hndp) to run through the runtime");
  s->add_option("--trajectories", o->trajectories, "folder of <split>-<region>-<trial>.csv");
  s->add_option("--trials", o->trials, "trials (scene seeds) per region")
      ->capture_default_str()
      ->each([o](const std::string&) { o->trials_given = true; });
  s->add_option("--scene-seed", o->scene_seed,
                "draw other scenes of the regions (0: the first scenes of the validation set)")
      ->capture_default_str();
  s->add_option("--scene-seeds", o->scene_seeds,
                "test | validation | seeds like 100000-100099 or 3,5,7-9 (one scene each, at "
                "location seed % locations; docs/TASKS.md \"Evaluation protocol\")");
  s->add_option("--scenes-csv", o->scenes_csv,
                "write per scene its draw, verdict, metrics and the tool's lowest point (and the "
                "expert's) as CSV");
  s->add_option("--images", o->images,
                "write: folder of digit images DIR/<digit>/*.png or DIR/<digit>_*.png");
  s->add_option("--plots", o->plots, "write the tool path over each scene as PNG here");
  s->add_flag("--ignore-rate-limits", o->ignore_rate_limits,
              "diagnostic: do not fail trajectories for velocity, acceleration or jerk (the "
              "runtime and the bridge still refuse them)");
  s->callback([o] { hndp::cli::RunMpiJob([&] { RunEval(*o); }); });
});

}  // namespace

// `hndp sim`: the built-in simulated tasks (scoop, pour, write).
//   hndp sim demo    --task scoop --split train --region 3 [--round R --seed S] --out demo.csv
//   hndp sim render  --task scoop --split test --region 2 [--round R --seed S] --out scene.png
//   hndp sim judge   --task scoop --split test --region 2 --trajectory run.csv
//   hndp sim dataset --task scoop --split train --obs-per-region K --round R --seed S --out DIR
//   hndp sim digit-photos --out DIR [--per-style N] [--seed S]
//     photographed digits in fonts no model learns from, DIR/<digit>/<style>-<k>.png,
//     for `hndp eval --task write --images DIR` (docs/WRITING.md)
//   hndp sim mnist-held-out --out DIR [--per-digit N]
//     the held-out real MNIST digits (never trained on) as 100 x 100 PNGs,
//     DIR/<digit>/mnist-<index>.png, for the same eval (needs tools/bootstrap)
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "cli.h"
#include "hndp/trainer/atomic_file.h"
#include "hndp/trainer/dataset.h"
#include "hndp/trainer/demo_csv.h"
#include "hndp/trainer/input_range.h"
#include "hndp/trainer/task.h"
#include "hndp/trainer/writing/font_digits.h"
#include "hndp/trainer/writing/mnist_digits.h"

namespace {

using namespace hndp::trainer;

struct SimOptions {
  std::string task = "scoop";
  std::string split = "train";
  int region = 0;
  int round = 0;
  uint64_t seed = 0;
  bool nominal = false;
  std::string out;
  std::string trajectory;
  int per_style = 1;
  int per_digit = 20;
  int obs_per_region = 1;
};

std::unique_ptr<Task> OpenTask(const SimOptions& o) { return hndp::cli::TaskFromFlag(o.task); }

Split OpenSplit(const SimOptions& o) { return hndp::cli::SplitFromFlag(o.split); }

Scene OpenScene(const Task& task, const SimOptions& o) {
  const Split split = OpenSplit(o);
  // The same ceiling as `sim dataset --round` (-1 drew a scene silently).
  if (const std::string bad = OutOfRange(o.round, 0, 1000); !bad.empty())
    throw hndp::cli::UserError("--round: " + bad);
  if (o.region < 0 || o.region >= task.RegionCount(split)) {
    throw hndp::cli::UserError("--region: " + task.Name() + " has " +
                               std::to_string(task.RegionCount(split)) + " " + o.split +
                               " regions (0.." + std::to_string(task.RegionCount(split) - 1) +
                               "), got " + std::to_string(o.region));
  }
  return o.nominal ? task.NominalScene(split, o.region)
                   : task.SampleScene(split, o.region, o.round, o.seed);
}

void AddSceneOptions(CLI::App* s, SimOptions* o) {
  s->add_option("--task", o->task, "scoop | pour | write")->capture_default_str();
  s->add_option("--split", o->split, "train | test")->capture_default_str();
  s->add_option("--region", o->region, "region index within the split")->capture_default_str();
  s->add_option("--round", o->round, "refinement round (perturbations)")->capture_default_str();
  s->add_option("--seed", o->seed, "seed of the perturbations")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  s->add_flag("--nominal", o->nominal, "the unperturbed scene (ignores --round/--seed)");
}

void RunDemo(const SimOptions& o) {
  const auto task = OpenTask(o);
  const Scene scene = OpenScene(*task, o);
  const JointTrajectory demo = task->ExpertDemo(scene);
  WriteTrajectoryCsv(o.out, scene, demo);
  const Verdict v = task->Judge(scene, demo);
  std::printf("%s: expert demo %s (%d points at %.0f Hz) -> %s\n", o.out.c_str(),
              v.success ? "succeeds" : "FAILS", demo.points(), 1.0 / demo.period,
              v.success ? "ok" : v.reasons.front().c_str());
}

void RunRender(const SimOptions& o) {
  const auto task = OpenTask(o);
  const cv::Mat rgb = task->RenderObservation(OpenScene(*task, o));
  WriteImageAtomically(o.out, rgb);
  std::printf("%s: %dx%d %s\n", o.out.c_str(), rgb.cols, rgb.rows,
              rgb.channels() == 3 ? "RGB" : "gray");
}

void RunJudge(const SimOptions& o) {
  const auto task = OpenTask(o);
  const Scene scene = OpenScene(*task, o);
  const JointTrajectory traj = ReadTrajectoryCsv(o.trajectory, scene);
  const Verdict v = task->Judge(scene, traj);
  std::printf("%s %s region %d: %s\n", task->Name().c_str(), o.split.c_str(), o.region,
              v.success ? "SUCCESS" : "FAILURE");
  for (const auto& r : v.reasons) std::printf("  - %s\n", r.c_str());
  for (const auto& [k, val] : v.metrics) std::printf("  %s = %.4g\n", k.c_str(), val);
  if (!v.success) throw hndp::cli::ExitWith{hndp::cli::kExitFailure};
}

void RunDataset(const SimOptions& o) {
  const auto task = OpenTask(o);
  DatasetRequest req;
  req.split = OpenSplit(o);
  req.observations_per_region = o.obs_per_region;
  req.round = o.round;
  req.seed = o.seed;
  if (const std::string bad = OutOfRange(o.obs_per_region, 1, kMaxObservationsPerRegion);
      !bad.empty())
    throw hndp::cli::UserError("--obs-per-region: " + bad);
  if (const std::string bad = OutOfRange(o.round, 0, 1000); !bad.empty())
    throw hndp::cli::UserError("--round: " + bad);
  DatasetSummary s;
  try {
    s = WriteSimulatedDataset(*task, req, o.out);
  } catch (const DatasetError& e) {
    throw hndp::cli::UserError("--out " + std::string(e.what()));
  }
  std::printf("%s: %s %s, %d regions, %d observations, %d demos\n", o.out.c_str(),
              task->Name().c_str(), o.split.c_str(), s.regions, s.observations, s.demos);
}

void RunDigitPhotos(const SimOptions& o) {
  if (const std::string bad = OutOfRange(o.per_style, 1, 1000); !bad.empty())
    throw hndp::cli::UserError("--per-style: " + bad);
  namespace fs = std::filesystem;
  int n = 0;
  for (int d = 0; d < 10; ++d) {
    const fs::path dir = fs::path(o.out) / std::to_string(d);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw hndp::cli::UserError(dir.string() + ": " + ec.message());
    for (int s = 0; s < hndp::trainer::writing::kFontStyles; ++s)
      for (int k = 0; k < o.per_style; ++k, ++n)
        WriteImageAtomically(
            (dir / (hndp::trainer::writing::FontStyleName(s) + "-" + std::to_string(k) + ".png"))
                .string(),
            hndp::trainer::writing::FontDigitPhoto(d, s, o.seed * 1000 + k));
  }
  std::printf("%s: %d digit photos (10 digits x %d font styles x %d)\n", o.out.c_str(), n,
              hndp::trainer::writing::kFontStyles, o.per_style);
}

void RunMnistHeldOut(const SimOptions& o) {
  namespace w = hndp::trainer::writing;
  if (o.per_digit < 1 || o.per_digit > w::kMnistHeldOut)
    throw hndp::cli::UserError("--per-digit must be 1.." + std::to_string(w::kMnistHeldOut));
  const w::MnistDigits* m = &w::CachedMnistDigits();
  namespace fs = std::filesystem;
  for (int d = 0; d < 10; ++d) {
    const fs::path dir = fs::path(o.out) / std::to_string(d);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw hndp::cli::UserError(dir.string() + ": " + ec.message());
    for (int k = 0; k < o.per_digit; ++k)
      WriteImageAtomically(
          (dir / ("mnist-" + std::to_string(w::MnistDigits::TrainCount(d) + k) + ".png")).string(),
          w::MnistPhoto(m->HeldOut(d, k)));
  }
  std::printf("%s: %d held-out MNIST digits (10 x %d, 100 x 100, white on black)\n", o.out.c_str(),
              10 * o.per_digit, o.per_digit);
}

hndp::cli::Registrar reg("sim", [](CLI::App& app) {
  auto* sim =
      app.add_subcommand("sim", "built-in simulated tasks: demos, images, judges, datasets");
  sim->require_subcommand(1);
  auto o = std::make_shared<SimOptions>();
  auto* demo = sim->add_subcommand("demo", "write the expert's joint trajectory (CSV t,j1..j7)");
  AddSceneOptions(demo, o.get());
  demo->add_option("--out", o->out, "output CSV")->required();
  demo->callback([o] { RunDemo(*o); });
  auto* render = sim->add_subcommand("render", "write the webcam image of a scene (PNG)");
  AddSceneOptions(render, o.get());
  render->add_option("--out", o->out, "output PNG")->required();
  render->callback([o] { RunRender(*o); });
  auto* judge = sim->add_subcommand("judge", "judge an executed trajectory CSV in a scene");
  AddSceneOptions(judge, o.get());
  judge->add_option("--trajectory", o->trajectory, "CSV t,j1..j7 (350 points, optional t=0 row)")
      ->required();
  judge->callback([o] { RunJudge(*o); });
  auto* ds = sim->add_subcommand("dataset", "write a dataset (docs/FORMATS.md)");
  ds->add_option("--task", o->task, "scoop | pour | write")->capture_default_str();
  ds->add_option("--split", o->split, "train | test")->capture_default_str();
  ds->add_option("--obs-per-region", o->obs_per_region, "observations (images) per region")
      ->capture_default_str();
  ds->add_option("--round", o->round, "refinement round")->capture_default_str();
  ds->add_option("--seed", o->seed, "seed")->capture_default_str()->check(CLI::NonNegativeNumber);
  ds->add_option("--out", o->out, "output folder")->required();
  ds->callback([o] { RunDataset(*o); });
  auto* photos = sim->add_subcommand(
      "digit-photos", "photographed digits in fonts no model learns from (for eval --images)");
  photos->add_option("--per-style", o->per_style, "photos per digit and font style")
      ->capture_default_str();
  photos->add_option("--seed", o->seed, "seed")->capture_default_str();
  photos->add_option("--out", o->out, "output folder")->required();
  photos->callback([o] { RunDigitPhotos(*o); });
  auto* mnist = sim->add_subcommand("mnist-held-out",
                                    "the held-out real MNIST digits as PNGs (for eval --images)");
  mnist->add_option("--per-digit", o->per_digit, "digits per class (1..100)")
      ->capture_default_str();
  mnist->add_option("--out", o->out, "output folder")->required();
  mnist->callback([o] { RunMnistHeldOut(*o); });
});

}  // namespace

// `hndp train`: H-NDP (Algorithm 1) end to end, docs/HNDP.md.
//   hndp train (--task scoop | --data DIR) [--config cfg.json] --out model.hndp
//              [--checkpoint-dir D [--resume]] [--seed S] [--progress] [--max-epochs N]
//              [--models-dir D] [--pretrained-dir D] [--pretrain-digits mnist|DIR ...]
//   hndp train --round k --recordings DIR --labels L.csv --checkpoint-dir D
//              (--task T | --data DIR) [--config cfg.json] --out model-k+1.hndp
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli.h"
#include "hndp/io/atomic_file.h"
#include "hndp/model_builder.h"
#include "hndp/trainer/comm.h"
#include "hndp/trainer/dataset.h"
#include "hndp/trainer/driver/evaluate.h"
#include "hndp/trainer/driver/hndp_driver.h"
#include "hndp/trainer/task.h"

namespace {

using namespace hndp::trainer;
using namespace hndp::trainer::driver;
using hndp::trainer::Comm;
namespace fs = std::filesystem;

struct TrainOptions {
  std::string task, data, config, out, checkpoint_dir, models_dir, pretrained_dir;
  std::string recordings, labels;
  std::vector<std::string> pretrain_digits;
  int round = -1;
  bool resume = false, progress = false, timings = false;
  int max_epochs = 0;
  int eval_trials = 0;
  uint64_t seed = 1;
};

void WriteBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  hndp::io::WriteFileAtomic(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void RunTrain(const TrainOptions& o) {
  // Under mpirun/srun every rank runs this; the first alone prints and writes (docs/SCALE.md).
  const Comm& comm = TrainingComm();
  const bool lead = comm.lead();
  if (o.task.empty() == o.data.empty())
    throw hndp::cli::UserError("give exactly one of --task NAME or --data DIR");
  const bool robot_round = o.round >= 0;
  if (robot_round && (o.recordings.empty() || o.labels.empty() || o.checkpoint_dir.empty()))
    throw hndp::cli::UserError(
        "--round needs --recordings DIR, --labels L.csv and --checkpoint-dir D");
  if (!robot_round && (!o.recordings.empty() || !o.labels.empty()))
    throw hndp::cli::UserError("--recordings/--labels go with --round k");
  if (o.resume && o.checkpoint_dir.empty())
    throw hndp::cli::UserError("--resume needs --checkpoint-dir D (the run to continue)");
  if (o.resume && !fs::exists(fs::path(o.checkpoint_dir) / "train.ckpt"))
    throw hndp::cli::UserError("--resume: " + (fs::path(o.checkpoint_dir) / "train.ckpt").string() +
                               ": no checkpoint to continue from");
  // Every output path before any work: a typo fails now, not after training.
  hndp::cli::CheckOutputPath(o.out, "--out");
  TrainConfig cfg;
  std::unique_ptr<Task> task;
  std::unique_ptr<Dataset> dataset;
  TrainingInputs inputs;
  cfg = o.config.empty() ? BudgetPreset("small") : ReadTrainConfig(o.config);
  if (!o.pretrain_digits.empty()) cfg.pretrain_digits = o.pretrain_digits;
  if (!o.task.empty()) {
    task = hndp::cli::TaskFromFlag(o.task);
    inputs = InputsFromTask(*task, cfg, o.seed);
  } else {
    dataset = std::make_unique<Dataset>(LoadDataset(o.data));
    inputs = InputsFromDataset(*dataset, cfg, o.seed);
    size_t observations = 0;
    for (const auto& r : dataset->regions) observations += r.observations.size();
    // A simulated dataset: the simulator judges.
    if (HasTask(dataset->task_name)) task = MakeTask(dataset->task_name);
    if (lead)
      std::printf("%s: %s %s, %zu regions, %zu observations, robot %s (%d joints)%s\n",
                  o.data.c_str(), dataset->task_name.c_str(), dataset->split.c_str(),
                  dataset->regions.size(), observations, dataset->robot_name.c_str(),
                  dataset->robot.dof, task ? ", judged by the simulator" : "");
  }
  std::unique_ptr<ImageSource> sim_images;
  if (task) sim_images = std::make_unique<SimImageSource>(*task);
  FileImageSource images(sim_images.get());

  std::string ckpt;
  if (!o.checkpoint_dir.empty()) {
    std::error_code ec;
    fs::create_directories(o.checkpoint_dir, ec);
    if (ec) throw hndp::cli::UserError(o.checkpoint_dir + ": " + ec.message());
    ckpt = (fs::path(o.checkpoint_dir) / "train.ckpt").string();
  }
  std::unique_ptr<HndpTrainer> trainer;
  if ((o.resume || robot_round) && !ckpt.empty() && fs::exists(ckpt)) {
    trainer = HndpTrainer::Resume(ckpt, std::move(inputs), &images);
  } else {
    if (robot_round) throw hndp::cli::UserError(ckpt + ": no checkpoint (train round 0 first)");
    trainer = std::make_unique<HndpTrainer>(std::move(inputs), &images);
  }
  const TrainingState& st = trainer->state();
  if (robot_round && (st.phase != driver::TrainingPhase::kJudge || st.round != o.round))
    throw hndp::cli::UserError(ckpt + ": the run is at round " + std::to_string(st.round) +
                               " (phase " + driver::PhaseName(st.phase) + "); --round must be " +
                               std::to_string(st.round) + " after model " +
                               std::to_string(st.round) + " ran on the robot");

  std::unique_ptr<RoundExecutor> sim, rec;
  if (task) sim = std::make_unique<SimExecutor>(*task);
  if (robot_round) rec = std::make_unique<RecordingExecutor>(o.recordings, o.labels);
  RunOptions ro;
  ro.checkpoint_path = ckpt;
  ro.progress = lead && (o.progress || isatty(STDERR_FILENO));
  ro.max_epochs = o.max_epochs;
  ro.pretrained_dir = o.pretrained_dir;
  if (lead)
    ro.log = [](const std::string& line) {
      std::printf("%s\n", line.c_str()), std::fflush(stdout);
    };
  if (!o.models_dir.empty() && lead) {
    std::error_code ec;
    fs::create_directories(o.models_dir, ec);
    if (ec || !fs::is_directory(o.models_dir))
      throw hndp::cli::UserError("--models-dir " + o.models_dir + ": cannot create the folder");
    ro.on_model = [&o](int round, const std::vector<uint8_t>& bytes) {
      WriteBytes((fs::path(o.models_dir) / ("model-" + std::to_string(round) + ".hndp")).string(),
                 bytes);
    };
  }
  const int start_round = st.round;
  const bool finished = trainer->Run(
      [&](int round) -> RoundExecutor* {
        if (robot_round) return round == start_round ? rec.get() : nullptr;
        return sim.get();
      },
      ro);
  const bool have_model = finished || trainer->state().phase == driver::TrainingPhase::kJudge;
  // Collective parts first (every rank takes part), then rank 0 alone prints and writes.
  // Per phase and rank: bytes sent and received in the optimiser steps (comm.h).
  const PhaseTimes& times = trainer->times();
  const std::pair<const char*, const PhaseTimes::StepTraffic*> phases[] = {
      {"pretrain", &times.pretrain_traffic}, {"distill", &times.distill_traffic}};
  std::vector<double> traffic(4 * size_t(comm.size()), 0.0);
  if (o.timings) {
    for (size_t k = 0; k < 2; ++k) {
      traffic[4 * size_t(comm.rank()) + 2 * k] = double(phases[k].second->bytes.sent);
      traffic[4 * size_t(comm.rank()) + 2 * k + 1] = double(phases[k].second->bytes.received);
    }
    SumInRankOrder(TrainingComm(), &traffic);
  }
  if (have_model && o.eval_trials > 0 && !task)
    throw hndp::cli::UserError("--eval-trials needs a simulated task");
  EvalResult held_out;
  if (have_model && o.eval_trials > 0)
    held_out =
        EvaluateModel(*task, trainer->ModelBytes(), Split::kTest, o.eval_trials, kHeldOutSeed);
  if (!lead) return;
  if (o.timings) {
    const PhaseTimes& t = times;
    std::printf(
        "timings: fit %.2f s, pretrain %.2f s, distill %.2f s, judge %.2f s, %lld optimiser "
        "steps, %d ranks, %d parameters\n",
        t.fit, t.pretrain, t.distill, t.judge, (long long)t.steps, comm.size(),
        trainer->network().parameter_count());
    // Counted (comm.h), per rank and optimiser step: what docs/SCALE.md's model predicts.
    for (size_t k = 0; k < 2; ++k) {
      const PhaseTimes::StepTraffic& p = *phases[k].second;
      if (p.steps == 0) continue;
      std::printf("traffic per optimiser step, %s (%lld steps, %d parameters):", phases[k].first,
                  (long long)p.steps, p.parameters);
      for (int r = 0; r < comm.size(); ++r)
        std::printf("%s rank %d sent %.0f B, received %.0f B", r ? ";" : "", r,
                    traffic[4 * size_t(r) + 2 * k] / double(p.steps),
                    traffic[4 * size_t(r) + 2 * k + 1] / double(p.steps));
      std::printf("\n");
    }
  }
  if (!have_model) {
    std::printf("stopped after %d epochs at round %d (%s epoch %d); continue with --resume\n",
                o.max_epochs, trainer->state().round, driver::PhaseName(trainer->state().phase),
                trainer->state().epoch);
    return;
  }
  const std::vector<uint8_t> bytes = trainer->ModelBytes();
  WriteBytes(o.out, bytes);
  std::printf("%s: model %d of %s (%zu bytes)\n", o.out.c_str(), trainer->state().round,
              trainer->state().task.c_str(), bytes.size());
  if (o.eval_trials > 0) {
    const EvalResult& e = held_out;
    double lo, hi;
    WilsonInterval(e.successes, e.trials, &lo, &hi);
    std::printf(
        "held-out test: %d/%d succeeded (%.2f, 95%% CI [%.2f, %.2f]), RMS jerk %.1f rad/s^3\n",
        e.successes, e.trials, e.rate(), lo, hi, e.rms_jerk);
    for (const EvalTrial& t : e.details)
      std::printf("  %s-%02d: %s%s%s\n", SplitName(t.scene.split), t.scene.region,
                  t.verdict.success ? "success" : "fail", t.verdict.reasons.empty() ? "" : " - ",
                  t.verdict.reasons.empty() ? "" : t.verdict.reasons.front().c_str());
  }
  if (!finished)
    std::printf(
        "next: run %s on the robot in every training region, label the runs, then\n"
        "  hndp train --round %d --recordings DIR --labels L.csv --checkpoint-dir %s ...\n",
        o.out.c_str(), trainer->state().round, o.checkpoint_dir.c_str());
}

hndp::cli::Registrar reg("train", [](CLI::App& app) {
  auto o = std::make_shared<TrainOptions>();
  auto* t =
      app.add_subcommand("train", "H-NDP: local DMP fits + distilled global NDP (docs/HNDP.md)");
  t->add_option("--task", o->task, "built-in simulated task: scoop | pour | write");
  t->add_option("--data", o->data, "dataset folder (docs/FORMATS.md)");
  t->add_option("--config", o->config, "training config JSON (default: the small budget)");
  t->add_option("--out", o->out, "output model (.hndp)")->required();
  t->add_option("--checkpoint-dir", o->checkpoint_dir, "checkpoint every epoch into D/train.ckpt");
  t->add_flag("--resume", o->resume, "continue from D/train.ckpt");
  t->add_option("--seed", o->seed, "run seed")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  t->add_flag("--progress", o->progress, "progress bar on stderr even when not a terminal");
  t->add_flag("--timings", o->timings, "print the wall time of each phase at the end");
  t->add_option("--max-epochs", o->max_epochs, "stop after N epochs (continue with --resume)")
      ->check(CLI::Range(1, kMaxEpochs));
  t->add_option("--models-dir", o->models_dir, "also write every round's model-<k>.hndp here");
  t->add_option("--pretrained-dir", o->pretrained_dir,
                "keep the pretrained trunk in D; a run with the same pretraining inputs "
                "(another method or round count) starts from it");
  t->add_option("--pretrain-digits", o->pretrain_digits,
                "writing: real digits to pretrain on, 'mnist' (the default, the cached MNIST "
                "digits) or a folder laid out as for eval --images; repeat to pool them")
      ->take_all();
  t->add_option("--eval-trials", o->eval_trials,
                "simulated task: evaluate the final model on N held-out scenes")
      ->check(CLI::Range(0, 1000));
  t->add_option("--round", o->round, "robot: refine with round k's recordings -> model k+1")
      ->check(CLI::Range(0, kMaxRounds));
  t->add_option("--recordings", o->recordings,
                "robot: recording folder of round k (docs/RECORDING.md)");
  t->add_option("--labels", o->labels, "robot: labels CSV region,round,success[,run]");
  t->callback([o] { hndp::cli::RunMpiJob([&] { RunTrain(*o); }); });
});

}  // namespace

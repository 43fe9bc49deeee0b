// `hndp rl`: the RL half (docs/RL.md, "Command line").
//   hndp rl train --task throw|pick|catch --method hndp|ndp|ppo|dnc|mppo --steps N --seed S
//                 --out DIR [--resume] [--eval-episodes N] [--regions M] [--kl-alpha A]
//                 [--local-updates U] [--global-updates G]
//   hndp rl eval --model M.hndp [--task T] [--episodes N] [--context-seed S] [--frames DIR]
//   hndp bench rl --tasks throw,pick,catch --methods hndp,ndp,ppo,dnc --seeds 3 --steps N
//                 --out DIR
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "cli.h"
#include "hndp/rl/episode_seeding.h"
#include "hndp/rl/frames.h"
#include "hndp/rl/model_episode.h"
#include "hndp/rl/policy_export.h"
#include "hndp/rl/rl_bench.h"
#include "hndp/rl/success_interval.h"
#include "hndp/rl/training_run.h"

namespace {

using hndp::cli::Format;
using hndp::cli::UserError;
using namespace hndp::rl;

struct TrainFlags {
  RunSettings s;
  std::string method = "hndp", out;
  bool resume = false, progress = false;
};

std::string Duration(double seconds) {
  const long s = long(seconds + 0.5);
  return s >= 3600 ? Format("%ldh%02ldm", s / 3600, s / 60 % 60)
                   : Format("%ldm%02lds", s / 60, s % 60);
}

RlMethod ParseMethod(const std::string& name) {
  RlMethod m;
  if (!ParseRlMethod(name, &m))
    throw UserError("--method: unknown method '" + name + "' (hndp, ndp, ppo, dnc, mppo)");
  return m;
}

void RunTrain(TrainFlags f, const CLI::App& cmd) {
  if (f.out.empty()) throw UserError("--out DIR is required");
  RunSettings s = f.s;
  s.method = ParseMethod(f.method);
  if (f.resume) {
    // Flags not given come from the run; given ones must match it.
    try {
      RunSettings old = TrainingRun::ReadSettings(f.out);
      if (!cmd.count("--task")) s.task = old.task;
      if (!cmd.count("--method")) s.method = old.method;
      if (!cmd.count("--steps")) s.steps = old.steps;
      if (!cmd.count("--seed")) s.seed = old.seed;
      if (!cmd.count("--eval-episodes")) s.eval_episodes = old.eval_episodes;
      if (!cmd.count("--regions")) s.regions = old.regions;
      if (!cmd.count("--kl-alpha")) s.kl_alpha = old.kl_alpha;
      if (!cmd.count("--local-updates")) s.local_updates = old.local_updates;
      if (!cmd.count("--global-updates")) s.global_updates = old.global_updates;
      s.eval_seed = old.eval_seed;
      s.log_points = old.log_points;
    } catch (const RunError& e) {
      throw UserError(e.what());
    }
  }
  if (const std::string e = RunSettingsError(s); !e.empty()) throw UserError(e);
  std::unique_ptr<TrainingRun> run;
  try {
    run = std::make_unique<TrainingRun>(s, f.out, f.resume);
  } catch (const RunError& e) {
    throw UserError(e.what());
  }
  const int64_t start_steps = run->env_steps();
  const double start_wall = run->log().empty() ? 0 : run->log().back().wall_seconds;
  std::fprintf(
      stderr, "%s on %s, %lld env steps, seed %llu, %d chunks%s -> %s\n", RlMethodName(s.method),
      s.task.c_str(), (long long)s.steps, (unsigned long long)s.seed, run->chunks(),
      f.resume ? Format(" (resumed at chunk %d)", run->chunks_done()).c_str() : "", f.out.c_str());
  while (!run->finished()) {
    const RunLogRow r = run->Advance();
    const double session = r.wall_seconds - start_wall;
    const double rate = session > 0 ? double(r.env_steps - start_steps) / session : 0;
    const double eta = rate > 0 ? double(s.steps - r.env_steps) / rate : 0;
    std::fprintf(stderr,
                 "[%d/%d] %lld/%lld steps %3.0f%%  %.0f steps/s  eval success %.0f%% return "
                 "%.1f  train success %.0f%%  ETA %s\n",
                 r.chunk, run->chunks(), (long long)r.env_steps, (long long)s.steps,
                 100.0 * double(r.env_steps) / double(s.steps), rate, 100 * r.eval_success,
                 r.eval_return, 100 * r.train_success, Duration(std::max(0.0, eta)).c_str());
  }
  const RunLogRow& last = run->log().back();
  std::printf(
      "%s %s seed %llu: %lld env steps, eval success %.0f %%, mean return %.2f (%d "
      "episodes)\n",
      RlMethodName(s.method), s.task.c_str(), (unsigned long long)s.seed, (long long)last.env_steps,
      100 * last.eval_success, last.eval_return, s.eval_episodes);
  std::printf("wrote %s/run.json, log.jsonl, checkpoint.bin, policy.hndp\n", f.out.c_str());
}

struct EvalFlags {
  std::string model, task, frames;
  int episodes = 100;
  uint64_t context_seed = 1'000'003;
};

void RunEval(const EvalFlags& f) {
  if (f.episodes < 1 || f.episodes > kMaxEvalEpisodes)
    throw UserError(Format("--episodes %d is outside [1, %d]", f.episodes, kMaxEvalEpisodes));
  std::shared_ptr<hndp::Model> model = hndp::cli::LoadModel(f.model);
  std::string task = f.task.empty() ? model->provenance().task : f.task;
  const auto& tasks = TaskNames();
  if (std::find(tasks.begin(), tasks.end(), task) == tasks.end())
    throw UserError("--task: unknown task '" + task + "' (throw, pick, catch)");
  if (!f.frames.empty() && !std::filesystem::is_directory(f.frames))
    throw UserError("--frames " + f.frames + ": not a folder");
  ContextSeededEnv env(task, f.context_seed);
  std::unique_ptr<ModelController> controller;
  try {
    controller = std::make_unique<ModelController>(model, env.spec());
  } catch (const ModelEnvError& e) {
    throw UserError(f.model + ": " + e.what());
  }
  const auto contexts = EvaluationContexts(env.spec(), f.episodes, f.context_seed);
  int successes = 0;
  double ret = 0;
  for (const auto& c : contexts) {
    const EpisodeStats ep = RunModelEpisode(*controller, env, c);
    successes += ep.success;
    ret += ep.return_sum;
  }
  const SuccessInterval ci = WilsonInterval(successes, f.episodes);
  std::printf(
      "%s on %s: success %d/%d = %.1f %% [95%% CI %.1f, %.1f] (Wilson), mean return "
      "%.3f; contexts seed %llu\n",
      f.model.c_str(), task.c_str(), successes, f.episodes, 100 * ci.rate, 100 * ci.low,
      100 * ci.high, ret / f.episodes, (unsigned long long)f.context_seed);
  std::printf("plans %d, flagged by the runtime's safety check %d (executed; the env clips)\n",
              controller->plans(), controller->unsafe_plans());
  if (!f.frames.empty()) {
    // The first evaluation episode, its start state as above.
    env.jaco().Reseed(EpisodeSeed(f.context_seed, contexts[0]));
    controller->Restart();
    ModelController* c = controller.get();
    const RecordedEpisode rec = RecordEpisode(
        env.jaco(), contexts[0],
        [c](std::span<const double> obs, std::span<double> action) { c->Act(obs, action); },
        f.frames);
    std::printf("wrote %zu frames to %s (return %.3f, %s)\n", rec.files.size(), f.frames.c_str(),
                rec.episode_return, rec.success ? "success" : "no success");
  }
}

struct BenchFlags {
  std::string tasks = "throw,pick,catch", methods = "hndp,ndp,ppo,dnc", out = "build/bench-rl";
  int seeds = 3, eval_episodes = 20;
  int64_t steps = 100'000;
};

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(item);
  return out;
}

void RunBench(const BenchFlags& f) {
  RlBenchOptions o;
  o.tasks = Split(f.tasks);
  const auto& tasks = TaskNames();
  for (const std::string& t : o.tasks)
    if (std::find(tasks.begin(), tasks.end(), t) == tasks.end())
      throw UserError("--tasks: unknown task '" + t + "' (throw, pick, catch)");
  o.methods.clear();
  for (const std::string& m : Split(f.methods)) o.methods.push_back(ParseMethod(m));
  if (o.tasks.empty() || o.methods.empty()) throw UserError("--tasks and --methods: give some");
  if (f.seeds < 1 || f.seeds > kMaxBenchSeeds)
    throw UserError(Format("--seeds %d is outside [1, %d]", f.seeds, kMaxBenchSeeds));
  RunSettings probe;
  probe.steps = f.steps;
  probe.eval_episodes = f.eval_episodes;
  if (const std::string e = RunSettingsError(probe); !e.empty()) throw UserError(e);
  o.seeds = f.seeds;
  o.steps = f.steps;
  o.eval_episodes = f.eval_episodes;
  o.out = f.out;
  o.log = [](const std::string& l) { std::fprintf(stderr, "%s\n", l.c_str()); };
  RlBenchResult r;
  try {
    r = RunRlBench(o);
  } catch (const RunError& e) {
    throw UserError(e.what());
  }
  std::printf("%s", r.table.c_str());
  for (const std::string& file : r.files) std::printf("wrote %s\n", file.c_str());
}

hndp::cli::Registrar reg("rl", [](CLI::App& app) {
  auto* rl = app.add_subcommand("rl", "reinforcement learning on the simulated Jaco tasks");
  rl->require_subcommand(1);

  auto tf = std::make_shared<TrainFlags>();
  auto* t = rl->add_subcommand("train", "train a policy (H-NDP or a baseline) in a run folder");
  t->add_option("--task", tf->s.task, "throw | pick | catch")->capture_default_str();
  t->add_option("--method", tf->method, "hndp | ndp | ppo | dnc | mppo")->capture_default_str();
  t->add_option("--steps", tf->s.steps, "env-step budget (all learners), at most 2e8")
      ->capture_default_str();
  t->add_option("--seed", tf->s.seed, "seed")->capture_default_str();
  t->add_option("--out", tf->out, "run folder (run.json, log.jsonl, checkpoint.bin, policy.hndp)");
  t->add_flag("--resume", tf->resume, "continue the run in --out from its checkpoint");
  t->add_option("--eval-episodes", tf->s.eval_episodes, "evaluation episodes per log row")
      ->capture_default_str();
  t->add_option("--regions", tf->s.regions, "regions (hndp, dnc)")->capture_default_str();
  t->add_option("--kl-alpha", tf->s.kl_alpha, "alpha of the locals' KL to the global")
      ->capture_default_str();
  t->add_option("--local-updates", tf->s.local_updates,
                "PPO updates per local per iteration (hndp, dnc; 0: from the budget)")
      ->capture_default_str();
  t->add_option("--global-updates", tf->s.global_updates,
                "PPO updates of the global per iteration (hndp; 0: from the budget)")
      ->capture_default_str();
  t->callback([tf, t] { RunTrain(*tf, *t); });

  auto ef = std::make_shared<EvalFlags>();
  auto* e = rl->add_subcommand("eval", "run an exported policy through the runtime in MuJoCo");
  e->add_option("--model", ef->model, "the .hndp policy")->required();
  e->add_option("--task", ef->task, "throw | pick | catch (default: the model's)");
  e->add_option("--episodes", ef->episodes, "episodes, at most 100000")->capture_default_str();
  e->add_option("--context-seed", ef->context_seed, "seed of the evaluation contexts")
      ->capture_default_str();
  e->add_option("--frames", ef->frames, "folder for PNG frames of the first episode");
  e->callback([ef] { RunEval(*ef); });

  // `hndp bench rl` joins the bench group (cmd_bench.cpp registers it first:
  // the registry runs in name order).
  auto bf = std::make_shared<BenchFlags>();
  CLI::App* bench = app.get_subcommand("bench");
  auto* b = bench->add_subcommand("rl", "Fig. 7: RL methods x tasks x seeds, curves and table");
  b->add_option("--tasks", bf->tasks, "comma-separated: throw,pick,catch")->capture_default_str();
  b->add_option("--methods", bf->methods, "comma-separated: hndp,ndp,ppo,dnc,mppo")
      ->capture_default_str();
  b->add_option("--seeds", bf->seeds, "seeds 1..N per method and task")->capture_default_str();
  b->add_option("--steps", bf->steps, "env-step budget per run")->capture_default_str();
  b->add_option("--eval-episodes", bf->eval_episodes, "evaluation episodes per log row")
      ->capture_default_str();
  b->add_option("--out", bf->out, "folder: runs, fig7_<task>.png, fig7_table.md")
      ->capture_default_str();
  b->callback([bf] { RunBench(*bf); });
});

}  // namespace

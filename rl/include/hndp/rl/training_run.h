// One RL training run in a folder (docs/RL.md, "Training runs"): a method on
// a task with an env-step budget and a seed, trained in chunks; after each
// chunk the global policy is evaluated (deterministic episodes at a fixed
// set of contexts, the same for every method and seed), a log row is
// written, then the checkpoint, then the exported policy:
//
//   DIR/run.json         the settings (resume checks them)
//   DIR/log.jsonl        one row per chunk: env steps, evaluation success and
//                        return, the training episodes' success and return
//   DIR/checkpoint.bin   the learners' SaveState bytes after the last chunk
//   DIR/policy.hndp      the policy to deploy (the global for hndp, dnc)
//
// Every file is written atomically. Resuming loads the checkpoint, drops log
// rows past it and continues bit for bit: the same checkpoint bytes and log
// numbers as a run never stopped (episodes are a function of their context,
// episode_seeding.h). Budget: every learner's env steps count (H-NDP's locals
// and global, DnC's locals); evaluation episodes do not.
//
// Chunks: PPO, NDP-PPO, multi-action PPO train total = steps / 500 updates
// (10 envs x 50 steps each), log_points chunks of them. H-NDP and DnC train
// K iterations of `local_updates` per local (+ `global_updates` of the
// global for H-NDP); with 0 both are min(50, max(1, steps / (500 (M+1) 8)))
// so that a run has about 8 iterations or more; one chunk per iteration.
#ifndef HNDP_RL_TRAINING_RUN_H_
#define HNDP_RL_TRAINING_RUN_H_

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hndp/rl/ppo_agent.h"
#include "hndp/rl/rl_method.h"
#include "hndp/rl/rollout.h"

namespace hndp::rl {

// A folder or settings the user can fix: names the file or field.
struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int64_t kMaxRunSteps = 200'000'000;
inline constexpr int kMaxEvalEpisodes = 100'000;

struct RunSettings {
  std::string task = "throw";
  RlMethod method = RlMethod::kHndp;
  int64_t steps = 100'000;  // env-step budget, all learners
  uint64_t seed = 1;
  int regions = 4;                            // hndp, dnc
  int local_updates = 0, global_updates = 0;  // per iteration; 0 = from the budget
  double kl_alpha = 1e-3;
  int eval_episodes = 20;
  uint64_t eval_seed = 1'000'003;  // the evaluation contexts
  int log_points = 20;             // chunks of a single-policy run
};

// Empty when usable, else one line naming the field.
std::string RunSettingsError(const RunSettings& s);

struct RunLogRow {
  int chunk = 0;  // 1-based
  int64_t env_steps = 0;
  double eval_success = 0, eval_return = 0;  // over settings.eval_episodes
  double train_success = 0, train_return = 0;
  int train_episodes = 0;   // finished in this chunk
  double wall_seconds = 0;  // since the run began (over resumes)
};

class TrainingRun {
 public:
  // A new run in `dir` (created; one holding run.json is refused), or with
  // `resume` the run there (its run.json must equal `settings`). RunError.
  TrainingRun(const RunSettings& settings, const std::string& dir, bool resume);
  ~TrainingRun();

  // The settings a folder's run.json holds (RunError if missing/invalid).
  static RunSettings ReadSettings(const std::string& dir);

  const RunSettings& settings() const { return settings_; }
  int chunks() const { return chunks_; }
  int chunks_done() const { return int(log_.size()); }
  bool finished() const { return chunks_done() >= chunks_; }
  int64_t env_steps() const;
  const std::vector<RunLogRow>& log() const { return log_; }
  // local/global updates per iteration as used (hndp, dnc), iterations K.
  int local_updates() const { return local_updates_; }
  int global_updates() const { return global_updates_; }

  // Trains one chunk, evaluates, writes the log, the checkpoint and the
  // policy. Returns the chunk's row.
  RunLogRow Advance();

  // The policy to deploy and evaluate: the global (hndp, dnc) or the one.
  PpoAgent& policy();
  // Deterministic episodes of policy() at EvaluationContexts(count, seed).
  std::vector<EpisodeStats> Evaluate(int count, uint64_t seed);

 private:
  struct Learners;
  void WriteLog() const;
  void WriteCheckpoint() const;
  void LoadCheckpoint();

  RunSettings settings_;
  std::string dir_;
  std::unique_ptr<Learners> learners_;
  std::vector<RunLogRow> log_;
  int chunks_ = 0, chunk_updates_ = 0;
  int local_updates_ = 0, global_updates_ = 0;
  int64_t total_updates_ = 0;
  double wall_offset_ = 0;
};

}  // namespace hndp::rl

#endif  // HNDP_RL_TRAINING_RUN_H_

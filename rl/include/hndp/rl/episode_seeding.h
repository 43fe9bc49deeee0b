// Episodes that are a function of their context (docs/RL.md, "Training
// runs"): an Env wrapper around a JacoEnv that reseeds the start-pose noise
// before every Reset from (its seed, the context's bits). A learner's
// checkpoint then holds all there is to an episode (the collectors' context
// streams), so a resumed run continues bit for bit, and an evaluation at a
// context sees the same start pose in the trainer and in the runtime replay.
#ifndef HNDP_RL_EPISODE_SEEDING_H_
#define HNDP_RL_EPISODE_SEEDING_H_

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hndp/rl/jaco_env.h"

namespace hndp::rl {

// The start-noise seed of an episode at `context` for an env seeded `seed`
// (FNV-1a over the context's bytes, mixed with the seed).
uint64_t EpisodeSeed(uint64_t seed, std::span<const double> context);

class ContextSeededEnv : public Env {
 public:
  // MakeJacoEnv(task, seed); EnvError for an unknown task.
  ContextSeededEnv(const std::string& task, uint64_t seed);
  const EnvSpec& spec() const override { return env_->spec(); }
  void Reset(std::span<const double> context, std::span<double> observation) override;
  StepResult Step(std::span<const double> action, std::span<double> observation) override {
    return env_->Step(action, observation);
  }
  // The simulation, e.g. for frames (call Reset through this wrapper).
  JacoEnv& jaco() { return *env_; }

 private:
  std::unique_ptr<JacoEnv> env_;
  uint64_t seed_;
};

// An evaluation set: `count` contexts drawn uniformly from the task's range
// with Rng(seed), evaluated in a ContextSeededEnv seeded `seed` (so the
// trainer's evaluation and an exported model's see the same start states).
std::vector<std::vector<double>> EvaluationContexts(const EnvSpec& spec, int count, uint64_t seed);

}  // namespace hndp::rl

#endif  // HNDP_RL_EPISODE_SEEDING_H_

// The local-to-global RL loops (docs/RL.md, "Learning"), over PpoAgents:
//
//  * H-NDP (the paper's Algorithm 1, RL): per iteration, every local NDP policy
//    pi_i starts from the global (warm start) and trains with PPO on its
//    region's contexts, its loss J_i + alpha KL(pi_i || pi_g) (pi_g frozen
//    meanwhile); then the global NDP pi_g is fitted to the locals' mean plans
//    on the states they visited by L_BC alone ("until convergence": a
//    supervised distillation, no env steps), and trains with PPO on the whole
//    task, its loss J_g + bc_coef L_BC.
//  * PPO-DnC (Ghosh et al. 2018 with PPO): the locals train with PPO (+ the
//    same optional KL), then the global is distilled from them by minimising
//    KL(pi_i || pi_g) on their states, and the locals restart from the global.
//
// Every agent owns its envs (made by the factory) and collector; all of it is
// seeded from one seed, and the whole state is one byte string at an
// iteration's end.
#ifndef HNDP_RL_LOCAL_GLOBAL_H_
#define HNDP_RL_LOCAL_GLOBAL_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hndp/rl/env.h"
#include "hndp/rl/ppo_agent.h"
#include "hndp/rl/rollout.h"

namespace hndp::rl {

enum class LocalGlobalMethod { kHndp, kDnc };

struct LocalGlobalOptions {
  LocalGlobalMethod method = LocalGlobalMethod::kHndp;
  int local_updates = 50;   // PPO updates per local per iteration (DnC distils every 50)
  double kl_alpha = 1e-3;   // alpha of KL(pi_i || pi_g); the paper: "0 or a very low value"
  int global_updates = 50;  // H-NDP: PPO updates of the global per iteration
  double bc_coef = 1.0;     // H-NDP: weight of L_BC in the global's loss
  // H-NDP: L_BC states per minibatch of the global's PPO updates (0: the
  // whole dataset spread over each epoch's minibatches: ~670 beside PPO's 16).
  int bc_minibatch = 64;
  // H-NDP: the locals restart from the global at every iteration's start
  // (policy and observation statistics; each keeps its value net and Adam).
  bool warm_start_locals = true;
  // H-NDP: epochs of the L_BC distillation of the global before its PPO
  // updates (0: none, the global meets L_BC only inside its PPO loss).
  int bc_distill_epochs = 30;
  // Visited states kept per local per iteration for L_BC / distillation (the
  // last rollouts' decision states, newest first; 0 = all of the iteration's).
  int states_per_local = 1000;
  DistillOptions distill;        // DnC: KL, 30 epochs
  int64_t total_iterations = 0;  // for the agents' linear learning-rate decay (0: constant)
};

// Makes one env; `seed` drives its within-episode randomness.
using EnvFactory = std::function<std::unique_ptr<Env>(uint64_t seed)>;

struct LocalGlobalStats {
  int iteration = 0;
  std::vector<EpisodeStats> local_episodes, global_episodes;  // this iteration's
  std::vector<UpdateStats> local_updates, global_updates;  // last update of each local / the global
  DistillStats distill;                                    // DnC; H-NDP's L_BC fit
  int64_t env_steps = 0;                                   // all agents, this iteration
};

class LocalGlobalTrainer {
 public:
  // One local per region sampler; `whole_task` draws the global's contexts.
  // The local and global policies share `policy` and `options`. Throws
  // std::invalid_argument on bad input.
  LocalGlobalTrainer(const PolicySpec& policy, const PpoOptions& options,
                     const LocalGlobalOptions& lg, EnvFactory make_env,
                     std::vector<ContextSampler> regions, ContextSampler whole_task, uint64_t seed);

  LocalGlobalStats Iterate();

  int iterations() const { return iterations_; }
  int region_count() const { return int(locals_.size()); }
  PpoAgent& global() { return *global_.agent; }
  PpoAgent& local(int i) { return *locals_.at(i).agent; }
  int64_t env_steps() const { return env_steps_; }

  // Everything (all agents, collectors, the iteration and step counts) as
  // bytes, between iterations; LoadState throws std::runtime_error on bytes of
  // another setup or corrupted ones.
  std::string SaveState() const;
  void LoadState(const std::string& bytes);

 private:
  struct Learner {
    std::unique_ptr<PpoAgent> agent;
    std::vector<std::unique_ptr<Env>> envs;
    std::unique_ptr<RolloutCollector> collector;
  };
  Learner MakeLearner(ContextSampler sampler, uint64_t seed);
  // One PPO update of a learner; appends the update's decision states (raw
  // observations) to *states when given.
  // With kl_to: + alpha KL(pi || kl_to); with bc: + bc_coef L_BC.
  UpdateStats TrainOnce(Learner& l, PpoAgent* kl_to, const PolicyDataset* bc, int64_t total_updates,
                        std::vector<EpisodeStats>* eps, std::vector<double>* states);

  PolicySpec policy_;
  PpoOptions options_;
  LocalGlobalOptions lg_;
  EnvFactory make_env_;
  std::vector<Learner> locals_;
  Learner global_;
  Rollout rollout_;
  int iterations_ = 0;
  int64_t env_steps_ = 0;
};

}  // namespace hndp::rl

#endif  // HNDP_RL_LOCAL_GLOBAL_H_

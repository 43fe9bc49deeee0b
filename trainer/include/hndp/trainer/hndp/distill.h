// Global-policy distillation (paper Eq. 3, 6): minimise over minibatches of
// observations (image, joint state) the loss
//   L = L_BC + alpha * L_g
//   L_BC = mean (y - y_local)^2    the local expert's trajectory for that region
//   L_g  = mean (y - y_demo)^2     the region's demonstration
// with Adam. alpha = 1 writing, 0.5 scooping/pouring (appendix). Optional
// velocity term (finite differences, see losses.h) on both, and an
// end-at-rest velocity term over the final points. Epoch order is a
// seeded shuffle, so the same samples + seed give the same model bytes.
#ifndef HNDP_TRAINER_HNDP_DISTILL_H_
#define HNDP_TRAINER_HNDP_DISTILL_H_

#include <cstdint>
#include <random>
#include <vector>

#include "hndp/trainer/nn/adam.h"
#include "hndp/trainer/nn/minibatch.h"
#include "hndp/trainer/nn/network.h"

namespace hndp::trainer {

// One observation. All pointers must outlive the Distiller's use of them.
struct DistillSample {
  const float* image = nullptr;  // network input (nn::PrepareImage)
  const float* q = nullptr;      // dof [rad]
  const float* dq = nullptr;     // dof [rad/s], null = at rest
  const float* local = nullptr;  // T x dof: the local expert's rollout from this state
  const float* demo = nullptr;   // T x dof: the region's demo; null = no L_g term
};

struct DistillOptions {
  double alpha = 0.5;            // weight of L_g
  double velocity_weight = 0.0;  // weight of the finite-difference velocity terms
  // Weight of a velocity term over the last `rest_points` points only. The
  // position loss barely sees a trajectory that is still moving at its end,
  // but the robot must stop there (the hold after the last point turns the
  // final velocity into an acceleration step that the limit check rejects).
  double rest_weight = 0.0;
  int rest_points = 25;  // 0.5 s at 50 Hz
  int batch_size = 32;
  int threads = 0;  // 0: all cores
  uint64_t seed = 1;
  nn::AdamOptions adam;
};

struct DistillStats {
  double loss = 0;  // mean L over the epoch's samples (as trained, before each step)
  double l_bc = 0;  // mean L_BC
  double l_g = 0;   // mean L_g
  int steps = 0;
};

class Distiller {
 public:
  // network must have a trajectory head (ndp or vanilla); throws otherwise.
  Distiller(nn::Network<float>* network, const DistillOptions& options);

  // One pass over `samples` in a shuffled order, one Adam step per minibatch.
  DistillStats RunEpoch(const std::vector<DistillSample>& samples);
  // Mean losses without training.
  DistillStats Evaluate(const std::vector<DistillSample>& samples);

  nn::Adam& optimizer() { return adam_; }
  // Bytes this rank exchanged in its optimiser steps (comm.h).
  const Comm::Traffic& step_traffic() const { return trainer_.step_traffic(); }

 private:
  double SampleLoss(const DistillSample& s, nn::Network<float>::Workspace& ws, double* bc,
                    double* g) const;

  nn::Network<float>* net_;
  DistillOptions options_;
  nn::MinibatchTrainer<float> trainer_;
  nn::Adam adam_;
  std::mt19937_64 rng_;
};

}  // namespace hndp::trainer

#endif  // HNDP_TRAINER_HNDP_DISTILL_H_

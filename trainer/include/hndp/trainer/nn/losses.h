// Per-sample losses. Each returns the loss value and ADDS its gradient with
// respect to the prediction into `grad`, so several terms (L_BC + alpha*L_g,
// position + velocity) can be summed into one gradient buffer.
#ifndef HNDP_TRAINER_NN_LOSSES_H_
#define HNDP_TRAINER_NN_LOSSES_H_

namespace hndp::trainer::nn {

// weight * mean over points x dof of (y - target)^2.
template <typename S>
S TrajectoryMse(const S* y, const S* target, int points, int dof, S weight, S* grad);

// weight * mean over (points-first) x dof of (v - v_target)^2 with finite-difference
// velocities v_t = (y_t - y_{t-1}) / dt, t = first..points-1 (same for target).
// first > 1 restricts the term to the trajectory's end (the end-at-rest term).
template <typename S>
S VelocityMse(const S* y, const S* target, int points, int dof, S dt, S weight, S* grad,
              int first = 1);

// mean over n of (y - target)^2 (object-position pretraining).
template <typename S>
S Mse(const S* y, const S* target, int n, S* grad);

// Softmax cross-entropy of `logits` (n classes) against `label` (digit pretraining).
template <typename S>
S CrossEntropy(const S* logits, int n, int label, S* grad);

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_LOSSES_H_

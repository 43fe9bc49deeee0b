// The baselines' trajectory head ("vanilla NN", GPS-style): the last dense
// layer outputs K*dof numbers o, and the trajectory is
//   y[t][d] = q_d + traj_scale[d] * sum_k B[t][k] * o[k*dof + d]
// with a fixed T x K time basis B (K = T: raw points, B = identity). No
// learned parameters of its own; the runtime executes the same formula.
#ifndef HNDP_TRAINER_NN_VANILLA_HEAD_H_
#define HNDP_TRAINER_NN_VANILLA_HEAD_H_

#include <vector>

namespace hndp::trainer::nn {

// T x K row-major basis of piecewise-linear "hat" functions with knots evenly
// spaced over the points 0..T-1 (each row sums to 1). K == T gives the
// identity. Throws std::invalid_argument unless 1 <= K <= T (K = 1 is constant).
std::vector<float> HatTimeBasis(int points, int knots);

template <typename S>
class VanillaHead {
 public:
  // basis: points x knots row-major; traj_scale: dof.
  VanillaHead(int dof, int points, int knots, std::vector<float> basis,
              std::vector<float> traj_scale);
  int input_size() const { return knots_ * dof_; }
  int dof() const { return dof_; }
  int points() const { return points_; }

  // y: points x dof.
  void Forward(const S* o, const S* q, S* y) const;
  // Writes dL/do (overwrites) from dL/dy.
  void Backward(const S* dy, S* dout) const;

 private:
  int dof_, points_, knots_;
  std::vector<S> basis_, scale_;
};

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_VANILLA_HEAD_H_

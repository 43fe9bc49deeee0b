// The NDP layer (Bahl et al. 2020): the last dense layer's outputs o, laid out
// per joint d as o[d*(N+1)] = goal_raw, o[d*(N+1)+1+i] = w_raw_i, become DMP
// parameters in a normalised parametrisation
//   g_d = y0_d + goal_scale[d] * goal_raw,   w_{d,i} = weight_scale[d] * w_raw_i
// with y0 = measured joint positions, dy0 = measured velocities, and the DMP
// (runtime/include/hndp/dmp.h) is rolled out through its response map.
// Backward goes through DmpResponseMap::Backward to the goals and weights.
//
// Time: the T points are streamed every control_period seconds while DMP time
// runs over tau, so d/dt_physical = k d/dt_dmp with k = DmpTimeScale(s, period).
// Like the runtime (Policy::Infer), measured velocities enter as dy0 = dq / k and
// velocity/acceleration outputs are physical (k * dy_dmp, k^2 * ddy_dmp).
#ifndef HNDP_TRAINER_NN_NDP_HEAD_H_
#define HNDP_TRAINER_NN_NDP_HEAD_H_

#include <vector>

#include "hndp/dmp.h"

namespace hndp::trainer::nn {

template <typename S>
class NdpHead {
 public:
  // Throws std::invalid_argument on bad settings or scale lengths != dof.
  NdpHead(const DmpSettings& settings, double control_period, std::vector<float> goal_scale,
          std::vector<float> weight_scale);

  const DmpSettings& settings() const { return map_.settings(); }
  int dof() const { return settings().dof; }
  int points() const { return settings().points; }
  int input_size() const { return dof() * (settings().n_basis + 1); }
  double time_scale() const { return k_; }
  const std::vector<S>& goal_scale() const { return goal_scale_; }
  const std::vector<S>& weight_scale() const { return weight_scale_; }

  // Per-thread state: the response map is not reentrant, so each worker uses its own copy.
  struct Workspace {
    DmpResponseMap<S> map;
    std::vector<S> goal, weights, dgoal, dweights, dy0;
    std::vector<S> dl_ddy, dl_dddy;  // output gradients in DMP time
  };
  Workspace MakeWorkspace() const;

  // Decodes o into goal/weights (kept in ws for Backward) and rolls out
  // y/dy/ddy (points x dof each, physical units; dy, ddy nullable). dq [rad/s],
  // null = at rest.
  void Forward(const S* o, const S* q, const S* dq, Workspace& ws, S* y, S* dy, S* ddy) const;
  // Given dL/dy (and optionally dL/ddy, dL/dddy), writes dL/do (overwrites).
  void Backward(const S* dl_dy, const S* dl_ddy, const S* dl_dddy, const S* q, Workspace& ws,
                S* dout) const;

 private:
  DmpResponseMap<S> map_;
  double k_;
  std::vector<S> goal_scale_, weight_scale_;
};

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_NDP_HEAD_H_

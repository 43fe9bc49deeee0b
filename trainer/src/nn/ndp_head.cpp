#include "hndp/trainer/nn/ndp_head.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace hndp::trainer::nn {

template <typename S>
NdpHead<S>::NdpHead(const DmpSettings& settings, double control_period,
                    std::vector<float> goal_scale, std::vector<float> weight_scale)
    : map_(settings), k_(0) {
  const size_t dof = static_cast<size_t>(settings.dof);
  if (goal_scale.size() != dof || weight_scale.size() != dof)
    throw std::invalid_argument("ndp head: goal_scale and weight_scale need " +
                                std::to_string(dof) + " values (one per joint), got " +
                                std::to_string(goal_scale.size()) + " and " +
                                std::to_string(weight_scale.size()));
  if (!(control_period > 0)) throw std::invalid_argument("ndp head: control_period must be > 0");
  k_ = DmpTimeScale(settings, control_period);
  goal_scale_.assign(goal_scale.begin(), goal_scale.end());
  weight_scale_.assign(weight_scale.begin(), weight_scale.end());
}

template <typename S>
typename NdpHead<S>::Workspace NdpHead<S>::MakeWorkspace() const {
  const size_t dof = size_t(this->dof()), n = size_t(settings().n_basis);
  const size_t traj = size_t(points()) * dof;
  Workspace ws{map_,
               std::vector<S>(dof),
               std::vector<S>(dof * n),
               std::vector<S>(dof),
               std::vector<S>(dof * n),
               std::vector<S>(dof),
               std::vector<S>(traj),
               std::vector<S>(traj)};
  return ws;
}

template <typename S>
void NdpHead<S>::Forward(const S* o, const S* q, const S* dq, Workspace& ws, S* y, S* dy,
                         S* ddy) const {
  const int dof = this->dof(), n = settings().n_basis;
  for (int d = 0; d < dof; ++d) {
    const S* od = o + d * (n + 1);
    ws.goal[d] = q[d] + goal_scale_[d] * od[0];
    for (int i = 0; i < n; ++i) ws.weights[d * n + i] = weight_scale_[d] * od[1 + i];
    ws.dy0[d] = dq ? S(dq[d] / k_) : S(0);
  }
  ws.map.Rollout(ws.weights.data(), ws.goal.data(), q, ws.dy0.data(), y, dy, ddy);
  const size_t traj = size_t(points()) * dof;
  const S kv = S(k_), ka = S(k_ * k_);
  if (dy)
    for (size_t i = 0; i < traj; ++i) dy[i] *= kv;
  if (ddy)
    for (size_t i = 0; i < traj; ++i) ddy[i] *= ka;
}

template <typename S>
void NdpHead<S>::Backward(const S* dl_dy, const S* dl_ddy, const S* dl_dddy, const S* q,
                          Workspace& ws, S* dout) const {
  const int dof = this->dof(), n = settings().n_basis;
  const size_t traj = size_t(points()) * dof;
  const S kv = S(k_), ka = S(k_ * k_);
  if (dl_ddy) {
    for (size_t i = 0; i < traj; ++i) ws.dl_ddy[i] = dl_ddy[i] * kv;
    dl_ddy = ws.dl_ddy.data();
  }
  if (dl_dddy) {
    for (size_t i = 0; i < traj; ++i) ws.dl_dddy[i] = dl_dddy[i] * ka;
    dl_dddy = ws.dl_dddy.data();
  }
  ws.map.Backward(dl_dy, dl_ddy, dl_dddy, ws.weights.data(), ws.goal.data(), q, ws.dweights.data(),
                  ws.dgoal.data());
  // y0 = q is a measured input: no gradient flows into it.
  for (int d = 0; d < dof; ++d) {
    S* od = dout + d * (n + 1);
    od[0] = goal_scale_[d] * ws.dgoal[d];
    for (int i = 0; i < n; ++i) od[1 + i] = weight_scale_[d] * ws.dweights[d * n + i];
  }
}

template class NdpHead<float>;
template class NdpHead<double>;

}  // namespace hndp::trainer::nn

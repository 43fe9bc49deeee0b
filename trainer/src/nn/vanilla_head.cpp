#include "hndp/trainer/nn/vanilla_head.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hndp::trainer::nn {

std::vector<float> HatTimeBasis(int points, int knots) {
  if (points < 1 || knots < 1 || knots > points)
    throw std::invalid_argument("time basis: need 1 <= knots <= points, got knots " +
                                std::to_string(knots) + ", points " + std::to_string(points));
  std::vector<float> b(static_cast<size_t>(points) * knots, 0.0f);
  if (knots == 1) {
    for (int t = 0; t < points; ++t) b[t] = 1.0f;
    return b;
  }
  const double spacing = double(points - 1) / (knots - 1);
  for (int t = 0; t < points; ++t)
    for (int k = 0; k < knots; ++k) {
      const double v = 1.0 - std::abs(t - k * spacing) / spacing;
      b[static_cast<size_t>(t) * knots + k] = v > 0 ? static_cast<float>(v) : 0.0f;
    }
  return b;
}

template <typename S>
VanillaHead<S>::VanillaHead(int dof, int points, int knots, std::vector<float> basis,
                            std::vector<float> traj_scale)
    : dof_(dof), points_(points), knots_(knots) {
  if (dof <= 0 || points <= 0 || knots <= 0 ||
      basis.size() != static_cast<size_t>(points) * knots ||
      traj_scale.size() != static_cast<size_t>(dof))
    throw std::invalid_argument("vanilla head: basis must be " + std::to_string(points) + "x" +
                                std::to_string(knots) + " and traj_scale " + std::to_string(dof) +
                                " long");
  basis_.assign(basis.begin(), basis.end());
  scale_.assign(traj_scale.begin(), traj_scale.end());
}

template <typename S>
void VanillaHead<S>::Forward(const S* o, const S* q, S* y) const {
  for (int t = 0; t < points_; ++t) {
    const S* b = basis_.data() + static_cast<long>(t) * knots_;
    for (int d = 0; d < dof_; ++d) {
      S acc = S(0);
      for (int k = 0; k < knots_; ++k) acc += b[k] * o[k * dof_ + d];
      y[t * dof_ + d] = q[d] + scale_[d] * acc;
    }
  }
}

template <typename S>
void VanillaHead<S>::Backward(const S* dy, S* dout) const {
  for (int i = 0; i < knots_ * dof_; ++i) dout[i] = S(0);
  for (int t = 0; t < points_; ++t) {
    const S* b = basis_.data() + static_cast<long>(t) * knots_;
    for (int k = 0; k < knots_; ++k) {
      if (b[k] == S(0)) continue;
      for (int d = 0; d < dof_; ++d) dout[k * dof_ + d] += b[k] * scale_[d] * dy[t * dof_ + d];
    }
  }
}

template class VanillaHead<float>;
template class VanillaHead<double>;

}  // namespace hndp::trainer::nn

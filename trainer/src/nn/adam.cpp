#include "hndp/trainer/nn/adam.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hndp::trainer::nn {

Adam::Adam(int parameter_count, const AdamOptions& options)
    : options_(options), m_(parameter_count, 0.0f), v_(parameter_count, 0.0f) {}

double Adam::Step(float* params, const float* grad) {
  const size_t n = m_.size();
  double norm2 = 0;
  for (size_t i = 0; i < n; ++i) norm2 += double(grad[i]) * grad[i];
  const double norm = std::sqrt(norm2);
  const double clip = options_.max_grad_norm > 0 && norm > options_.max_grad_norm
                          ? options_.max_grad_norm / norm
                          : 1.0;
  ++step_;
  const double b1 = options_.beta1, b2 = options_.beta2;
  const double step_size = options_.learning_rate * std::sqrt(1 - std::pow(b2, double(step_))) /
                           (1 - std::pow(b1, double(step_)));
  const float fb1 = float(b1), fb2 = float(b2), fstep = float(step_size);
  const float eps = float(options_.epsilon * std::sqrt(1 - std::pow(b2, double(step_))));
  const float wd = float(options_.weight_decay), fclip = float(clip);
  for (size_t i = 0; i < n; ++i) {
    const float g = grad[i] * fclip + wd * params[i];
    m_[i] = fb1 * m_[i] + (1 - fb1) * g;
    v_[i] = fb2 * v_[i] + (1 - fb2) * g * g;
    params[i] -= fstep * m_[i] / (std::sqrt(v_[i]) + eps);
  }
  return norm;
}

void Adam::Restore(int64_t steps, std::vector<float> m, std::vector<float> v) {
  if (m.size() != m_.size() || v.size() != v_.size() || steps < 0)
    throw std::invalid_argument("adam: optimiser state holds " + std::to_string(m.size()) +
                                " moments, the network has " + std::to_string(m_.size()) +
                                " parameters");
  step_ = steps;
  m_ = std::move(m);
  v_ = std::move(v);
}

}  // namespace hndp::trainer::nn

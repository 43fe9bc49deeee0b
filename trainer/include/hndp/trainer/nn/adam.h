// Adam (Kingma & Ba 2015) with bias correction, on one flat parameter array.
// Deterministic: plain element-wise float arithmetic in a fixed order.
#ifndef HNDP_TRAINER_NN_ADAM_H_
#define HNDP_TRAINER_NN_ADAM_H_

#include <cstdint>
#include <vector>

namespace hndp::trainer::nn {

struct AdamOptions {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  double weight_decay = 0;   // L2 added to the gradient (0 = off)
  double max_grad_norm = 0;  // clip the global gradient norm first (0 = off)
};

class Adam {
 public:
  Adam(int parameter_count, const AdamOptions& options);

  // params -= lr * m_hat / (sqrt(v_hat) + eps). Returns the gradient norm (before clipping).
  double Step(float* params, const float* grad);

  const AdamOptions& options() const { return options_; }
  void set_learning_rate(double lr) { options_.learning_rate = lr; }
  int64_t steps() const { return step_; }

  // Optimiser state, for checkpoints.
  const std::vector<float>& first_moment() const { return m_; }
  const std::vector<float>& second_moment() const { return v_; }
  // Throws std::invalid_argument if the sizes do not match.
  void Restore(int64_t steps, std::vector<float> m, std::vector<float> v);

 private:
  AdamOptions options_;
  int64_t step_ = 0;
  std::vector<float> m_, v_;
};

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_ADAM_H_

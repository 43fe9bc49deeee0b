// A multilayer perceptron over a batch: dense layers with tanh between them and
// a linear output layer, the policy and value networks of the RL half
// (docs/RL.md, "Learning"; 2 x 100 tanh by default, as the paper's appendix).
//
// Row-major batches: x [batch][input_size], y [batch][output_size]. One flat
// parameter array, per layer W [out][in] then b [out] (the trainer's Dense and
// the runtime's layout), layers in order. Instantiated for float (training) and
// double (gradient checks).
#ifndef HNDP_RL_MLP_H_
#define HNDP_RL_MLP_H_

#include <vector>

#include "hndp/trainer/rng.h"

namespace hndp::rl {

template <typename S>
class Mlp {
 public:
  // Throws std::invalid_argument for a size < 1.
  Mlp(int input_size, std::vector<int> hidden_sizes, int output_size);

  int input_size() const { return sizes_.front(); }
  int output_size() const { return sizes_.back(); }
  int layer_count() const { return static_cast<int>(sizes_.size()) - 1; }
  // [input, hidden..., output]
  const std::vector<int>& sizes() const { return sizes_; }
  int param_count() const { return param_count_; }
  // Offset of layer l's W in the parameter array (its b follows W).
  int weight_offset(int layer) const { return offsets_[layer]; }

  // The hidden activations of the last Forward, kept for Backward; grows as needed.
  struct Workspace {
    std::vector<std::vector<S>> hidden;  // [layer][batch][size] after tanh
    std::vector<S> grad_a, grad_b;       // ping-pong input gradients
  };

  // y = W_L tanh(... tanh(W_1 x + b_1) ...) + b_L.
  void Forward(const S* params, const S* x, int batch, Workspace& ws, S* y) const;
  // Given dL/dy of the last Forward on the same x, adds dL/dparams and, if dx
  // is not null, writes dL/dx.
  void Backward(const S* params, const S* x, int batch, const S* dy, Workspace& ws, S* dparams,
                S* dx) const;

  // Orthogonal weights (Saxe et al. 2014, as torch.nn.init.orthogonal_: QR of a
  // Gaussian matrix, signs fixed by R's diagonal) times `hidden_gain` for the
  // hidden layers and `output_gain` for the last, zero biases; the public PPO
  // uses sqrt(2) and 1 (docs/RL.md).
  void InitializeOrthogonal(trainer::Rng& rng, double hidden_gain, double output_gain,
                            S* params) const;

 private:
  std::vector<int> sizes_, offsets_;
  int param_count_ = 0;
};

// Fills w (rows x cols, row-major) with an orthogonal matrix times gain: the
// rows (rows <= cols) or the columns (rows > cols) are orthonormal.
void OrthogonalMatrix(trainer::Rng& rng, int rows, int cols, double gain, double* w);

extern template class Mlp<float>;
extern template class Mlp<double>;

}  // namespace hndp::rl

#endif  // HNDP_RL_MLP_H_

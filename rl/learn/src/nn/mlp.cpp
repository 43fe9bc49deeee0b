#include "hndp/rl/mlp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hndp/trainer/nn/gemm.h"

namespace hndp::rl {

using trainer::nn::Gemm;
using trainer::nn::Op;

template <typename S>
Mlp<S>::Mlp(int input_size, std::vector<int> hidden_sizes, int output_size) {
  sizes_.push_back(input_size);
  sizes_.insert(sizes_.end(), hidden_sizes.begin(), hidden_sizes.end());
  sizes_.push_back(output_size);
  for (size_t i = 0; i < sizes_.size(); ++i)
    if (sizes_[i] < 1)
      throw std::invalid_argument("mlp: layer " + std::to_string(i) + " has size " +
                                  std::to_string(sizes_[i]) + " (needs >= 1)");
  for (int l = 0; l < layer_count(); ++l) {
    offsets_.push_back(param_count_);
    param_count_ += sizes_[l + 1] * sizes_[l] + sizes_[l + 1];
  }
}

template <typename S>
void Mlp<S>::Forward(const S* params, const S* x, int batch, Workspace& ws, S* y) const {
  const int L = layer_count();
  ws.hidden.resize(L - 1);
  const S* in = x;
  for (int l = 0; l < L; ++l) {
    const int n_in = sizes_[l], n_out = sizes_[l + 1];
    const S* w = params + offsets_[l];
    const S* b = w + n_out * n_in;
    S* out = y;
    if (l + 1 < L) {
      ws.hidden[l].resize(size_t(batch) * n_out);
      out = ws.hidden[l].data();
    }
    // out[batch][n_out] = in[batch][n_in] * W^T
    Gemm<S>(Op::kNone, Op::kTranspose, batch, n_out, n_in, S(1), in, n_in, w, n_in, S(0), out,
            n_out);
    for (int i = 0; i < batch; ++i) {
      S* row = out + size_t(i) * n_out;
      for (int o = 0; o < n_out; ++o) row[o] += b[o];
      if (l + 1 < L)
        for (int o = 0; o < n_out; ++o) row[o] = std::tanh(row[o]);
    }
    in = out;
  }
}

template <typename S>
void Mlp<S>::Backward(const S* params, const S* x, int batch, const S* dy, Workspace& ws,
                      S* dparams, S* dx) const {
  const int L = layer_count();
  const S* grad = dy;  // dL/d(pre-activation output of layer l)
  for (int l = L - 1; l >= 0; --l) {
    const int n_in = sizes_[l], n_out = sizes_[l + 1];
    const S* w = params + offsets_[l];
    S* dw = dparams + offsets_[l];
    S* db = dw + n_out * n_in;
    const S* in = l == 0 ? x : ws.hidden[l - 1].data();
    // dW[n_out][n_in] += grad^T * in;  db += column sums of grad
    Gemm<S>(Op::kTranspose, Op::kNone, n_out, n_in, batch, S(1), grad, n_out, in, n_in, S(1), dw,
            n_in);
    for (int i = 0; i < batch; ++i) {
      const S* g = grad + size_t(i) * n_out;
      for (int o = 0; o < n_out; ++o) db[o] += g[o];
    }
    if (l == 0 && !dx) break;
    // d(input)[batch][n_in] = grad * W, then through tanh for hidden inputs.
    std::vector<S>& next = (L - 1 - l) % 2 == 0 ? ws.grad_a : ws.grad_b;
    S* din = l == 0 ? dx : (next.resize(size_t(batch) * n_in), next.data());
    Gemm<S>(Op::kNone, Op::kNone, batch, n_in, n_out, S(1), grad, n_out, w, n_in, S(0), din, n_in);
    if (l > 0) {
      const S* h = ws.hidden[l - 1].data();
      for (size_t i = 0; i < size_t(batch) * n_in; ++i) din[i] *= S(1) - h[i] * h[i];
    }
    grad = din;
  }
}

void OrthogonalMatrix(trainer::Rng& rng, int rows, int cols, double gain, double* w) {
  // QR of the taller orientation, as torch.nn.init.orthogonal_.
  const bool transpose = rows < cols;
  const int r = transpose ? cols : rows, c = transpose ? rows : cols;
  // Standard normals in pairs (an odd count drops the last pair's second).
  std::vector<double> normals(size_t(rows) * cols + 1);
  for (size_t i = 0; i + 1 < normals.size(); i += 2) rng.NormalPair(&normals[i], &normals[i + 1]);
  Eigen::MatrixXd drawn(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) drawn(i, j) = normals[size_t(i) * cols + j];
  const Eigen::MatrixXd a = transpose ? Eigen::MatrixXd(drawn.transpose()) : drawn;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(r, c);
  const Eigen::MatrixXd rr = qr.matrixQR().topLeftCorner(c, c).triangularView<Eigen::Upper>();
  for (int j = 0; j < c; ++j)
    if (rr(j, j) < 0) q.col(j) *= -1;
  const Eigen::MatrixXd out = transpose ? Eigen::MatrixXd(q.transpose()) : q;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) w[size_t(i) * cols + j] = gain * out(i, j);
}

template <typename S>
void Mlp<S>::InitializeOrthogonal(trainer::Rng& rng, double hidden_gain, double output_gain,
                                  S* params) const {
  std::vector<double> w;
  for (int l = 0; l < layer_count(); ++l) {
    const int n_in = sizes_[l], n_out = sizes_[l + 1];
    w.resize(size_t(n_out) * n_in);
    OrthogonalMatrix(rng, n_out, n_in, l + 1 < layer_count() ? hidden_gain : output_gain, w.data());
    S* p = params + offsets_[l];
    for (size_t i = 0; i < w.size(); ++i) p[i] = S(w[i]);
    std::fill(p + w.size(), p + w.size() + n_out, S(0));
  }
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace hndp::rl

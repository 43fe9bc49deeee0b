#include "hndp/trainer/nn/minibatch.h"

#include <algorithm>

#include "hndp/trainer/nn/parallel.h"

namespace hndp::trainer::nn {

template <typename S>
MinibatchTrainer<S>::MinibatchTrainer(const Network<S>* network, int threads)
    : network_(network), threads_(threads > 0 ? threads : DefaultThreadCount()) {
  for (int t = 0; t < threads_; ++t) workspaces_.push_back(network_->MakeWorkspace());
}

template <typename S>
double MinibatchTrainer<S>::ComputeGradient(int batch_size, const InputFn& input,
                                            const LossFn& loss) {
  const size_t p = size_t(network_->parameter_count());
  slots_.assign(size_t(batch_size) * p, S(0));
  losses_.assign(batch_size, 0.0);
  ParallelFor(batch_size, threads_, [&](int i, int t) {
    Workspace& ws = workspaces_[t];
    const SampleInput<S> in = input(i);
    network_->Forward(in, ws);
    ws.ZeroOutputGradients();
    losses_[i] = loss(i, ws);
    network_->Backward(in, ws, slots_.data() + size_t(i) * p);
  });
  // Sum the slots in sample order; parallel over parameter ranges (same order per element).
  gradient_.assign(p, S(0));
  const S inv = S(1) / S(std::max(batch_size, 1));
  const int chunks = threads_ * 4;
  const size_t chunk = (p + chunks - 1) / chunks;
  ParallelFor(chunks, threads_, [&](int c, int) {
    const size_t lo = size_t(c) * chunk, hi = std::min(p, lo + chunk);
    for (int i = 0; i < batch_size; ++i) {
      const S* g = slots_.data() + size_t(i) * p;
      for (size_t k = lo; k < hi; ++k) gradient_[k] += g[k];
    }
    for (size_t k = lo; k < hi; ++k) gradient_[k] *= inv;
  });
  double total = 0;
  for (double l : losses_) total += l;
  return total / std::max(batch_size, 1);
}

template <typename S>
void MinibatchTrainer<S>::ForwardEach(int count, const InputFn& input,
                                      const std::function<void(int index, Workspace& ws)>& visit) {
  ParallelFor(count, threads_, [&](int i, int t) {
    Workspace& ws = workspaces_[t];
    network_->Forward(input(i), ws);
    visit(i, ws);
  });
}

template class MinibatchTrainer<float>;
template class MinibatchTrainer<double>;

}  // namespace hndp::trainer::nn

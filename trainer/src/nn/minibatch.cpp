#include "hndp/trainer/nn/minibatch.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "hndp/trainer/comm.h"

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
  return ComputeGradient(
      batch_size, input, [&](int i, Workspace& ws, double*) { return loss(i, ws); }, 0, nullptr);
}

template <typename S>
double MinibatchTrainer<S>::ComputeGradient(int batch_size, const InputFn& input,
                                            const LossTermsFn& loss, int terms,
                                            std::vector<double>* per_sample) {
  Comm& comm = TrainingComm();
  const size_t p = size_t(network_->parameter_count());
  // This rank's share of the batch: [first, last).
  const int first = int(int64_t(batch_size) * comm.rank() / comm.size());
  const int last = int(int64_t(batch_size) * (comm.rank() + 1) / comm.size());
  const int mine = last - first;
  const size_t stride = size_t(terms) + 1;  // loss, then the terms
  slots_.assign(size_t(mine) * p, S(0));
  losses_.assign(size_t(mine) * stride, 0.0);
  ParallelFor(mine, threads_, [&](int j, int t) {
    Workspace& ws = workspaces_[t];
    const int i = first + j;
    const SampleInput<S> in = input(i);
    network_->Forward(in, ws);
    ws.ZeroOutputGradients();
    double* out = losses_.data() + size_t(j) * stride;
    out[0] = loss(i, ws, out + 1);
    network_->Backward(in, ws, slots_.data() + size_t(j) * p);
  });
  // Every sample's loss and terms, in sample order (the shares are contiguous).
  const Comm::Traffic before = comm.traffic();
  std::vector<double> all = losses_;
  if (comm.size() > 1) {
    std::vector<uint8_t> bytes(losses_.size() * sizeof(double));
    if (!bytes.empty()) std::memcpy(bytes.data(), losses_.data(), bytes.size());
    all.clear();
    for (const auto& part : comm.AllGather(bytes)) {
      const size_t at = all.size();
      all.resize(at + part.size() / sizeof(double));
      if (!part.empty()) std::memcpy(all.data() + at, part.data(), part.size());
    }
  }
  // Sum the slots in sample order, folded through the ranks; within a rank
  // parallel over parameter ranges (same order per element).
  gradient_.assign(p, S(0));
  comm.FoldInRankOrder(gradient_.data(), p, [&](size_t lo_all, size_t hi_all, S* acc) {
    const int chunks = threads_ * 4;
    const size_t chunk = (hi_all - lo_all + chunks - 1) / chunks;
    ParallelFor(chunks, threads_, [&](int c, int) {
      const size_t lo = lo_all + size_t(c) * chunk, hi = std::min(hi_all, lo + chunk);
      for (int j = 0; j < mine; ++j) {
        const S* g = slots_.data() + size_t(j) * p;
        for (size_t k = lo; k < hi; ++k) acc[k] += g[k];
      }
    });
  });
  step_traffic_ += comm.traffic() - before;
  const S inv = S(1) / S(std::max(batch_size, 1));
  for (S& g : gradient_) g *= inv;
  double total = 0;
  for (int i = 0; i < batch_size; ++i) total += all[size_t(i) * stride];
  if (per_sample) {
    per_sample->assign(size_t(batch_size) * size_t(terms), 0.0);
    for (int i = 0; i < batch_size; ++i)
      for (int k = 0; k < terms; ++k)
        (*per_sample)[size_t(i) * terms + k] = all[size_t(i) * stride + 1 + k];
  }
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

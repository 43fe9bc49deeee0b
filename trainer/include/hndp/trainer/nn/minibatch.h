// Minibatch gradients on all cores, deterministically: each sample's gradient
// goes into its own slot, and the slots are summed in sample order, so the
// result (and hence a trained model) is byte-identical for any thread count.
// With several ranks (TrainingComm(), comm.h) rank r takes a contiguous share
// of the batch and the sum is folded through the ranks in sample order: the
// same bytes for any rank count too.
#ifndef HNDP_TRAINER_NN_MINIBATCH_H_
#define HNDP_TRAINER_NN_MINIBATCH_H_

#include <functional>
#include <vector>

#include "hndp/trainer/comm.h"
#include "hndp/trainer/nn/adam.h"
#include "hndp/trainer/nn/network.h"

namespace hndp::trainer::nn {

template <typename S>
class MinibatchTrainer {
 public:
  using Workspace = typename Network<S>::Workspace;
  // Returns sample `index`'s inputs. Called from worker threads: must be thread-safe.
  using InputFn = std::function<SampleInput<S>(int index)>;
  // After the forward pass of sample `index`: returns its loss and sets the
  // output gradients in `ws` (already zeroed). Called from worker threads.
  using LossFn = std::function<double(int index, Workspace& ws)>;
  // The same, also writing `terms` values of its own (a loss's parts) to `out`.
  using LossTermsFn = std::function<double(int index, Workspace& ws, double* out)>;

  // threads <= 0: DefaultThreadCount().
  explicit MinibatchTrainer(const Network<S>* network, int threads = 0);

  int threads() const { return threads_; }

  // Mean loss over the batch; gradient() = mean of the per-sample gradients.
  double ComputeGradient(int batch_size, const InputFn& input, const LossFn& loss);
  // Every sample's terms end in per_sample[index * terms ...] on every rank.
  double ComputeGradient(int batch_size, const InputFn& input, const LossTermsFn& loss, int terms,
                         std::vector<double>* per_sample);
  const std::vector<S>& gradient() const { return gradient_; }
  // What this rank exchanged with the others in the ComputeGradient calls so
  // far (the losses gathered, the gradient folded and broadcast; docs/SCALE.md).
  const Comm::Traffic& step_traffic() const { return step_traffic_; }

  // Forward only (e.g. evaluation): calls `visit(index, ws)` after each sample's forward.
  void ForwardEach(int count, const InputFn& input,
                   const std::function<void(int index, Workspace& ws)>& visit);

 private:
  const Network<S>* network_;
  int threads_;
  std::vector<Workspace> workspaces_;  // one per thread
  std::vector<S> slots_;               // this rank's samples x parameters
  std::vector<double> losses_;
  std::vector<S> gradient_;
  Comm::Traffic step_traffic_;
};

extern template class MinibatchTrainer<float>;
extern template class MinibatchTrainer<double>;

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_MINIBATCH_H_

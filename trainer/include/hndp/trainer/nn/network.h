// The global policy network assembled from a NetworkSpec: per-sample forward
// and backward over one flat parameter array (the layout below), seeded
// initialisation and head replacement for pretraining.
//
// Parameter layout (what checkpoints and the exporter see), in order:
//   conv_i: weights OHWI [out][k][k][in], bias [out]     (i = 0..convs-1)
//   spatial softmax temperature t (1 value)
//   dense_i: weights [out][in], bias [out]                (hidden layers, then the head's layer)
// Everything before the head's dense layer is the "trunk".
#ifndef HNDP_TRAINER_NN_NETWORK_H_
#define HNDP_TRAINER_NN_NETWORK_H_

#include <cstdint>
#include <vector>

#include "hndp/trainer/nn/conv2d.h"
#include "hndp/trainer/nn/dense.h"
#include "hndp/trainer/nn/ndp_head.h"
#include "hndp/trainer/nn/network_spec.h"
#include "hndp/trainer/nn/spatial_softmax.h"
#include "hndp/trainer/nn/vanilla_head.h"

namespace hndp::trainer::nn {

// One sample's inputs: the image already resized and normalised to the
// network's HxWxC (see image_input.h), joint positions and velocities.
template <typename S>
struct SampleInput {
  const S* image = nullptr;
  const S* q = nullptr;   // dof [rad]
  const S* dq = nullptr;  // dof [rad/s] (physical time); null = at rest
};

template <typename S>
class Network {
 public:
  // Throws std::invalid_argument if spec.Validate() fails. Parameters are zero
  // except the temperature; call Initialize.
  explicit Network(const NetworkSpec& spec);

  // Deterministic initialisation from `seed` (own uniform generator over
  // std::mt19937_64, identical on every platform): He-uniform for conv and
  // hidden dense weights, U(+-1/sqrt(fan_in)) * head_gain for the head's layer,
  // zero biases, temperature = spec.initial_temperature.
  void Initialize(uint64_t seed, double head_gain = 0.1);

  const NetworkSpec& spec() const { return spec_; }
  int parameter_count() const { return static_cast<int>(params_.size()); }
  int trunk_parameter_count() const { return head_offset_; }
  std::vector<S>& parameters() { return params_; }
  const std::vector<S>& parameters() const { return params_; }

  // Where each layer's parameters start (for export and tests).
  int conv_offset(int i) const { return conv_offset_[i]; }
  int temperature_offset() const { return temperature_offset_; }
  int dense_offset(int i) const { return dense_offset_[i]; }  // hidden..., head layer last
  const Conv2d<S>& conv(int i) const { return convs_[i]; }
  const Dense<S>& dense(int i) const { return dense_[i]; }
  int dense_count() const { return static_cast<int>(dense_.size()); }
  const SpatialSoftmax<S>& spatial_softmax() const { return softmax_; }

  // The same trunk with another head (pretraining -> policy): keeps the trunk
  // parameters, initialises the new head's layer from `seed`. Throws if the
  // trunks differ.
  Network WithHead(const NetworkSpec& spec_with_new_head, uint64_t seed,
                   double head_gain = 0.1) const;

  // Scales each unit of the last hidden layer (its weights and bias) so that
  // its RMS activation over `inputs` is 1; dead units stay as they are. Exact
  // for ReLU: the features change by a per-unit factor only. For a new head
  // on a pretrained trunk: it sets the head's step size in feature units.
  // No-op without hidden layers or inputs.
  void UnitScaleLastHiddenLayer(const std::vector<SampleInput<S>>& inputs);

  // Activations and gradients of one sample; one per thread, reused.
  struct Workspace {
    std::vector<std::vector<S>> conv_out;   // after ReLU, per conv layer
    std::vector<S> softmax;                 // spatial softmax distributions
    std::vector<S> features;                // [keypoints, q, tool position]
    std::vector<std::vector<S>> dense_out;  // after ReLU for hidden layers; head layer raw
    // Outputs. Trajectory heads: points x dof each (velocity/acceleration: NDP only).
    std::vector<S> position, velocity, acceleration;
    // Set by the loss before Backward: dL/dposition (and NDP dL/dvelocity,
    // dL/dacceleration) for trajectory heads, dL/dlogits for the others.
    std::vector<S> d_position, d_velocity, d_acceleration, d_head;
    bool use_d_velocity = false, use_d_acceleration = false;

    const std::vector<S>& head_output() const { return dense_out.back(); }
    void ZeroOutputGradients();

    // Internal scratch.
    std::vector<S> scratch, d_a, d_b;
    std::vector<S> tool_position;
    typename NdpHead<S>::Workspace ndp;
  };
  Workspace MakeWorkspace() const;

  void Forward(const SampleInput<S>& in, Workspace& ws) const;
  // Adds dL/dparameters (for the gradients set in ws) into grad[parameter_count()].
  void Backward(const SampleInput<S>& in, Workspace& ws, S* grad) const;

  // Tool position fed to the network: FK of spec().robot at q (double), as S.
  void ToolPosition(const S* q, S* p) const;

 private:
  NetworkSpec spec_;
  std::vector<Conv2d<S>> convs_;
  SpatialSoftmax<S> softmax_;
  std::vector<Dense<S>> dense_;
  std::vector<NdpHead<S>> ndp_;          // 0 or 1
  std::vector<VanillaHead<S>> vanilla_;  // 0 or 1
  std::vector<int> conv_offset_, dense_offset_;
  int temperature_offset_ = 0, head_offset_ = 0;
  std::vector<S> params_;
};

extern template class Network<float>;
extern template class Network<double>;

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_NETWORK_H_

#include "hndp/trainer/nn/network.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "hndp/kinematics.h"
#include "hndp/trainer/nn/relu.h"

namespace hndp::trainer::nn {

namespace {

const NetworkSpec& Checked(const NetworkSpec& spec) {
  const std::string err = spec.Validate();
  if (!err.empty()) throw std::invalid_argument("network spec: " + err);
  return spec;
}

std::vector<Conv2dShape> ConvShapes(const NetworkSpec& s) {
  std::vector<Conv2dShape> out;
  int h = s.image_height, w = s.image_width, c = s.image_channels;
  for (const ConvLayerSpec& l : s.convs) {
    Conv2dShape cs{h, w, c, l.out_channels, l.kernel, l.stride, l.pad};
    out.push_back(cs);
    h = cs.out_h();
    w = cs.out_w();
    c = cs.out_c;
  }
  return out;
}

// Uniform in [-bound, bound] from the top 53 bits: the same numbers on every
// platform (std::uniform_real_distribution is implementation-defined).
double Uniform(std::mt19937_64& rng, double bound) {
  const double u = double(rng() >> 11) * (1.0 / 9007199254740992.0);
  return (2 * u - 1) * bound;
}

}  // namespace

template <typename S>
Network<S>::Network(const NetworkSpec& spec)
    : spec_(Checked(spec)),
      softmax_(ConvShapes(spec).back().out_h(), ConvShapes(spec).back().out_w(),
               ConvShapes(spec).back().out_c) {
  int offset = 0;
  for (const Conv2dShape& cs : ConvShapes(spec_)) {
    convs_.emplace_back(cs);
    conv_offset_.push_back(offset);
    offset += cs.param_count();
  }
  temperature_offset_ = offset;
  offset += SpatialSoftmax<S>::param_count();
  int in = spec_.feature_count();
  for (int h : spec_.hidden) {
    dense_.emplace_back(in, h);
    dense_offset_.push_back(offset);
    offset += dense_.back().param_count();
    in = h;
  }
  head_offset_ = offset;
  dense_.emplace_back(in, spec_.head_outputs());
  dense_offset_.push_back(offset);
  offset += dense_.back().param_count();
  params_.assign(offset, S(0));
  params_[temperature_offset_] = S(spec_.initial_temperature);

  if (spec_.head == HeadType::kNdp)
    ndp_.emplace_back(spec_.dmp, spec_.control_period, spec_.goal_scale, spec_.weight_scale);
  if (spec_.head == HeadType::kVanilla) {
    const int knots = spec_.vanilla_knots > 0 ? spec_.vanilla_knots : spec_.dmp.points;
    vanilla_.emplace_back(spec_.dmp.dof, spec_.dmp.points, knots,
                          HatTimeBasis(spec_.dmp.points, knots), spec_.traj_scale);
  }
}

template <typename S>
void Network<S>::Initialize(uint64_t seed, double head_gain) {
  std::mt19937_64 rng(seed);
  std::fill(params_.begin(), params_.end(), S(0));
  for (size_t i = 0; i < convs_.size(); ++i) {
    const Conv2dShape& cs = convs_[i].shape();
    const double bound = std::sqrt(6.0 / cs.patch());
    S* w = params_.data() + conv_offset_[i];
    for (int k = 0; k < cs.weight_count(); ++k) w[k] = S(Uniform(rng, bound));
  }
  params_[temperature_offset_] = S(spec_.initial_temperature);
  for (size_t i = 0; i < dense_.size(); ++i) {
    const bool head = i + 1 == dense_.size();
    const double bound =
        head ? head_gain / std::sqrt(double(dense_[i].in())) : std::sqrt(6.0 / dense_[i].in());
    S* w = params_.data() + dense_offset_[i];
    for (int k = 0; k < dense_[i].in() * dense_[i].out(); ++k) w[k] = S(Uniform(rng, bound));
  }
}

template <typename S>
Network<S> Network<S>::WithHead(const NetworkSpec& spec, uint64_t seed, double head_gain) const {
  Network<S> out(spec);
  if (out.head_offset_ != head_offset_ || out.convs_.size() != convs_.size() ||
      out.dense_.size() != dense_.size())
    throw std::invalid_argument("network: the new head's spec has a different trunk");
  out.Initialize(seed, head_gain);
  std::copy(params_.begin(), params_.begin() + head_offset_, out.params_.begin());
  return out;
}

template <typename S>
void Network<S>::UnitScaleLastHiddenLayer(const std::vector<SampleInput<S>>& inputs) {
  if (dense_.size() < 2 || inputs.empty()) return;
  const int layer = int(dense_.size()) - 2;
  const int units = dense_[layer].out(), in = dense_[layer].in();
  std::vector<double> sum_sq(size_t(units), 0.0);
  Workspace ws = MakeWorkspace();
  for (const SampleInput<S>& x : inputs) {
    Forward(x, ws);
    for (int j = 0; j < units; ++j)
      sum_sq[size_t(j)] += double(ws.dense_out[layer][j]) * double(ws.dense_out[layer][j]);
  }
  S* w = params_.data() + dense_offset_[layer];
  S* bias = w + size_t(units) * in;
  for (int j = 0; j < units; ++j) {
    const double rms = std::sqrt(sum_sq[size_t(j)] / double(inputs.size()));
    if (rms < 1e-6) continue;
    for (int i = 0; i < in; ++i) w[size_t(j) * in + i] = S(double(w[size_t(j) * in + i]) / rms);
    bias[j] = S(double(bias[j]) / rms);
  }
}

template <typename S>
void Network<S>::Workspace::ZeroOutputGradients() {
  std::fill(d_position.begin(), d_position.end(), S(0));
  std::fill(d_velocity.begin(), d_velocity.end(), S(0));
  std::fill(d_acceleration.begin(), d_acceleration.end(), S(0));
  std::fill(d_head.begin(), d_head.end(), S(0));
  use_d_velocity = use_d_acceleration = false;
}

template <typename S>
typename Network<S>::Workspace Network<S>::MakeWorkspace() const {
  Workspace ws;
  for (const auto& c : convs_) ws.conv_out.emplace_back(c.shape().out_size());
  ws.features.resize(spec_.feature_count());
  for (const auto& d : dense_) ws.dense_out.emplace_back(d.out());
  const size_t traj = spec_.trajectory_head() ? size_t(spec_.dmp.points) * spec_.dmp.dof : 0;
  ws.position.resize(traj);
  ws.d_position.resize(traj);
  if (spec_.head == HeadType::kNdp) {
    ws.velocity.resize(traj);
    ws.acceleration.resize(traj);
    ws.d_velocity.resize(traj);
    ws.d_acceleration.resize(traj);
    ws.ndp = ndp_[0].MakeWorkspace();
  }
  ws.d_head.resize(spec_.head_outputs());
  ws.tool_position.resize(3);
  return ws;
}

template <typename S>
void Network<S>::ToolPosition(const S* q, S* p) const {
  double qd[kMaxJoints];
  for (int d = 0; d < spec_.dof(); ++d) qd[d] = double(q[d]);
  Pose tool;
  if (!ForwardKinematics(spec_.robot, qd, &tool))
    throw std::invalid_argument("network: joint positions are not finite");
  for (int i = 0; i < 3; ++i) p[i] = S(tool.position[i]);
}

template <typename S>
void Network<S>::Forward(const SampleInput<S>& in, Workspace& ws) const {
  const S* x = in.image;
  for (size_t i = 0; i < convs_.size(); ++i) {
    convs_[i].Forward(params_.data() + conv_offset_[i], x, ws.conv_out[i].data(), ws.scratch);
    ReluForward(ws.conv_out[i].data(), long(ws.conv_out[i].size()));
    x = ws.conv_out[i].data();
  }
  softmax_.Forward(params_.data() + temperature_offset_, x, ws.features.data(), ws.softmax);
  S* f = ws.features.data() + softmax_.out_size();
  if (spec_.joint_positions) {
    std::copy(in.q, in.q + spec_.dof(), f);
    f += spec_.dof();
  }
  if (spec_.tool_position) ToolPosition(in.q, f);
  x = ws.features.data();
  for (size_t i = 0; i < dense_.size(); ++i) {
    dense_[i].Forward(params_.data() + dense_offset_[i], x, ws.dense_out[i].data());
    if (i + 1 < dense_.size()) ReluForward(ws.dense_out[i].data(), long(ws.dense_out[i].size()));
    x = ws.dense_out[i].data();
  }
  if (!ndp_.empty())
    ndp_[0].Forward(x, in.q, in.dq, ws.ndp, ws.position.data(), ws.velocity.data(),
                    ws.acceleration.data());
  if (!vanilla_.empty()) vanilla_[0].Forward(x, in.q, ws.position.data());
}

template <typename S>
void Network<S>::Backward(const SampleInput<S>& in, Workspace& ws, S* grad) const {
  // d_a holds dL/d(output of the current layer), d_b the layer input's gradient.
  std::vector<S>& d_head = ws.d_a;
  d_head.assign(spec_.head_outputs(), S(0));
  if (!ndp_.empty()) {
    ndp_[0].Backward(ws.d_position.data(), ws.use_d_velocity ? ws.d_velocity.data() : nullptr,
                     ws.use_d_acceleration ? ws.d_acceleration.data() : nullptr, in.q, ws.ndp,
                     d_head.data());
  } else if (!vanilla_.empty()) {
    vanilla_[0].Backward(ws.d_position.data(), d_head.data());
  } else {
    std::copy(ws.d_head.begin(), ws.d_head.end(), d_head.begin());
  }
  for (int i = int(dense_.size()) - 1; i >= 0; --i) {
    if (i + 1 < int(dense_.size()))
      ReluBackward(ws.dense_out[i].data(), ws.d_a.data(), ws.d_a.data(), long(ws.d_a.size()));
    const S* x = i > 0 ? ws.dense_out[i - 1].data() : ws.features.data();
    ws.d_b.resize(dense_[i].in());
    dense_[i].Backward(params_.data() + dense_offset_[i], x, ws.d_a.data(), ws.d_b.data(),
                       grad + dense_offset_[i]);
    std::swap(ws.d_a, ws.d_b);
  }
  // ws.d_a = dL/dfeatures; the keypoints come first (robot state gets no gradient use).
  const int last = int(convs_.size()) - 1;
  ws.d_b.resize(softmax_.in_size());
  softmax_.Backward(params_.data() + temperature_offset_, ws.conv_out[last].data(), ws.softmax,
                    ws.features.data(), ws.d_a.data(), ws.d_b.data(), grad + temperature_offset_);
  std::swap(ws.d_a, ws.d_b);
  for (int i = last; i >= 0; --i) {
    ReluBackward(ws.conv_out[i].data(), ws.d_a.data(), ws.d_a.data(), long(ws.d_a.size()));
    const S* x = i > 0 ? ws.conv_out[i - 1].data() : in.image;
    S* din = nullptr;
    if (i > 0) {
      ws.d_b.resize(convs_[i].shape().in_size());
      din = ws.d_b.data();
    }
    convs_[i].Backward(params_.data() + conv_offset_[i], x, ws.d_a.data(), din,
                       grad + conv_offset_[i], ws.scratch);
    if (i > 0) std::swap(ws.d_a, ws.d_b);
  }
}

template class Network<float>;
template class Network<double>;

}  // namespace hndp::trainer::nn

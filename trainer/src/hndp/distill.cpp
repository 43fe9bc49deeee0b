#include "hndp/trainer/hndp/distill.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "hndp/trainer/nn/losses.h"

namespace hndp::trainer {

Distiller::Distiller(nn::Network<float>* network, const DistillOptions& options)
    : net_(network),
      options_(options),
      trainer_(network, options.threads),
      adam_(network->parameter_count(), options.adam),
      rng_(options.seed) {
  if (!network->spec().trajectory_head())
    throw std::invalid_argument("distill: the network needs an ndp or vanilla head");
  if (options.batch_size < 1) throw std::invalid_argument("distill: batch_size must be >= 1");
}

double Distiller::SampleLoss(const DistillSample& s, nn::Network<float>::Workspace& ws, double* bc,
                             double* g) const {
  const nn::NetworkSpec& spec = net_->spec();
  const int T = spec.dmp.points, dof = spec.dof();
  const float dt = float(spec.control_period), vw = float(options_.velocity_weight);
  const float rw = float(options_.rest_weight);
  const int rest_from = std::max(1, T - options_.rest_points);
  // Position, velocity and end-at-rest terms against one target, scaled by w.
  auto terms = [&](const float* target, float w) {
    double l = nn::TrajectoryMse(ws.position.data(), target, T, dof, w, ws.d_position.data());
    if (vw > 0)
      l += nn::VelocityMse(ws.position.data(), target, T, dof, dt, w * vw, ws.d_position.data());
    if (rw > 0)
      l += nn::VelocityMse(ws.position.data(), target, T, dof, dt, w * rw, ws.d_position.data(),
                           rest_from);
    return l;
  };
  double l_bc = terms(s.local, 1.0f);
  double l_g = 0;
  if (s.demo) {
    l_g = terms(s.demo, float(options_.alpha));
    l_g /= options_.alpha > 0 ? options_.alpha : 1.0;
  }
  *bc = l_bc;
  *g = l_g;
  return l_bc + options_.alpha * l_g;
}

DistillStats Distiller::RunEpoch(const std::vector<DistillSample>& samples) {
  std::vector<int> order(samples.size());
  std::iota(order.begin(), order.end(), 0);
  // Fisher-Yates with our own index draw: std::shuffle's algorithm is
  // implementation-defined, and model bytes must not depend on the library.
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng_() % i]);
  DistillStats stats;
  std::vector<double> terms;  // per sample: L_BC, L_g (every rank's samples)
  for (size_t start = 0; start < order.size(); start += options_.batch_size) {
    const int n = int(std::min<size_t>(options_.batch_size, order.size() - start));
    auto input = [&](int i) {
      const DistillSample& s = samples[order[start + i]];
      return nn::SampleInput<float>{s.image, s.q, s.dq};
    };
    auto loss = [&](int i, nn::Network<float>::Workspace& ws, double* out) {
      return SampleLoss(samples[order[start + i]], ws, &out[0], &out[1]);
    };
    stats.loss += trainer_.ComputeGradient(n, input, loss, 2, &terms) * n;
    for (int i = 0; i < n; ++i) stats.l_bc += terms[2 * i], stats.l_g += terms[2 * i + 1];
    adam_.Step(net_->parameters().data(), trainer_.gradient().data());
    ++stats.steps;
  }
  const double count = std::max<size_t>(samples.size(), 1);
  stats.loss /= count;
  stats.l_bc /= count;
  stats.l_g /= count;
  return stats;
}

DistillStats Distiller::Evaluate(const std::vector<DistillSample>& samples) {
  std::vector<double> loss(samples.size()), bc(samples.size()), g(samples.size());
  auto input = [&](int i) {
    return nn::SampleInput<float>{samples[i].image, samples[i].q, samples[i].dq};
  };
  trainer_.ForwardEach(int(samples.size()), input, [&](int i, nn::Network<float>::Workspace& ws) {
    ws.ZeroOutputGradients();  // SampleLoss accumulates gradients we do not use here
    loss[i] = SampleLoss(samples[i], ws, &bc[i], &g[i]);
  });
  DistillStats stats;
  for (size_t i = 0; i < samples.size(); ++i)
    stats.loss += loss[i], stats.l_bc += bc[i], stats.l_g += g[i];
  const double count = std::max<size_t>(samples.size(), 1);
  stats.loss /= count;
  stats.l_bc /= count;
  stats.l_g /= count;
  return stats;
}

}  // namespace hndp::trainer

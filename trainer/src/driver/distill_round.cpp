// One round's distillation of the local experts into the global policy
// (L_BC + alpha L_g), the policy network's spec and its head's start.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "hndp/trainer/driver/hndp_driver.h"
#include "hndp/trainer/hndp/distill.h"

#include "driver/driver_steps.h"
#include "driver/progress.h"

namespace hndp::trainer::driver {

nn::NetworkSpec HndpTrainer::PolicySpec() const {
  const TrainingState& s = inputs_.state;
  const TrainConfig& c = s.config;
  const int side_w = c.image > 0 ? c.image : inputs_.native_width;
  const int side_h = c.image > 0 ? c.image : inputs_.native_height;
  nn::NetworkSpec spec =
      nn::DefaultNetworkSpec(inputs_.robot, side_h, side_w, inputs_.channels, s.points, c.n_basis);
  spec.convs = c.convs;
  spec.hidden = c.hidden;
  spec.dmp = Settings(c, inputs_.robot.dof, s.points);
  for (int ch = 0; ch < 3; ++ch) spec.mean[ch] = 0.5f, spec.std[ch] = 0.25f;
  const int dof = inputs_.robot.dof;
  // Output scales from the round-0 local fits, so raw head outputs are O(1).
  for (int d = 0; d < dof; ++d) {
    double g = 0.05, w = 1.0, t = 0.05;
    for (const Expert& e : s.experts) {
      if (!e.goal.empty()) g = std::max(g, std::abs(e.goal[d] - e.y0[d]));
      for (int i = 0; i < c.n_basis && !e.w.empty(); ++i)
        w = std::max(w, std::abs(e.w[size_t(d) * c.n_basis + i]));
      for (int k = 0; k < s.points; ++k)
        t = std::max(t, std::abs(e.demo[size_t(k) * dof + d] - e.y0[d]));
    }
    spec.goal_scale[d] = float(g);
    spec.weight_scale[d] = float(w);
    spec.traj_scale[d] = float(t);
  }
  if (c.head == nn::HeadType::kVanilla) {
    spec.head = nn::HeadType::kVanilla;
    spec.vanilla_knots = c.vanilla_knots;
  }
  return spec;
}

// The first policy is the mean expert (driver_steps.h).
void StartHeadAtMeanExpert(nn::Network<float>& net, const TrainingState& s) {
  const nn::NetworkSpec& spec = net.spec();
  if (!spec.trajectory_head() || s.experts.empty()) return;
  const int last = net.dense_count() - 1;
  const nn::Dense<float>& head = net.dense(last);
  float* weights = net.parameters().data() + net.dense_offset(last);
  float* bias = weights + head.in() * head.out();
  std::fill(weights, bias, 0.0f);
  const int dof = spec.dof(), points = spec.dmp.points;
  std::vector<double> mean(size_t(head.out()), 0.0);
  const double share = 1.0 / double(s.experts.size());
  for (const Expert& e : s.experts) {
    if (spec.head == nn::HeadType::kNdp) {
      if (e.goal.empty()) return;
      const int n = spec.dmp.n_basis;
      for (int d = 0; d < dof; ++d) {
        mean[size_t(d) * (n + 1)] += share * (e.goal[d] - e.y0[d]) / spec.goal_scale[d];
        for (int i = 0; i < n; ++i)
          mean[size_t(d) * (n + 1) + 1 + i] +=
              share * e.w[size_t(d) * n + i] / spec.weight_scale[d];
      }
    } else {
      const int knots = head.out() / dof;
      const double spacing = knots > 1 ? double(points - 1) / (knots - 1) : 0.0;
      for (int k = 0; k < knots; ++k) {
        const size_t t = size_t(std::lround(k * spacing));
        for (int d = 0; d < dof; ++d)
          mean[size_t(k) * dof + d] += share * (e.demo[t * dof + d] - e.y0[d]) / spec.traj_scale[d];
      }
    }
  }
  for (int i = 0; i < head.out(); ++i) bias[i] = float(mean[size_t(i)]);
}

void HndpTrainer::Distill(const RunOptions& o, int* budget, bool last) {
  TrainingState& s = inputs_.state;
  const TrainConfig& c = s.config;
  const nn::NetworkSpec& spec = net_->spec();
  if (int(s.history.size()) <= s.round) {
    RoundSummary r;
    r.round = s.round;
    double rm = 0;
    for (const Expert& e : s.experts) rm += e.rmse / double(s.experts.size());
    r.local_rmse = c.local_to_global ? rm : 0;
    r.observations = int(s.observations.size());
    s.history.push_back(r);
  }
  RoundSummary& sum = s.history[s.round];
  const auto t0 = std::chrono::steady_clock::now();
  // Samples: every observation learns its expert's rollout (L_BC) and demo (L_g);
  // without local-to-global the demo is the only target.
  {
    std::vector<const Observation*> fresh;
    for (size_t k = prepared_.size(); k < s.observations.size(); ++k)
      fresh.push_back(&s.observations[k]);
    for (auto& img : PrepareShared(*images_, fresh, spec)) prepared_.push_back(std::move(img));
  }
  std::vector<std::vector<float>> local(s.experts.size()), demo(s.experts.size());
  for (size_t i = 0; i < s.experts.size(); ++i) {
    local[i] = ToFloat(c.local_to_global ? s.experts[i].rollout : s.experts[i].demo);
    demo[i] = ToFloat(s.experts[i].demo);
  }
  std::vector<std::vector<float>> qs;
  for (const Observation& x : s.observations) qs.push_back(ToFloat(x.q));
  std::vector<DistillSample> samples;
  for (size_t k = 0; k < s.observations.size(); ++k) {
    DistillSample d;
    d.image = prepared_[k].data();
    d.q = qs[k].data();
    d.local = local[s.observations[k].expert].data();
    d.demo = c.local_to_global ? demo[s.observations[k].expert].data() : nullptr;
    samples.push_back(d);
  }
  DistillOptions opt;
  opt.alpha = s.alpha;
  opt.velocity_weight = c.velocity_weight;
  opt.rest_weight = c.rest_weight;
  opt.rest_points = std::max(1, int(std::lround(0.5 / spec.control_period)));
  opt.batch_size = c.batch;
  opt.threads = c.threads;
  opt.adam.learning_rate = c.lr;
  opt.adam.max_grad_norm = c.max_grad_norm;
  const int total = c.rounds * c.epochs;
  Progress bar(o.progress, total);
  char what[48];
  std::snprintf(what, sizeof what, "round %d/%d distill", s.round + 1, c.rounds);
  const double now = double(samples.size());
  auto work_left = [&] {
    return DistillImagesLeft(c, s.round, s.epoch, int(samples.size()), int(s.region_names.size()),
                             last ? s.round + 1 : c.rounds);
  };
  int here = 0;
  while (s.epoch < c.epochs) {
    if (o.max_epochs > 0 && *budget <= 0) return;
    opt.seed = Mix(s.seed, 0xD157, uint64_t(s.round), uint64_t(s.epoch));
    opt.adam.learning_rate = DistillLearningRate(c, s.round, s.epoch);
    Distiller dist(net_.get(), opt);
    if (adam_steps_ > 0) dist.optimizer().Restore(adam_steps_, adam_m_, adam_v_);
    const DistillStats st = dist.RunEpoch(samples);
    times_.steps += st.steps;
    times_.distill_traffic.bytes += dist.step_traffic();
    times_.distill_traffic.steps += st.steps;
    times_.distill_traffic.parameters = net_->parameter_count();
    adam_steps_ = dist.optimizer().steps();
    adam_m_ = dist.optimizer().first_moment();
    adam_v_ = dist.optimizer().second_moment();
    sum.loss = st.loss, sum.l_bc = st.l_bc, sum.l_g = st.l_g;
    ++s.epoch;
    --*budget;
    ++here;
    bar.Update(s.round * c.epochs + s.epoch, what, st.loss, here * now, work_left());
    if (s.epoch < c.epochs) Save(o);
  }
  bar.Newline();
  if (c.epochs == 0) {
    Distiller dist(net_.get(), opt);
    const DistillStats st = dist.Evaluate(samples);
    sum.loss = st.loss, sum.l_bc = st.l_bc, sum.l_g = st.l_g;
  }
  sum.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  adam_steps_ = 0;
  adam_m_.clear();
  adam_v_.clear();
  s.phase = TrainingPhase::kJudge;
  s.epoch = 0;
  // Before the checkpoint: a run killed in between redoes the last epoch and
  // hands the model out again; after it, the model would be lost.
  if (o.on_model) o.on_model(s.round, ModelBytes());
  Save(o);
}

}  // namespace hndp::trainer::driver

// Trunk pretraining (paper Section IV): object position regression, digit
// classification when writing; the trunk is then kept (pretrain_cache.h) and
// the policy head put on it.
#include "hndp/trainer/driver/hndp_driver.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "hndp/io/error.h"
#include "hndp/trainer/comm.h"
#include "hndp/trainer/driver/pretrain_cache.h"
#include "hndp/trainer/nn/adam.h"
#include "hndp/trainer/nn/checkpoint.h"
#include "hndp/trainer/nn/losses.h"
#include "hndp/trainer/nn/minibatch.h"
#include "hndp/trainer/source_fingerprint.h"

#include "driver/driver_steps.h"
#include "driver/progress.h"

namespace hndp::trainer::driver {

using nlohmann::json;
namespace fs = std::filesystem;

// What pretraining learns from: the observations with a digit label (writing)
// or an object, their joint states, and the object positions normalised over
// the set (the position head is discarded, so only the trunk sees the scale).
struct HndpTrainer::PretrainSet {
  bool digits = false;
  std::vector<const Observation*> data;
  std::vector<std::vector<float>> qs;
  std::vector<std::array<float, 3>> targets;
  double mean[3] = {0, 0, 0}, scale[3] = {0, 0, 0};

  PretrainSet(const std::vector<Observation>& pretrain, bool writes_digits)
      : digits(writes_digits) {
    for (const Observation& x : pretrain)
      if (digits ? x.label >= 0 : x.has_object) data.push_back(&x);
    for (const Observation* x : data)
      for (int i = 0; i < 3; ++i) mean[i] += x->object[i] / double(data.size());
    for (const Observation* x : data)
      for (int i = 0; i < 3; ++i)
        scale[i] += std::pow(x->object[i] - mean[i], 2) / double(data.size());
    for (int i = 0; i < 3; ++i) scale[i] = std::max(0.01, std::sqrt(scale[i]));  // SD, >= 1 cm
    for (const Observation* x : data) {
      std::array<float, 3> t{};
      for (int i = 0; i < 3; ++i) t[i] = float((x->object[i] - mean[i]) / scale[i]);
      targets.push_back(t);
      qs.push_back(ToFloat(x->q));
    }
  }
};

void HndpTrainer::Pretrain(const RunOptions& o, int* budget) {
  TrainingState& s = inputs_.state;
  const nn::NetworkSpec policy = PolicySpec();
  const PretrainSet set(inputs_.pretrain, WritesDigits(s));
  if (set.data.empty() || s.config.pretrain_epochs == 0) {
    net_ = std::make_unique<nn::Network<float>>(policy);
    net_->Initialize(Mix(s.seed, 0x1417));
    StartHeadAtMeanExpert(*net_, s);
    s.phase = TrainingPhase::kDistill;
    s.epoch = 0;
    return;
  }
  nn::NetworkSpec ps = policy;
  ps.head = set.digits ? nn::HeadType::kDigitClass : nn::HeadType::kObjectPosition;
  if (!net_) {
    net_ = std::make_unique<nn::Network<float>>(ps);
    net_->Initialize(Mix(s.seed, 0x1417));
  }
  if (pretrain_prepared_.size() != set.data.size()) {
    pretrain_prepared_ = PrepareShared(*images_, set.data, ps);
  }
  const std::string kept = KeptTrunkPath(o.pretrained_dir, ps, set);
  if (!kept.empty() && fs::exists(kept)) {
    const nn::Checkpoint ck = nn::LoadCheckpoint(kept);
    if (json(PretrainedPart(ck.spec)) != json(PretrainedPart(ps)))
      throw hndp::InputError(kept + ": pretrained trunk of another network spec");
    net_ = std::make_unique<nn::Network<float>>(nn::NetworkFromCheckpoint(ck));
    if (o.log) o.log(ck.meta.value("summary", std::string("pretrain")) + " (kept in " + kept + ")");
  } else if (!TrainTrunk(o, ps, set, kept, budget)) {
    return;  // out of this call's epochs; the checkpoint continues it
  }
  net_ = std::make_unique<nn::Network<float>>(net_->WithHead(policy, Mix(s.seed, 0x4EAD)));
  StartHeadAtMeanExpert(*net_, s);
  adam_steps_ = 0;
  adam_m_.clear();
  adam_v_.clear();
  s.phase = TrainingPhase::kDistill;
  s.epoch = 0;
  Save(o);
}

// Everything pretraining reads, hashed: a run with the same inputs finds the
// trunk it would train in `dir` ("" = no folder, no path).
std::string HndpTrainer::KeptTrunkPath(const std::string& dir, const nn::NetworkSpec& ps,
                                       const PretrainSet& set) const {
  if (dir.empty()) return "";
  const TrainConfig& c = inputs_.state.config;
  PretrainKey key;
  key.Add(json(PretrainedPart(ps)).dump());
  const uint64_t seed = inputs_.state.seed;
  const double settings[] = {double(c.pretrain_epochs), c.pretrain_lr, double(c.batch),
                             c.max_grad_norm};
  key.Add(&seed, sizeof seed);
  key.Add(settings, sizeof settings);
  for (size_t k = 0; k < set.data.size(); ++k) {
    key.Add(pretrain_prepared_[k]);
    key.Add(set.qs[k]);
    key.Add(set.targets[k].data(), sizeof set.targets[k]);
    key.Add(&set.data[k]->label, sizeof set.data[k]->label);
  }
  return PretrainedTrunkPath(dir, key);
}

bool HndpTrainer::TrainTrunk(const RunOptions& o, const nn::NetworkSpec& ps, const PretrainSet& set,
                             const std::string& kept, int* budget) {
  TrainingState& s = inputs_.state;
  const TrainConfig& c = s.config;
  const size_t count = set.data.size();
  nn::AdamOptions ao;
  ao.learning_rate = c.pretrain_lr;
  ao.max_grad_norm = c.max_grad_norm;
  nn::MinibatchTrainer<float> mt(net_.get(), c.threads);
  Progress bar(o.progress, c.pretrain_epochs);
  Comm::Traffic traffic_seen;  // mt's traffic already in times_
  int here = 0;                // epochs in this call (a resumed run starts at s.epoch > 0)
  std::string summary;         // pretraining's log line
  while (s.epoch < c.pretrain_epochs) {
    if (o.max_epochs > 0 && *budget <= 0) return false;
    nn::Adam adam(net_->parameter_count(), ao);
    if (adam_steps_ > 0) adam.Restore(adam_steps_, adam_m_, adam_v_);
    std::mt19937_64 rng(Mix(s.seed, 0x5EED, 0, uint64_t(s.epoch)));
    std::vector<int> order(count);
    for (size_t i = 0; i < order.size(); ++i) order[i] = int(i);
    for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
    double loss = 0;
    for (size_t start = 0; start < order.size(); start += c.batch) {
      const int n = int(std::min<size_t>(c.batch, order.size() - start));
      auto input = [&](int i) {
        const int k = order[start + i];
        return nn::SampleInput<float>{pretrain_prepared_[k].data(), set.qs[k].data(), nullptr};
      };
      auto lossf = [&](int i, nn::Network<float>::Workspace& ws) -> double {
        const int k = order[start + i];
        if (set.digits)
          return nn::CrossEntropy(ws.head_output().data(), ps.classes, set.data[k]->label,
                                  ws.d_head.data());
        return nn::Mse(ws.head_output().data(), set.targets[k].data(), 3, ws.d_head.data());
      };
      loss += mt.ComputeGradient(n, input, lossf) * n;
      adam.Step(net_->parameters().data(), mt.gradient().data());
      ++times_.steps;
      ++times_.pretrain_traffic.steps;
    }
    adam_steps_ = adam.steps();
    times_.pretrain_traffic.bytes += mt.step_traffic() - traffic_seen;
    traffic_seen = mt.step_traffic();
    times_.pretrain_traffic.parameters = net_->parameter_count();
    adam_m_ = adam.first_moment();
    adam_v_ = adam.second_moment();
    ++s.epoch;
    --*budget;
    ++here;
    bar.Update(s.epoch, "pretrain", loss / double(count), double(here) * count,
               double(c.pretrain_epochs - s.epoch) * count);
    if ((o.log || !kept.empty()) && s.epoch == c.pretrain_epochs) {
      char b[160];
      std::snprintf(b, sizeof b, "pretrain: %zu images, %d epochs, %s loss %.4f", count,
                    c.pretrain_epochs, set.digits ? "cross-entropy" : "position MSE (normalised)",
                    loss / double(count));
      summary = b + PretrainScore(ps, set);
      bar.Newline();
      if (o.log) o.log(summary);
    }
    if (s.epoch < c.pretrain_epochs) Save(o);
  }
  // Pretraining leaves the features at whatever scale its head liked (RMS ~5
  // after digit classification); unit scale makes the policy head's steps the
  // same in every task. With the lower rates of the presets it took held-out
  // writing 3/10 -> 9/10, scooping 22/30 -> 28/30, pouring 14/30 -> 21/30
  // (docs/HNDP.md, "What the presets are tuned for").
  std::vector<nn::SampleInput<float>> inputs;
  for (size_t k = 0; k < count; ++k)
    inputs.push_back({pretrain_prepared_[k].data(), set.qs[k].data(), nullptr});
  net_->UnitScaleLastHiddenLayer(inputs);
  if (!kept.empty() && TrainingComm().lead()) {  // every rank has the trunk; one keeps it
    std::error_code ec;
    fs::create_directories(o.pretrained_dir, ec);
    if (ec)
      throw hndp::InputError(o.pretrained_dir + ": cannot create the folder: " + ec.message());
    nn::SaveCheckpoint(kept, nn::MakeCheckpoint(*net_, nullptr,
                                                {{"summary", summary},
                                                 {"trainer_source", TrainerSourceFingerprint()}}));
  }
  return true;
}

// Held-out score of the pretrained trunk on inputs_.pretrain_check: can it
// see what the policy needs? A dataset holds no images out (a small one needs
// all it has), so there the training images are scored: that still shows
// labels or poses the trunk could not learn.
std::string HndpTrainer::PretrainScore(const nn::NetworkSpec& ps, const PretrainSet& set) const {
  const bool held_out = !inputs_.pretrain_check.empty();
  const std::vector<Observation>& scored = held_out ? inputs_.pretrain_check : inputs_.pretrain;
  int checked = 0, right = 0;
  double se = 0;
  auto ws = net_->MakeWorkspace();
  for (const Observation& x : scored) {
    if (set.digits ? x.label < 0 : !x.has_object) continue;
    const std::vector<float> img = PrepareFor(images_->Load(x), ps), q = ToFloat(x.q);
    net_->Forward(nn::SampleInput<float>{img.data(), q.data(), nullptr}, ws);
    const float* out = ws.head_output().data();
    ++checked;
    if (set.digits)
      right += int(std::max_element(out, out + ps.classes) - out) == x.label;
    else
      for (int i = 0; i < 2; ++i)  // on the table: x, y
        se += std::pow(out[i] * set.scale[i] + set.mean[i] - x.object[i], 2);
  }
  if (checked == 0) return "";
  const char* which = held_out ? "held-out" : "of its training";
  const char* note = held_out ? "" : " (none held out)";
  char b[160];
  if (set.digits)
    std::snprintf(b, sizeof b, "; %d %s digits%s: %.1f%% classified right", checked, which, note,
                  100.0 * right / checked);
  else
    std::snprintf(b, sizeof b, "; %d %s scenes%s: object x, y RMS error %.1f mm", checked, which,
                  note, 1000 * std::sqrt(se / (2.0 * checked)));
  return b;
}

}  // namespace hndp::trainer::driver

// The H-NDP state machine (hndp_driver.h): pretrain -> distill -> judge ->
// refine -> distill ... -> done, checkpointed after every epoch.
#include "hndp/trainer/driver/hndp_driver.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "hndp/io/error.h"
#include "hndp/model_builder.h"
#include "hndp/trainer/comm.h"
#include "hndp/trainer/export/model_export.h"
#include "hndp/trainer/nn/checkpoint.h"

#include "driver/driver_steps.h"

namespace hndp::trainer::driver {

using nlohmann::json;

namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

HndpTrainer::HndpTrainer(TrainingInputs inputs, const ImageSource* images)
    : inputs_(std::move(inputs)), images_(images) {
  TrainingState& s = inputs_.state;
  if (s.experts.empty()) throw std::invalid_argument("no training regions");
  if (s.observations.empty()) throw std::invalid_argument("no observations to train on");
  const auto t0 = std::chrono::steady_clock::now();
  FitExperts(nullptr);
  times_.fit = Seconds(t0);
  s.phase = TrainingPhase::kPretrain;
  s.round = 0;
  s.epoch = 0;
}

std::unique_ptr<HndpTrainer> HndpTrainer::Resume(const std::string& path, TrainingInputs inputs,
                                                 const ImageSource* images) {
  const nn::Checkpoint ck = nn::LoadCheckpoint(path);
  std::unique_ptr<HndpTrainer> t(new HndpTrainer(std::move(inputs), images));
  TrainingState saved = StateFromJson(ck.meta.at("state"));
  const TrainingState& fresh = t->inputs_.state;
  if (saved.seed != fresh.seed || saved.task != fresh.task ||
      TrainConfigForTaskJson(saved.config, {saved.task, WritesDigits(saved)}) !=
          TrainConfigForTaskJson(fresh.config, {fresh.task, WritesDigits(fresh)}) ||
      saved.region_names != fresh.region_names)
    throw hndp::InputError(path + ": checkpoint was made with another task, seed or config");
  t->inputs_.state = std::move(saved);
  t->net_ = std::make_unique<nn::Network<float>>(nn::NetworkFromCheckpoint(ck));
  t->adam_steps_ = ck.has_adam ? ck.adam_steps : 0;
  t->adam_m_ = ck.adam_m;
  t->adam_v_ = ck.adam_v;
  return t;
}

void HndpTrainer::Save(const RunOptions& o) const {
  // Every rank holds the same state; the first alone writes it.
  if (o.checkpoint_path.empty() || !net_ || !TrainingComm().lead()) return;
  nn::Adam adam(net_->parameter_count(), {});
  if (adam_steps_ > 0) adam.Restore(adam_steps_, adam_m_, adam_v_);
  json meta = {{"state", StateToJson(inputs_.state)}};
  nn::SaveCheckpoint(o.checkpoint_path,
                     nn::MakeCheckpoint(*net_, adam_steps_ > 0 ? &adam : nullptr, meta));
  if (o.on_checkpoint) o.on_checkpoint();
}

std::vector<uint8_t> HndpTrainer::ModelBytes() const {
  ExportInfo info;
  info.name = "hndp-" + inputs_.state.task;
  info.task = inputs_.state.task;
  info.seed = inputs_.state.seed;
  if (!inputs_.robot_name.empty()) info.robot_name = inputs_.robot_name;
  info.joint_names = inputs_.state.joint_names;
  info.dataset_id = inputs_.dataset_id;
  info.created_utc = "1970-01-01T00:00:00Z";  // fixed: model bytes depend on inputs + seed only
  return BuildModel(ToModelSpec(*net_, info));
}

void HndpTrainer::RefineRound(const std::vector<RegionRun>& runs) {
  TrainingState& s = inputs_.state;
  if (s.phase != TrainingPhase::kJudge)
    throw std::logic_error("RefineRound: round " + std::to_string(s.round) + " is not finished");
  const size_t n = s.experts.size();
  const int regions = int(s.region_names.size());
  // a_i = 1 when the global policy succeeded in region i (any judged run);
  // the coupling target is the mean of its successful trajectories there.
  std::vector<std::vector<double>> mean(regions);
  std::vector<int> count(regions, 0);
  for (const RegionRun& r : runs) {
    if (r.region < 0 || r.region >= regions) throw std::out_of_range("run of an unknown region");
    if (!r.success || r.executed.empty()) continue;
    if (mean[r.region].empty()) mean[r.region].assign(r.executed.size(), 0.0);
    for (size_t k = 0; k < r.executed.size(); ++k) mean[r.region][k] += r.executed[k];
    ++count[r.region];
  }
  std::vector<std::vector<double>> couple(n);
  for (size_t i = 0; i < n; ++i) {
    Expert& e = s.experts[i];
    e.a = count[e.region] > 0 ? 1.0 : 0.0;
    if (e.a > 0) {
      couple[i] = mean[e.region];
      for (double& v : couple[i]) v /= count[e.region];
    }
  }
  if (s.config.local_to_global) FitExperts(&couple);
  // New observations, each assigned to one of its region's experts in turn.
  std::vector<int> first(regions, -1), per(regions, 0), seen(regions, 0);
  for (size_t i = 0; i < n; ++i) {
    if (first[s.experts[i].region] < 0) first[s.experts[i].region] = int(i);
    ++per[s.experts[i].region];
  }
  for (const Observation& x : s.observations) ++seen[x.region];
  for (const RegionRun& r : runs) {
    Observation x = r.observation;
    x.region = r.region;
    x.expert = first[r.region] + seen[r.region] % per[r.region];
    ++seen[r.region];
    s.observations.push_back(std::move(x));
  }
  s.round += 1;
  s.phase = TrainingPhase::kDistill;
  s.epoch = 0;
}

bool HndpTrainer::Run(const std::function<RoundExecutor*(int)>& executor, const RunOptions& o) {
  TrainingState& s = inputs_.state;
  int budget = o.max_epochs;
  auto log = [&](const std::string& line) {
    if (o.log) o.log(line);
  };
  for (;;) {
    if (s.phase == TrainingPhase::kDone) return true;
    if (o.max_epochs > 0 && budget <= 0 && s.phase != TrainingPhase::kJudge) {
      Save(o);
      return false;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (s.phase == TrainingPhase::kPretrain) {
      Pretrain(o, &budget);
      times_.pretrain += Seconds(t0);
    } else if (s.phase == TrainingPhase::kDistill) {
      if (!net_) throw std::logic_error("distill without a network");
      // The round after this one is distilled here only if this one's model
      // is judged here (a robot round ends at the recordings).
      Distill(o, &budget, !executor || !executor(s.round));
      times_.distill += Seconds(t0);
    } else {  // TrainingPhase::kJudge
      RoundExecutor* ex = executor ? executor(s.round) : nullptr;
      if (!ex) {
        Save(o);
        return false;
      }
      const std::vector<RegionRun> runs = ex->Execute(s, ModelBytes(), s.round);
      RoundSummary& sum = s.history[s.round];
      sum.judged = 0;
      sum.successes = 0;
      double lg = 0;
      long lgn = 0;
      for (const RegionRun& r : runs) {
        if (r.executed.empty()) continue;
        ++sum.judged;
        sum.successes += r.success ? 1 : 0;
        for (const Expert& e : s.experts)
          if (e.region == r.region && e.rollout.size() == r.executed.size()) {
            for (size_t k = 0; k < e.rollout.size(); ++k)
              lg += (r.executed[k] - e.rollout[k]) * (r.executed[k] - e.rollout[k]);
            lgn += long(e.rollout.size());
            break;
          }
      }
      sum.local_global_rms = lgn ? std::sqrt(lg / double(lgn)) : -1;
      char b[256];
      std::snprintf(b, sizeof b,
                    "round %d/%d: local RMSE %.4f rad, train success %d/%d (%.2f), loss %.5f "
                    "(L_BC %.5f, L_g %.5f), global-local RMS %.4f rad, %d observations, %.1f s",
                    s.round + 1, s.config.rounds, sum.local_rmse, sum.successes, sum.judged,
                    sum.judged ? double(sum.successes) / sum.judged : 0.0, sum.loss, sum.l_bc,
                    sum.l_g, sum.local_global_rms, sum.observations, sum.seconds);
      log(b);
      if (s.round + 1 < s.config.rounds) {
        RefineRound(runs);
      } else {
        s.phase = TrainingPhase::kDone;
      }
      times_.judge += Seconds(t0);
      Save(o);
    }
  }
}

}  // namespace hndp::trainer::driver

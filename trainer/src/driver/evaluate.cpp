#include "hndp/trainer/driver/evaluate.h"

#include <cmath>
#include <functional>
#include <stdexcept>

#include "hndp/io/error.h"
#include "hndp/trainer/comm.h"

#include "driver/state_json.h"

namespace hndp::trainer::driver {

RuntimePolicy::RuntimePolicy(const std::vector<uint8_t>& bytes)
    : model_(std::make_shared<Model>()) {
  Status s = Model::LoadBytes(bytes.data(), bytes.size(), model_.get());
  if (!s.ok()) throw hndp::Error(std::string("model: ") + s.message());
  PolicyOptions o;
  o.check_safety = false;
  s = Policy::Create(model_, &policy_, o);
  if (!s.ok()) throw hndp::Error(std::string("policy: ") + s.message());
}

JointTrajectory RuntimePolicy::Run(const cv::Mat& image, const double* q) {
  ImageView v;
  v.data = image.data;
  v.width = image.cols;
  v.height = image.rows;
  v.channels = image.channels();
  v.row_bytes = image.step[0];
  JointState st;
  st.position = q;
  st.dof = model_->dof();
  TrajectoryView t;
  Status s = policy_->Infer(v, st, &t);
  if (!s.ok() && s.code() != StatusCode::kUnsafeTrajectory)
    throw hndp::Error(s.message());  // the runtime's "infer: ..."
  JointTrajectory out;
  out.dof = t.dof;
  out.period = t.period;
  out.q.assign(t.position, t.position + size_t(t.points) * t.dof);
  return out;
}

double RmsJerk(const JointTrajectory& tr, const double* q0) {
  const int T = tr.points(), d = tr.dof;
  if (T < 3 || d == 0) return 0;
  auto at = [&](int k, int j) { return k < 0 ? q0[j] : tr.q[size_t(k) * d + j]; };
  double sum = 0;
  long n = 0;
  const double p3 = tr.period * tr.period * tr.period;
  for (int k = 2; k < T; ++k)
    for (int j = 0; j < d; ++j) {
      const double jerk = (at(k, j) - 3 * at(k - 1, j) + 3 * at(k - 2, j) - at(k - 3, j)) / p3;
      sum += jerk * jerk;
      ++n;
    }
  return std::sqrt(sum / double(n));
}

void WilsonInterval(int k, int n, double* lo, double* hi) {
  if (n <= 0) {
    *lo = 0, *hi = 1;
    return;
  }
  const double z = 1.959963984540054, p = double(k) / n, z2 = z * z / n;
  const double c = (p + z2 / 2) / (1 + z2);
  const double h = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / (1 + z2);
  *lo = std::max(0.0, c - h);
  *hi = std::min(1.0, c + h);
}

namespace {

void Judge(const Task& task, EvalTrial* trial) {
  trial->verdict = task.Judge(trial->scene, trial->executed);
  trial->rms_jerk = RmsJerk(trial->executed, trial->scene.start_q.data());
}

// The counts over judged trials, in their order.
EvalResult Tally(std::vector<EvalTrial> trials) {
  EvalResult r;
  double jerk = 0;
  for (EvalTrial& trial : trials) {
    jerk += trial.rms_jerk;
    r.successes += trial.verdict.success ? 1 : 0;
    for (const auto& [name, value] : trial.verdict.metrics)
      if (name == "rate_limits_ok" && value == 0)
        ++r.over_rate_limits, r.over_rate_limits_succeeded += trial.verdict.success ? 1 : 0;
    ++r.trials;
    r.details.push_back(std::move(trial));
  }
  r.rms_jerk = r.trials ? jerk / r.trials : 0;
  return r;
}

// A trial's outcome as bytes between ranks (CBOR keeps every double's bits):
// the result gathered from the ranks is the one a single process computes.
std::vector<uint8_t> PackOutcome(const EvalTrial& t) {
  return ToBytes({{"dof", t.executed.dof},
                  {"period", t.executed.period},
                  {"q", t.executed.q},
                  {"success", t.verdict.success},
                  {"reasons", t.verdict.reasons},
                  {"metrics", t.verdict.metrics},
                  {"rms_jerk", t.rms_jerk}});
}

void UnpackOutcome(const std::vector<uint8_t>& bytes, EvalTrial* t) {
  const nlohmann::json j = FromBytes(bytes);
  t->executed.dof = j.at("dof");
  t->executed.period = j.at("period");
  t->executed.q = j.at("q").get<std::vector<double>>();
  t->verdict.success = j.at("success");
  t->verdict.reasons = j.at("reasons").get<std::vector<std::string>>();
  t->verdict.metrics = j.at("metrics").get<std::vector<std::pair<std::string, double>>>();
  t->rms_jerk = j.at("rms_jerk");
}

// Trial i = judged(i) for the trials this rank owns among the ranks of
// TrainingComm() (comm.h); every rank ends with all n, scenes from `scene(i)`.
std::vector<EvalTrial> JudgedOnRanks(int n, const std::function<const Scene&(int)>& scene,
                                     const std::function<EvalTrial(int)>& judged) {
  // One thread per rank: a RuntimePolicy's arena is not shared between threads.
  const auto outcomes =
      ShareIndexed(TrainingComm(), n, 1, [&](int i) { return PackOutcome(judged(i)); });
  std::vector<EvalTrial> trials(size_t(std::max(n, 0)));
  for (int i = 0; i < n; ++i) {
    trials[size_t(i)].scene = scene(i);
    UnpackOutcome(outcomes[size_t(i)], &trials[size_t(i)]);
  }
  return trials;
}

}  // namespace

EvalResult JudgeTrials(const Task& task, std::vector<EvalTrial> trials) {
  return Tally(JudgedOnRanks(
      int(trials.size()), [&](int i) -> const Scene& { return trials[size_t(i)].scene; },
      [&](int i) {
        EvalTrial t = trials[size_t(i)];
        Judge(task, &t);
        return t;
      }));
}

// The scenes are shared among the ranks: each renders, runs and judges its own.
EvalResult EvaluateScenes(const Task& task, const std::vector<uint8_t>& bytes,
                          const std::vector<Scene>& scenes) {
  RuntimePolicy policy(bytes);
  return Tally(JudgedOnRanks(
      int(scenes.size()), [&](int i) -> const Scene& { return scenes[size_t(i)]; },
      [&](int i) {
        EvalTrial t;
        t.scene = scenes[size_t(i)];
        t.executed = policy.Run(task.RenderObservation(t.scene), t.scene.start_q.data());
        Judge(task, &t);
        return t;
      }));
}

EvalResult EvaluateModel(const Task& task, const std::vector<uint8_t>& bytes, Split split,
                         int trials, uint64_t seed, int round, int regions) {
  int count = task.RegionCount(split);
  if (regions > 0 && regions < count) count = regions;
  std::vector<Scene> scenes;
  for (int t = 0; t < trials; ++t)
    scenes.push_back(task.SampleScene(split, t % count, round,
                                      EvalSceneSeed(seed, t % count, t / count, count)));
  return EvaluateScenes(task, bytes, scenes);
}

EvalResult EvaluateSceneSeeds(const Task& task, const std::vector<uint8_t>& bytes, Split split,
                              const std::vector<uint64_t>& seeds) {
  const uint64_t count = uint64_t(task.RegionCount(split));
  std::vector<Scene> scenes;
  for (const uint64_t s : seeds) scenes.push_back(task.SampleScene(split, int(s % count), 0, s));
  return EvaluateScenes(task, bytes, scenes);
}

}  // namespace hndp::trainer::driver

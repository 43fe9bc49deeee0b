#include "hndp/trainer/driver/evaluate.h"

#include <cmath>
#include <stdexcept>

#include "hndp/io/error.h"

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

EvalResult JudgeTrials(const Task& task, std::vector<EvalTrial> trials) {
  EvalResult r;
  double jerk = 0;
  for (EvalTrial& trial : trials) {
    trial.verdict = task.Judge(trial.scene, trial.executed);
    trial.rms_jerk = RmsJerk(trial.executed, trial.scene.start_q.data());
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

EvalResult EvaluateScenes(const Task& task, const std::vector<uint8_t>& bytes,
                          const std::vector<Scene>& scenes) {
  RuntimePolicy policy(bytes);
  std::vector<EvalTrial> trials;
  for (const Scene& scene : scenes) {
    EvalTrial trial;
    trial.scene = scene;
    trial.executed = policy.Run(task.RenderObservation(scene), scene.start_q.data());
    trials.push_back(std::move(trial));
  }
  return JudgeTrials(task, std::move(trials));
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

// The local experts' fits (Algorithm 1): a DMP per demo (Ceres), or the
// vanilla head's free trajectory, coupled to what the global policy did.
#include <algorithm>
#include <cmath>

#include "hndp/trainer/comm.h"
#include "hndp/trainer/dmp_fit.h"
#include "hndp/trainer/driver/hndp_driver.h"
#include "hndp/trainer/nn/parallel.h"

#include "driver/driver_steps.h"
#include "driver/state_json.h"

namespace hndp::trainer::driver {

namespace {

double Rms(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return a.empty() ? 0 : std::sqrt(s / double(a.size()));
}

}  // namespace

DmpSettings Settings(const TrainConfig& c, int dof, int points) {
  DmpSettings s;
  s.dof = dof;
  s.n_basis = c.n_basis;
  s.points = points;
  s.forcing = c.forcing == "scaled" ? ForcingMode::kScaled : ForcingMode::kUnscaled;
  return s;
}

void HndpTrainer::FitExperts(const std::vector<std::vector<double>>* couple) {
  TrainingState& s = inputs_.state;
  const TrainConfig& c = s.config;
  const int dof = inputs_.robot.dof;
  DmpFitOptions fo;
  fo.settings = Settings(c, dof, s.points);
  fo.loss = ParseRobustLoss(c.robust_loss);
  for (int j = 0; j < dof; ++j) {
    fo.bounds.q_min.push_back(inputs_.robot.limits[j].q_min);
    fo.bounds.q_max.push_back(inputs_.robot.limits[j].q_max);
  }
  const bool vanilla = c.head == nn::HeadType::kVanilla;
  // The fits are shared among the ranks (comm.h), each on all its threads.
  auto fit = [&](int i) {
    Expert e = s.experts[i];
    const bool coupled = couple && !(*couple)[i].empty() && e.a > 0;
    const double wgt = coupled ? e.a * c.beta : 0;
    if (vanilla) {
      // GPS-style local expert: a free trajectory, argmin |x - demo|^2 +
      // a*beta |x - global|^2 in closed form.
      e.rollout = e.demo;
      if (coupled)
        for (size_t k = 0; k < e.rollout.size(); ++k)
          e.rollout[k] = (e.demo[k] + wgt * (*couple)[i][k]) / (1 + wgt);
    } else {
      DmpFitOptions o = fo;
      if (coupled) o.couple = (*couple)[i], o.couple_weight = wgt;
      const DmpFitResult r = FitDmp(e.demo, e.y0, std::vector<double>(dof, 0.0), o);
      e.w = r.params.w;
      e.goal = r.params.goal;
      e.rollout = r.fitted;
    }
    e.rmse = Rms(e.rollout, e.demo);
    return ToBytes(ExpertToJson(e));
  };
  const auto fitted = ShareIndexed(TrainingComm(), int(s.experts.size()),
                                   c.threads > 0 ? c.threads : nn::DefaultThreadCount(), fit);
  for (size_t i = 0; i < fitted.size(); ++i) s.experts[i] = ExpertFromJson(FromBytes(fitted[i]));
}

}  // namespace hndp::trainer::driver

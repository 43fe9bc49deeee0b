#include "hndp/trainer/dmp_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>
#include <utility>

namespace hndp::trainer {
namespace {

// scale * (y_t - target) for one DoF, from row t of the position block:
//   y_t = (A_t . w) s + b_t g + c_t y0 + e_t dy0,  s = g - y0 (scaled) | 1.
class DmpPointCost final : public ceres::CostFunction {
 public:
  DmpPointCost(const DmpResponseMap<double>* map, int t, double target, double y0, double dy0,
               double scale)
      : map_(map), t_(t), target_(target), y0_(y0), dy0_(dy0), scale_(scale) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(map->settings().n_basis);
    mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int N = map_->settings().n_basis;
    const bool scaled = map_->settings().forcing == ForcingMode::kScaled;
    const double* row = map_->matrix() + static_cast<size_t>(t_) * map_->cols();
    const double* w = parameters[0];
    const double g = parameters[1][0];
    const double s = scaled ? g - y0_ : 1.0;
    double aw = 0;
    for (int i = 0; i < N; ++i) aw += row[i] * w[i];
    const double y = aw * s + row[N] * g + row[N + 1] * y0_ + row[N + 2] * dy0_;
    residuals[0] = scale_ * (y - target_);
    if (jacobians) {
      if (jacobians[0]) {
        for (int i = 0; i < N; ++i) jacobians[0][i] = scale_ * row[i] * s;
      }
      if (jacobians[1]) jacobians[1][0] = scale_ * (row[N] + (scaled ? aw : 0.0));
    }
    return true;
  }

 private:
  const DmpResponseMap<double>* map_;
  int t_;
  double target_, y0_, dy0_, scale_;
};

// sqrt(lambda) * w_i, i = 0..N-1.
class WeightPenaltyCost final : public ceres::CostFunction {
 public:
  WeightPenaltyCost(int n, double lambda) : n_(n), k_(std::sqrt(lambda)) {
    set_num_residuals(n);
    mutable_parameter_block_sizes()->push_back(n);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    for (int i = 0; i < n_; ++i) residuals[i] = k_ * parameters[0][i];
    if (jacobians && jacobians[0]) {
      std::fill(jacobians[0], jacobians[0] + n_ * n_, 0.0);
      for (int i = 0; i < n_; ++i) jacobians[0][i * n_ + i] = k_;
    }
    return true;
  }

 private:
  int n_;
  double k_;
};

std::unique_ptr<ceres::LossFunction> MakeLoss(const RobustLoss& l) {
  switch (l.kind) {
    case RobustLossKind::kHuber:
      return std::make_unique<ceres::HuberLoss>(l.scale);
    case RobustLossKind::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(l.scale);
    case RobustLossKind::kNone:
      break;
  }
  return nullptr;
}

// Starting point: the problem is linear in (u = w s, g); solve that least
// squares (no robust loss, no bounds; the penalty applied to u) with a
// rank-revealing QR (the response columns are close to collinear, normal
// equations lose too many digits), then recover w = u / s.
void InitialGuess(const DmpResponseMap<double>& map, const std::vector<double>& target,
                  const std::vector<double>& couple, double couple_weight, double penalty, int d,
                  double y0, double dy0, double g_min, double g_max, double* w, double* g) {
  const DmpSettings& s = map.settings();
  const int T = s.points, N = s.n_basis, D = s.dof, K = map.cols();
  const bool coupled = !couple.empty() && couple_weight > 0;
  const int fit_rows = T * (coupled ? 2 : 1);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(fit_rows + N, N + 1);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(fit_rows + N);
  for (int r = 0; r < fit_rows; ++r) {
    const int t = r % T;
    const double k = r < T ? 1.0 : std::sqrt(couple_weight);
    const double* row = map.matrix() + static_cast<size_t>(t) * K;
    for (int i = 0; i <= N; ++i) A(r, i) = k * row[i];
    const double want = r < T ? target[t * D + d] : couple[t * D + d];
    b(r) = k * (want - row[N + 1] * y0 - row[N + 2] * dy0);
  }
  for (int i = 0; i < N; ++i) A(fit_rows + i, i) = std::sqrt(penalty);
  Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  *g = std::clamp(x(N), g_min, g_max);
  if (*g != x(N)) {  // goal on a bound: best u for that goal
    const Eigen::VectorXd rhs = b - A.col(N) * *g;
    x.head(N) = A.leftCols(N).colPivHouseholderQr().solve(rhs);
  }
  const double scale = s.forcing == ForcingMode::kScaled ? *g - y0 : 1.0;
  for (int i = 0; i < N; ++i) w[i] = std::abs(scale) > 1e-9 ? x(i) / scale : 0.0;
}

}  // namespace

RobustLoss ParseRobustLoss(const std::string& text) {
  if (text.empty() || text == "none") return {};
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  RobustLoss l;
  if (kind == "huber") {
    l.kind = RobustLossKind::kHuber;
  } else if (kind == "cauchy") {
    l.kind = RobustLossKind::kCauchy;
  } else {
    throw std::invalid_argument("robust loss '" + text +
                                "': expected none, huber:<scale> or cauchy:<scale>");
  }
  const std::string num = colon == std::string::npos ? "" : text.substr(colon + 1);
  char* end = nullptr;
  l.scale = std::strtod(num.c_str(), &end);
  if (num.empty() || end != num.c_str() + num.size() || !std::isfinite(l.scale) || !(l.scale > 0)) {
    throw std::invalid_argument("robust loss '" + text +
                                "': scale must be a number > 0 in rad, e.g. " + kind + ":0.05");
  }
  return l;
}

ceres::CostFunction* NewDmpPointCost(const DmpResponseMap<double>* map, int t, double target,
                                     double y0, double dy0, double scale) {
  return new DmpPointCost(map, t, target, y0, dy0, scale);
}

DmpFitResult FitDmp(const std::vector<double>& target, const std::vector<double>& y0,
                    const std::vector<double>& dy0, const DmpFitOptions& o) {
  const DmpSettings& s = o.settings;
  if (const char* e = DmpSettingsError(s)) throw std::invalid_argument(e);
  const int T = s.points, D = s.dof, N = s.n_basis;
  const size_t TD = static_cast<size_t>(T) * D;
  if (target.size() != TD) throw std::invalid_argument("DMP fit: target must be points x dof");
  if (y0.size() != static_cast<size_t>(D) || dy0.size() != static_cast<size_t>(D)) {
    throw std::invalid_argument("DMP fit: y0 and dy0 must have dof entries");
  }
  if (!o.couple.empty() && o.couple.size() != TD) {
    throw std::invalid_argument("DMP fit: coupling trajectory must be points x dof");
  }
  if (!(o.couple_weight >= 0) || !(o.weight_penalty >= 0) || !std::isfinite(o.couple_weight) ||
      !std::isfinite(o.weight_penalty)) {
    throw std::invalid_argument(
        "DMP fit: couple_weight and weight_penalty must be finite and >= 0");
  }
  const bool bounded = !o.bounds.q_min.empty() || !o.bounds.q_max.empty();
  if (bounded) {
    if (o.bounds.q_min.size() != static_cast<size_t>(D) ||
        o.bounds.q_max.size() != static_cast<size_t>(D)) {
      throw std::invalid_argument("DMP fit: goal bounds must have dof entries");
    }
    for (int d = 0; d < D; ++d) {
      if (!(o.bounds.q_min[d] < o.bounds.q_max[d])) {
        throw std::invalid_argument("DMP fit: q_min must be < q_max for joint " +
                                    std::to_string(d));
      }
    }
  }

  const DmpResponseMap<double> map(s);
  DmpFitResult res;
  DmpParams& p = res.params;
  p.settings = s;
  p.y0 = y0;
  p.dy0 = dy0;
  p.w.assign(static_cast<size_t>(D) * N, 0.0);
  p.goal.assign(D, 0.0);

  // Each DoF is its own Ceres problem: the DoFs share no parameter, and in
  // one problem the step-size and termination tests are over all of them, so
  // one ill-conditioned joint (scaled forcing with g ~ y0) stalls the others.
  const bool coupled = !o.couple.empty() && o.couple_weight > 0;
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(o.loss);
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-10;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  // Ceres bounds the count to the cores itself, but says so in a glog line
  // around our output ("Logging before InitGoogleLogging()").
  so.num_threads = std::clamp(o.threads, 1, std::max(1, int(std::thread::hardware_concurrency())));
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  // The worst fit: one that did not converge, then the highest final cost.
  const auto badness = [](const ceres::Solver::Summary& sum) {
    return std::pair(sum.termination_type != ceres::CONVERGENCE, sum.final_cost);
  };
  ceres::Solver::Summary worst;
  res.converged = true;
  for (int d = 0; d < D; ++d) {
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    double* w = p.w.data() + static_cast<size_t>(d) * N;
    double* g = &p.goal[d];
    const double inf = std::numeric_limits<double>::infinity();
    InitialGuess(map, target, o.couple, coupled ? o.couple_weight : 0, o.weight_penalty, d, y0[d],
                 dy0[d], bounded ? o.bounds.q_min[d] : -inf, bounded ? o.bounds.q_max[d] : inf, w,
                 g);
    for (int t = 0; t < T; ++t) {
      problem.AddResidualBlock(new DmpPointCost(&map, t, target[t * D + d], y0[d], dy0[d], 1.0),
                               loss.get(), w, g);
      if (coupled) {
        problem.AddResidualBlock(new DmpPointCost(&map, t, o.couple[t * D + d], y0[d], dy0[d],
                                                  std::sqrt(o.couple_weight)),
                                 nullptr, w, g);
      }
    }
    if (o.weight_penalty > 0) {
      problem.AddResidualBlock(new WeightPenaltyCost(N, o.weight_penalty), nullptr, w);
    }
    if (bounded) {
      problem.SetParameterLowerBound(g, 0, o.bounds.q_min[d]);
      problem.SetParameterUpperBound(g, 0, o.bounds.q_max[d]);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    res.converged = res.converged && summary.termination_type == ceres::CONVERGENCE;
    res.full_report += "joint " + std::to_string(d) + ":\n" + summary.FullReport() + "\n";
    if (d == 0 || badness(summary) > badness(worst)) {
      worst = summary;
      res.worst_dof = d;
    }
  }
  res.brief_report = worst.BriefReport();

  res.target = target;
  res.fitted.assign(TD, 0.0);
  DmpResponseMap<double> rollout(s);
  rollout.Rollout(p.w.data(), p.goal.data(), p.y0.data(), p.dy0.data(), res.fitted.data(), nullptr,
                  nullptr);
  res.rmse.assign(D, 0.0);
  for (int d = 0; d < D; ++d) {
    double sse = 0;
    for (int t = 0; t < T; ++t) {
      const double e = res.fitted[t * D + d] - target[t * D + d];
      sse += e * e;
    }
    res.rmse[d] = std::sqrt(sse / T);
  }
  return res;
}

DmpFitResult FitDmpToDemo(const Demo& demo, const DmpFitOptions& options) {
  DmpFitOptions o = options;
  o.settings.dof = demo.dof();
  const int T = o.settings.points;
  if (T < 1) throw std::invalid_argument("DMP fit: points must be >= 1");
  const int D = demo.dof();
  std::vector<double> y0(demo.q.begin(), demo.q.begin() + D), dy0(D, 0.0);
  if (o.dy0_from_demo) {
    // Demo velocity at its first sample, converted to DMP time (T points span
    // tau in DMP time and the demo's duration in real time).
    const double dt = demo.t[1] - demo.t[0], k = demo.duration() / o.settings.tau;
    for (int d = 0; d < D; ++d) dy0[d] = (demo.at(1, d) - demo.at(0, d)) / dt * k;
  }
  return FitDmp(ResampleDemo(demo, T), y0, dy0, o);
}

}  // namespace hndp::trainer

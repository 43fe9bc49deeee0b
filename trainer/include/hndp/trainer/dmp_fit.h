// Local DMP fits with Ceres (docs/DMP.md "Fitting", paper Eq. 5): per DoF, find the
// forcing weights w and goal g whose rolled-out trajectory (not the forcing
// term) matches a demonstration resampled to T points:
//
//   min  sum_t rho( (y_t - demo_t)^2 )                       demo residuals, robust loss rho
//      + couple_weight * sum_t (y_t - global_t)^2            coupling to the global policy
//      + weight_penalty * sum_i w_i^2                        keeps unused bases at 0
//   s.t. q_min <= g <= q_max                                 goal inside the joint limits
//
// y0 is the demo's first sample; dy0 is 0 (start at rest) unless
// dy0_from_demo. Residuals and their analytic Jacobians come from the
// DmpResponseMap (exact for the Euler rollout).
#pragma once

#include <string>
#include <vector>

#include "hndp/dmp.h"
#include "hndp/trainer/demo_csv.h"
#include "hndp/trainer/dmp_params_json.h"

namespace ceres {
class CostFunction;
}

namespace hndp::trainer {

enum class RobustLossKind { kNone, kHuber, kCauchy };

struct RobustLoss {
  RobustLossKind kind = RobustLossKind::kNone;
  double scale = 0;  // [rad] residual where the loss stops being quadratic
};

// "none" | "huber:0.05" | "cauchy:0.02"; throws std::invalid_argument with a
// one-line message on anything else.
RobustLoss ParseRobustLoss(const std::string& text);

// Goal bounds, [dof] each. Empty vectors = unbounded.
struct GoalBounds {
  std::vector<double> q_min, q_max;
};

// Limits JSON: {"q_min": [dof numbers], "q_max": [dof numbers]} in rad (other
// fields ignored). Throws FileFormatError naming file and field.
GoalBounds ReadGoalBoundsJson(const std::string& path, int dof);

struct DmpFitOptions {
  DmpSettings settings;  // dof is taken from the demo; points = T of the fit
  RobustLoss loss;
  // Coupling target [T][dof] (e.g. the global policy's rollout); empty = none.
  std::vector<double> couple;
  double couple_weight = 0;       // a_i * beta (paper: beta = 0.1, a_i in {0, 1})
  double weight_penalty = 1e-14;  // lambda on sum w^2: only lifts null directions
  GoalBounds bounds;
  bool dy0_from_demo = false;  // else dy0 = 0
  int max_iterations = 500;
  int threads = 1;
};

struct DmpFitResult {
  DmpParams params;
  std::vector<double> target;  // [T][dof] resampled demo
  std::vector<double> fitted;  // [T][dof] rollout of params
  std::vector<double> rmse;    // [dof] rad, fitted vs target
  // Each DoF is fitted as its own Ceres problem (docs/DMP.md).
  bool converged = false;    // every DoF's fit converged
  int worst_dof = 0;         // a DoF that did not converge, else the highest final cost
  std::string brief_report;  // worst_dof's ceres::Solver::Summary::BriefReport
  std::string full_report;   // every DoF's FullReport, "joint d:" (0-based) before each
};

// Fits to `target` [T][dof] with the given start state. Throws
// std::invalid_argument on inconsistent sizes or settings.
DmpFitResult FitDmp(const std::vector<double>& target, const std::vector<double>& y0,
                    const std::vector<double>& dy0, const DmpFitOptions& options);

// Resamples the demo to options.settings.points, takes y0 (and dy0) from it, fits.
DmpFitResult FitDmpToDemo(const Demo& demo, const DmpFitOptions& options);

// The analytic-Jacobian residual the fit uses, exposed for tests:
// scale * (y_t(w, g) - target) for one DoF at point t (0-based), parameter
// blocks w [n_basis] and g [1]. `map` must outlive the cost function.
ceres::CostFunction* NewDmpPointCost(const DmpResponseMap<double>* map, int t, double target,
                                     double y0, double dy0, double scale);

}  // namespace hndp::trainer

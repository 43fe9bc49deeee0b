// hndp dmp rollout | fit | example-demo — the DMP layer from the command line.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.h"
#include "hndp/dmp.h"
#include "hndp/trainer/atomic_file.h"
#include "hndp/trainer/demo_csv.h"
#include "hndp/trainer/dmp_fit.h"
#include "hndp/trainer/dmp_params_json.h"
#include "hndp/trainer/example_demo.h"
#include "hndp/trainer/input_range.h"
#include "hndp/trainer/plot.h"

namespace hndp::cli {
namespace {

using namespace hndp::trainer;

// Runs `fn`, turning the fit's refusal of a flag value (a robust loss, a
// negative weight) into a one-line user error.
template <typename Fn>
auto FlagGuard(Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const std::invalid_argument& e) {
    throw UserError(e.what());
  }
}

std::string RolloutCsv(const DmpSettings& s, const std::vector<double>& y,
                       const std::vector<double>& dy, const std::vector<double>& ddy) {
  const int D = s.dof;
  std::string out = "k";
  for (const char* p : {"y_", "dy_", "ddy_"})
    for (int d = 0; d < D; ++d) out += "," + std::string(p) + std::to_string(d);
  out += "\n";
  char buf[40];
  for (int j = 0; j < s.points; ++j) {
    out += std::to_string(j + 1);
    for (const std::vector<double>* v : {&y, &dy, &ddy})
      for (int d = 0; d < D; ++d) {
        std::snprintf(buf, sizeof buf, ",%.10g", (*v)[static_cast<size_t>(j) * D + d]);
        out += buf;
      }
    out += "\n";
  }
  return out;
}

struct RolloutArgs {
  std::string params, out;
};

void RunRollout(const RolloutArgs& a) {
  const DmpParams p = ReadDmpParamsJson(a.params);
  CheckOutputPath(a.out, "--out");
  const DmpSettings& s = p.settings;
  const size_t n = static_cast<size_t>(s.points) * s.dof;
  std::vector<double> y(n), dy(n), ddy(n);
  DmpResponseMap<double> map(s);
  map.Rollout(p.w.data(), p.goal.data(), p.y0.data(), p.dy0.data(), y.data(), dy.data(),
              ddy.data());
  WriteFileAtomically(a.out, RolloutCsv(s, y, dy, ddy));
  std::printf("rollout: %d points x %d DoF (%d sub-steps, %s forcing) -> %s\n", s.points, s.dof,
              DmpSubsteps(s), ForcingModeName(s.forcing), a.out.c_str());
}

struct FitArgs {
  std::string demo, forcing = "scaled", robust = "none", couple, limits, out, plot;
  int basis = 10, points = 350, substeps_per_point = 1, threads = 1, max_iterations = 500;
  double couple_weight = 0.1, a_z = 25, a_x = 1, weight_penalty = 1e-14;
  bool report = false, dy0_from_demo = false;
};

Figure FitFigure(const Demo& demo, const DmpFitResult& r, const std::vector<double>& couple) {
  const DmpSettings& s = r.params.settings;
  const int D = s.dof, T = s.points;
  Figure fig;
  fig.title = "DMP fit: " + demo.source + "  (N=" + std::to_string(s.n_basis) +
              ", T=" + std::to_string(T) + ", " + ForcingModeName(s.forcing) + ")";
  fig.columns = D <= 4 ? 2 : 3;
  fig.panel_width = 440;
  fig.panel_height = 290;
  std::vector<double> tf(T + 1);
  for (int j = 0; j <= T; ++j) tf[j] = demo.t.front() + demo.duration() * j / T;
  for (int d = 0; d < D; ++d) {
    Panel& p = fig.panels.emplace_back();
    char title[96];
    std::snprintf(title, sizeof title, "%s  (rmse %.2g rad)", demo.joints[d].c_str(), r.rmse[d]);
    p.title = title;
    p.x_label = "t [s]";
    p.y_label = "q [rad]";
    Series demo_s{"demo", demo.t, {}, kPlotGray, 4};
    for (int i = 0; i < demo.rows(); ++i) demo_s.y.push_back(demo.at(i, d));
    Series fit_s{"DMP fit", tf, {r.params.y0[d]}, kPlotBlue, 2};
    for (int j = 0; j < T; ++j) fit_s.y.push_back(r.fitted[static_cast<size_t>(j) * D + d]);
    p.series.push_back(std::move(demo_s));
    if (!couple.empty()) {
      Series c{"global (coupling)", tf, {r.params.y0[d]}, kPlotOrange, 2, true};
      for (int j = 0; j < T; ++j) c.y.push_back(couple[static_cast<size_t>(j) * D + d]);
      p.series.push_back(std::move(c));
    }
    p.series.push_back(std::move(fit_s));
    Series goal{"goal", {tf.back()}, {r.params.goal[d]}, kPlotRed, 2, false, true};
    p.series.push_back(std::move(goal));
  }
  return fig;
}

void RunFit(const FitArgs& a) {
  // Read and validate every input before computing or writing anything.
  const Demo demo = ReadDemoCsv(a.demo);
  DmpFitOptions o;
  o.settings.dof = demo.dof();
  o.settings.n_basis = a.basis;
  o.settings.points = a.points;
  o.settings.substeps_per_point = a.substeps_per_point;
  o.settings.a_z = a.a_z;
  o.settings.a_x = a.a_x;
  o.settings.forcing = a.forcing == "unscaled" ? ForcingMode::kUnscaled : ForcingMode::kScaled;
  if (const char* e = DmpSettingsError(o.settings)) throw UserError(e);
  o.loss = FlagGuard([&] { return ParseRobustLoss(a.robust); });
  o.weight_penalty = a.weight_penalty;
  o.dy0_from_demo = a.dy0_from_demo;
  o.threads = a.threads;
  o.max_iterations = a.max_iterations;
  if (const std::string bad = OutOfRange(a.max_iterations, 1, 100000); !bad.empty())
    throw UserError("--max-iterations: " + bad);
  if (const std::string bad = OutOfRange(a.threads, 1, 256); !bad.empty())
    throw UserError("--threads: " + bad);
  // Output paths first: a missing folder fails before the fit, not after it.
  CheckOutputPath(a.out, "--out");
  if (!a.plot.empty()) CheckOutputPath(a.plot, "--plot");
  if (!a.couple.empty()) {
    const Demo g = ReadDemoCsv(a.couple);
    if (g.dof() != demo.dof()) {
      throw UserError(a.couple + ": " + std::to_string(g.dof()) + " joint columns, but the demo " +
                      a.demo + " has " + std::to_string(demo.dof()));
    }
    o.couple = ResampleDemo(g, a.points);
    o.couple_weight = a.couple_weight;
  }
  if (!a.limits.empty()) o.bounds = ReadGoalBoundsJson(a.limits, demo.dof());

  const DmpFitResult r = FlagGuard([&] { return FitDmpToDemo(demo, o); });

  if (!a.plot.empty()) SaveFigurePng(FitFigure(demo, r, o.couple), a.plot);
  WriteDmpParamsJson(a.out, r.params);

  const DmpSettings& s = r.params.settings;
  std::printf("fit: %s: %d rows over %.3f s -> T=%d points, N=%d, %s forcing, loss %s%s\n",
              a.demo.c_str(), demo.rows(), demo.duration(), s.points, s.n_basis,
              ForcingModeName(s.forcing), a.robust.c_str(),
              o.couple.empty() ? "" : (", coupled to " + a.couple).c_str());
  std::printf("%-10s %12s %12s %12s\n", "joint", "rmse [rad]", "y0 [rad]", "goal [rad]");
  double worst = 0;
  for (int d = 0; d < s.dof; ++d) {
    std::printf("%-10s %12.3e %12.6f %12.6f\n", demo.joints[d].c_str(), r.rmse[d], r.params.y0[d],
                r.params.goal[d]);
    worst = std::max(worst, r.rmse[d]);
  }
  std::printf("worst rmse %.3e rad; ceres, worst of %d fits (%s): %s\n", worst, s.dof,
              demo.joints[r.worst_dof].c_str(), r.brief_report.c_str());
  if (a.report) std::printf("%s\n", r.full_report.c_str());
  if (!r.converged) {
    std::fprintf(stderr, "hndp: warning: Ceres did not report convergence (see --report)\n");
  }
  std::printf("wrote %s%s%s\n", a.out.c_str(), a.plot.empty() ? "" : " and ", a.plot.c_str());
}

void RunExample(const ExampleDemoOptions& a, const std::string& out) {
  if (const std::string bad = ExampleDemoOptionsError(a); !bad.empty())
    throw UserError("example-demo: " + bad);
  CheckOutputPath(out, "--out");
  const Demo demo = ExampleDemo(a);
  WriteDemoCsv(out, demo.joints, demo.t, demo.q);
  std::printf("example demo: %d rows, 7 joints, %.0f Hz, %.2f s, %d spikes -> %s\n", demo.rows(),
              a.rate, a.duration, a.spikes, out.c_str());
}

const Registrar reg("dmp", [](CLI::App& app) {
  CLI::App* dmp = app.add_subcommand(
      "dmp", "Dynamic movement primitives: roll out parameters, fit demos (docs/DMP.md)");
  dmp->require_subcommand(1);

  auto ra = std::make_shared<RolloutArgs>();
  CLI::App* roll = dmp->add_subcommand(
      "rollout", "Roll out a DMP parameter file to positions, velocities and accelerations");
  roll->add_option("--params", ra->params, "DMP parameter JSON (docs/DMP.md)")->required();
  roll->add_option("--out", ra->out, "output CSV: k,y_0..,dy_0..,ddy_0.. for k = 1..T")->required();
  roll->callback([ra] { RunRollout(*ra); });

  auto fa = std::make_shared<FitArgs>();
  CLI::App* fit = dmp->add_subcommand("fit", "Fit DMP weights and goals to a demo with Ceres");
  fit->add_option("--demo", fa->demo, "demo CSV with header t,j1..jD")->required();
  fit->add_option("--basis", fa->basis, "basis functions per joint (N >= 2)")
      ->capture_default_str();
  fit->add_option("--forcing", fa->forcing, "scaled (x (g - y0), paper Eq. 2) or unscaled")
      ->check(CLI::IsMember({"scaled", "unscaled"}))
      ->capture_default_str();
  fit->add_option("--robust", fa->robust, "none | huber:<rad> | cauchy:<rad> on demo residuals")
      ->capture_default_str();
  fit->add_option("--couple", fa->couple,
                  "global trajectory CSV to couple to (demo format or `dmp rollout` output)");
  fit->add_option("--couple-weight", fa->couple_weight, "coupling weight a_i * beta (Eq. 5)")
      ->capture_default_str();
  fit->add_option("--limits", fa->limits, "joint limits JSON {\"q_min\": [...], \"q_max\": [...]}");
  fit->add_option("--points", fa->points, "T: output points the demo is resampled to")
      ->capture_default_str();
  fit->add_option("--substeps-per-point", fa->substeps_per_point, "l: Euler sub-steps per point")
      ->capture_default_str();
  fit->add_option("--a-z", fa->a_z, "spring constant a_z (b_z = a_z / 4)")->capture_default_str();
  fit->add_option("--a-x", fa->a_x, "phase decay a_x")->capture_default_str();
  fit->add_option("--weight-penalty", fa->weight_penalty, "lambda on sum w^2")
      ->capture_default_str();
  fit->add_flag("--dy0-from-demo", fa->dy0_from_demo,
                "initial velocity from the demo's first two samples (default 0: start at rest)");
  fit->add_option("--max-iterations", fa->max_iterations, "Ceres iterations")
      ->capture_default_str();
  fit->add_option("--threads", fa->threads, "Ceres threads")->capture_default_str();
  fit->add_option("--out", fa->out, "output DMP parameter JSON")->required();
  fit->add_option("--plot", fa->plot, "PNG: demo vs fit, one panel per joint");
  fit->add_flag("--report", fa->report, "print Ceres' full report");
  fit->callback([fa, fit] {
    if (fit->count("--couple-weight") && fa->couple.empty()) {
      throw UserError("--couple-weight needs --couple G.csv");
    }
    RunFit(*fa);
  });

  auto ea = std::make_shared<ExampleDemoOptions>();
  auto eout = std::make_shared<std::string>();
  CLI::App* ex = dmp->add_subcommand(
      "example-demo", "Write a synthetic 7-DoF Panda demo CSV (for trying `dmp fit`)");
  ex->add_option("--out", *eout, "output demo CSV")->required();
  ex->add_option("--rate", ea->rate, "samples per second")->capture_default_str();
  ex->add_option("--duration", ea->duration, "seconds")->capture_default_str();
  ex->add_option("--spikes", ea->spikes, "isolated 0.3 rad glitches to add")->capture_default_str();
  ex->add_option("--seed", ea->seed, "spike positions")->capture_default_str();
  ex->callback([ea, eout] { RunExample(*ea, *eout); });
});

}  // namespace
}  // namespace hndp::cli

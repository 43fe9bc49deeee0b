#include "hndp/trainer/driver/table1.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "hndp/trainer/atomic_file.h"
#include "hndp/trainer/driver/hndp_driver.h"
#include "hndp/trainer/plot.h"
#include "hndp/trainer/task.h"

namespace hndp::trainer::driver {

std::vector<Table1Method> Table1Methods() {
  const std::string a = "No local-to-global structure",
                    b = "No local-to-global structure with 5x Demos",
                    c = "Local-to-global but no iterative refinement",
                    d = "Both local-to-global and iterative refinement";
  return {{a, "NDP", "ndp", false, 1, false},    {a, "Vanilla NN", "vanilla", false, 1, false},
          {b, "NDP", "ndp", false, 5, false},    {b, "Vanilla NN", "vanilla", false, 5, false},
          {c, "GPS", "vanilla", true, 5, false}, {c, "H-NDP (ours)", "ndp", true, 5, false},
          {d, "GPS", "vanilla", true, 1, true},  {"", "H-NDP (ours)", "ndp", true, 1, true}};
}

TrainConfig MethodConfig(const Table1Method& m, const TrainConfig& base) {
  TrainConfig c = base;
  c.head = m.head;
  c.local_to_global = m.local_to_global;
  c.demos_per_region = m.demos;
  if (!m.iterative) {  // same observations and epochs, all in one round
    c.obs_per_region = base.obs_per_region * base.rounds;
    c.epochs = base.epochs * base.rounds;
    c.rounds = 1;
  }
  return c;
}

namespace {

std::string TaskTitle(const std::string& t) {
  return t == "write" ? "Writing" : t == "scoop" ? "Scooping" : t == "pour" ? "Pouring" : t;
}

void Fig4(const Task& task, const HndpTrainer& tr, const std::vector<uint8_t>& bytes,
          const std::string& path) {
  const TrainingState& s = tr.state();
  const Expert& e = s.experts.front();
  const Scene scene = task.NominalScene(Split::kTrain, e.region);
  RuntimePolicy policy(bytes);
  const JointTrajectory g = policy.Run(task.RenderObservation(scene), scene.start_q.data());
  Figure fig;
  fig.title = task.Name() + " " + s.region_names[e.region] + ": demo vs local vs global";
  fig.columns = 4;
  fig.panel_width = 360;
  fig.panel_height = 240;
  const int dof = g.dof;
  for (int j = 0; j < dof; ++j) {
    Panel& p = fig.panels.emplace_back();
    p.title = "j" + std::to_string(j + 1);
    p.x_label = "t [s]";
    p.y_label = "q [rad]";
    Series sd{"demo", {}, {}, kPlotGray}, sl{"local", {}, {}, kPlotBlue},
        sg{"global", {}, {}, kPlotOrange};
    sd.dashed = true;
    for (int k = 0; k < s.points; ++k) {
      const double t = (k + 1) * kControlPeriod;
      sd.x.push_back(t), sl.x.push_back(t), sg.x.push_back(t);
      sd.y.push_back(e.demo[size_t(k) * dof + j]);
      sl.y.push_back(e.rollout[size_t(k) * dof + j]);
      sg.y.push_back(g.q[size_t(k) * dof + j]);
    }
    p.series = {sd, sl, sg};
  }
  SaveFigurePng(fig, path);
}

}  // namespace

Table1Result RunTable1(const Table1Options& o) {
  Table1Result res;
  res.methods = Table1Methods();
  res.tasks = o.tasks;
  const TrainConfig base = BudgetPreset(o.budget);
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
  for (size_t mi = 0; mi < res.methods.size(); ++mi) {
    for (const std::string& tn : o.tasks) {
      const Table1Method& m = res.methods[mi];
      const auto t0 = std::chrono::steady_clock::now();
      std::unique_ptr<Task> task = MakeTask(tn);
      const TrainConfig cfg = MethodConfig(m, base);
      TrainingInputs in = InputsFromTask(*task, cfg, o.seed);
      SimImageSource images(*task);
      HndpTrainer tr(std::move(in), &images);
      SimExecutor sim(*task);
      Table1Cell cell;
      cell.task = tn;
      cell.method = m.name;
      RunOptions ro;
      ro.progress = o.progress;
      const uint64_t eval_seed = kHeldOutSeed;
      if (m.iterative)
        ro.on_model = [&](int, const std::vector<uint8_t>& bytes) {
          const EvalResult e = EvaluateModel(*task, bytes, Split::kTest, o.trials, eval_seed);
          cell.test_success.push_back(e.rate());
        };
      tr.Run([&](int) -> RoundExecutor* { return &sim; }, ro);
      for (const RoundSummary& h : tr.state().history)
        cell.train_success.push_back(h.judged ? double(h.successes) / h.judged : 0.0);
      const std::vector<uint8_t> bytes = tr.ModelBytes();
      cell.test = EvaluateModel(*task, bytes, Split::kTest, o.trials, eval_seed);
      cell.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!o.out_dir.empty() && m.iterative && m.head == "ndp")
        Fig4(*task, tr, bytes, o.out_dir + "/fig4_" + tn + "_joints.png");
      if (o.log) {
        char b[200];
        std::snprintf(b, sizeof b, "%-13s %s %s %-6s test %d/%d  RMS jerk %.1f rad/s^3  %.0f s",
                      m.name.c_str(), m.demos == 1 ? "1x" : "5x", m.iterative ? "K" : "1",
                      tn.c_str(), cell.test.successes, cell.test.trials, cell.test.rms_jerk,
                      cell.seconds);
        o.log(b);
      }
      res.cells.push_back(std::move(cell));
    }
  }
  // Put cells in methods x tasks order (they were produced in that order).
  if (!o.out_dir.empty()) {
    Figure fig;
    fig.title = "success vs round (1x demos)";  // fits a one-task figure
    fig.columns = int(std::min<size_t>(3, o.tasks.size()));
    for (size_t ti = 0; ti < o.tasks.size(); ++ti) {
      Panel& p = fig.panels.emplace_back();
      p.title = TaskTitle(o.tasks[ti]);
      p.x_label = "round";
      p.y_label = "success rate";
      int color = 0;
      for (size_t mi = 0; mi < res.methods.size(); ++mi) {
        if (!res.methods[mi].iterative) continue;
        const Table1Cell* c = res.Cell(int(mi), int(ti));
        Series tr{res.methods[mi].name + " train", {}, {}, PlotCycleColor(color)};
        Series te{res.methods[mi].name + " test", {}, {}, PlotCycleColor(color)};
        te.dashed = true;
        for (size_t r = 0; r < c->train_success.size(); ++r)
          tr.x.push_back(double(r + 1)), tr.y.push_back(c->train_success[r]);
        for (size_t r = 0; r < c->test_success.size(); ++r)
          te.x.push_back(double(r + 1)), te.y.push_back(c->test_success[r]);
        p.series.push_back(tr);
        p.series.push_back(te);
        ++color;
      }
    }
    SaveFigurePng(fig, o.out_dir + "/fig6_success_vs_round.png");
    nlohmann::json j = nlohmann::json::array();
    for (size_t mi = 0; mi < res.methods.size(); ++mi)
      for (size_t ti = 0; ti < o.tasks.size(); ++ti) {
        const Table1Cell* c = res.Cell(int(mi), int(ti));
        double lo, hi;
        WilsonInterval(c->test.successes, c->test.trials, &lo, &hi);
        j.push_back({{"method", res.methods[mi].name},
                     {"demos", res.methods[mi].demos},
                     {"iterative", res.methods[mi].iterative},
                     {"task", c->task},
                     {"successes", c->test.successes},
                     {"trials", c->test.trials},
                     {"ci95", {lo, hi}},
                     {"rms_jerk", c->test.rms_jerk},
                     {"train_success_per_round", c->train_success},
                     {"test_success_per_round", c->test_success},
                     {"seconds", c->seconds}});
      }
    WriteFileAtomically(o.out_dir + "/table1.json", j.dump(1) + "\n");
    WriteFileAtomically(o.out_dir + "/table1.md", FormatTable1(res, o.trials));
  }
  return res;
}

std::string FormatTable1(const Table1Result& r, int trials) {
  std::string out;
  char b[256];
  auto header = [&](const std::string& what) {
    out += "| " + what + " | #Demos | #Iter |";
    for (const auto& t : r.tasks) out += " " + TaskTitle(t) + " |";
    out += "\n|---|---|---|";
    for (size_t i = 0; i < r.tasks.size(); ++i) out += "---|";
    out += "\n";
  };
  for (int pass = 0; pass < 2; ++pass) {
    std::snprintf(b, sizeof b, "%s", pass == 0 ? "Test success (95% CI)" : "RMS jerk [rad/s^3]");
    header(b);
    std::string group;
    for (size_t mi = 0; mi < r.methods.size(); ++mi) {
      const Table1Method& m = r.methods[mi];
      if (!m.group.empty() && m.group != group) {
        group = m.group;
        out += "| *" + group + ":* | | |";
        for (size_t i = 0; i < r.tasks.size(); ++i) out += " |";
        out += "\n";
      }
      const bool ours = m.iterative && m.head == "ndp";
      out += std::string("| ") + (ours ? "**" + m.name + "**" : m.name) + " | " +
             (m.demos == 1 ? "1x" : "5x") + " | " + (m.iterative ? "K" : "1") + " |";
      for (size_t ti = 0; ti < r.tasks.size(); ++ti) {
        const Table1Cell* c = r.Cell(int(mi), int(ti));
        if (pass == 0) {
          double lo, hi;
          WilsonInterval(c->test.successes, c->test.trials, &lo, &hi);
          std::snprintf(b, sizeof b, " %.2f [%.2f, %.2f] |", c->test.rate(), lo, hi);
        } else {
          std::snprintf(b, sizeof b, " %.1f |", c->test.rms_jerk);
        }
        out += b;
      }
      out += "\n";
    }
    out += "\n";
  }
  std::snprintf(b, sizeof b, "%d held-out trials per cell; K = rounds of the budget.\n", trials);
  out += b;
  return out;
}

}  // namespace hndp::trainer::driver

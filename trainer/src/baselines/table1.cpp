#include "hndp/trainer/driver/table1.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>

#include "hndp/trainer/atomic_file.h"
#include "hndp/trainer/comm.h"
#include "hndp/trainer/driver/hndp_driver.h"
#include "hndp/trainer/plot.h"
#include "hndp/trainer/source_fingerprint.h"
#include "hndp/trainer/task.h"
#include "hndp/trainer/utc_time.h"
#include "hndp/version.h"

namespace hndp::trainer::driver {

std::vector<Table1Method> Table1Methods() {
  const std::string a = "No local-to-global structure",
                    b = "No local-to-global structure with 5x Demos",
                    c = "Local-to-global but no iterative refinement",
                    d = "Both local-to-global and iterative refinement";
  return {{"ndp-1x", a, "NDP", nn::HeadType::kNdp, false, 1, false},
          {"vanilla-1x", a, "Vanilla NN", nn::HeadType::kVanilla, false, 1, false},
          {"ndp-5x", b, "NDP", nn::HeadType::kNdp, false, 5, false},
          {"vanilla-5x", b, "Vanilla NN", nn::HeadType::kVanilla, false, 5, false},
          {"gps-5x", c, "GPS", nn::HeadType::kVanilla, true, 5, false},
          {"hndp-5x", c, "H-NDP (ours)", nn::HeadType::kNdp, true, 5, false},
          {"gps-1x-k", d, "GPS", nn::HeadType::kVanilla, true, 1, true},
          {"hndp-1x-k", "", "H-NDP (ours)", nn::HeadType::kNdp, true, 1, true}};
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

namespace fs = std::filesystem;

std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Table1Error(path + ": cannot open");
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
}

// What makes a kept cell the same experiment as the one asked for (the
// budget is the config's "budget" field).
nlohmann::json CellSignature(const Table1Options& o, const TrainConfig& cfg, const TaskKind& task) {
  return {{"seed", o.seed},
          {"trials", o.trials},
          {"trainer", HNDP_VERSION_STRING},
          {"config", TrainConfigForTaskJson(cfg, task)}};
}

// First field where `kept` and `want` differ, as "trials 3, this run 4"
// ("" if none).
std::string FirstDifference(const nlohmann::json& kept, const nlohmann::json& want,
                            const std::string& prefix = "") {
  for (auto it = want.begin(); it != want.end(); ++it) {
    const std::string name = prefix + it.key();
    const nlohmann::json k = kept.contains(it.key()) ? kept.at(it.key()) : nlohmann::json();
    if (it->is_object() && k.is_object()) {
      const std::string d = FirstDifference(k, *it, name + ".");
      if (!d.empty()) return d;
    } else if (k != *it) {
      return name + " " + (k.is_null() ? "missing" : k.dump()) + ", this run " + it->dump();
    }
  }
  return "";
}

nlohmann::json CellToJson(const Table1Cell& c, const nlohmann::json& signature) {
  return {{"signature", signature},
          {"task", c.task},
          {"method", c.method},
          {"successes", c.validation.successes},
          {"trials", c.validation.trials},
          {"rms_jerk", c.validation.rms_jerk},
          {"train_success_per_round", c.train_success},
          {"test_success_per_round", c.test_success},
          {"seconds", c.seconds},
          {"finished_utc", c.finished_utc},
          {"trainer_source", c.trainer_source}};
}

// A cell's trainer source as the log and the table name it (cells from
// before the field have none).
std::string SourceName(const std::string& source) {
  return source.empty() ? "not recorded" : source;
}

// " (finished <UTC>)", and when another code trained it "; trainer source X,
// this build Y": the signature matched, so it is reused, but the reader of
// the table should know.
std::string KeptNote(const Table1Cell& c) {
  std::vector<std::string> parts;
  if (!c.finished_utc.empty()) parts.push_back("finished " + c.finished_utc);
  const std::string here = TrainerSourceFingerprint();
  if (c.trainer_source != here)
    parts.push_back("trainer source " + SourceName(c.trainer_source) + ", this build " + here);
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? " (" : "; ") + p;
  return out.empty() ? out : out + ")";
}

// The kept cell at `path`, or a cell with done = false if there is none.
Table1Cell LoadCell(const std::string& path, const nlohmann::json& signature) {
  Table1Cell c;
  if (!fs::exists(path)) return c;
  nlohmann::json j;
  try {
    std::ifstream f(path);
    j = nlohmann::json::parse(f);
    const std::string diff = FirstDifference(j.at("signature"), signature);
    if (!diff.empty())
      throw Table1Error(path + ": kept cell is another experiment (" + diff +
                        "); use another --out, or delete the file to train this cell again");
    c.validation.successes = j.at("successes").get<int>();
    c.validation.trials = j.at("trials").get<int>();
    c.validation.rms_jerk = j.at("rms_jerk").get<double>();
    c.train_success = j.at("train_success_per_round").get<std::vector<double>>();
    c.test_success = j.at("test_success_per_round").get<std::vector<double>>();
    c.seconds = j.at("seconds").get<double>();
    c.finished_utc = j.value("finished_utc", "");
    c.trainer_source = j.value("trainer_source", "");
  } catch (const nlohmann::json::exception& e) {
    throw Table1Error(path + ": " + e.what());
  }
  c.done = c.reused = true;
  return c;
}

// Table1Cell::test and rates_off of a model: one run on the test scenes,
// judged with the rate-limit check on and off.
void MeasureTest(Task& task, const std::vector<uint8_t>& model, const Table1Options& o,
                 Table1Cell* cell) {
  cell->test = EvaluateSceneSeeds(task, model, Split::kTest, o.test_seeds);
  task.SetRateLimitCheck(false);
  cell->rates_off = JudgeTrials(task, cell->test.details);
  task.SetRateLimitCheck(true);
  cell->test.details.clear();  // a table keeps the counts only
  cell->rates_off.details.clear();
}

// Trains one method on one task (continuing from `work`/train.ckpt if it is
// there), evaluates it and keeps its model in `stem`.hndp. done = false when
// max_epochs stopped it.
Table1Cell TrainCell(const Table1Method& m, const std::string& tn, const TrainConfig& base,
                     const Table1Options& o, const std::string& stem,
                     const std::string& fig4_path) {
  Table1Cell cell;
  cell.task = tn, cell.method = m.name;  // its json names them
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<Task> task = MakeTask(tn);
  TrainingInputs in = InputsFromTask(*task, MethodConfig(m, base), o.seed);
  SimImageSource images(*task);
  const std::string work = stem.empty() ? "" : stem + ".work";
  const std::string ckpt = work.empty() ? "" : work + "/train.ckpt";
  // Wall time of earlier, interrupted calls up to their last checkpoint.
  double seconds_before = 0;
  std::unique_ptr<HndpTrainer> tr;
  if (!ckpt.empty() && fs::exists(ckpt)) {
    tr = HndpTrainer::Resume(ckpt, std::move(in), &images);
    std::ifstream(work + "/seconds") >> seconds_before;
    if (o.log)
      o.log("continuing " + m.key + " " + tn + " from " + ckpt + " (round " +
            std::to_string(tr->state().round + 1) + ", " + PhaseName(tr->state().phase) +
            " epoch " + std::to_string(tr->state().epoch) + ")");
  } else {
    if (!work.empty()) fs::create_directories(work);
    tr = std::make_unique<HndpTrainer>(std::move(in), &images);
  }
  auto elapsed = [&] {
    return seconds_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  SimExecutor sim(*task);
  RunOptions ro;
  ro.progress = o.progress;
  // The per-round summary (local RMSE, train success, losses), prefixed with
  // the cell: a paper-budget cell runs for an hour.
  if (o.log) ro.log = [&](const std::string& line) { o.log(m.key + " " + tn + " " + line); };
  ro.checkpoint_path = ckpt;
  ro.max_epochs = o.max_epochs;
  // One task's cells pretrain the same trunk: the first leaves it here.
  if (!o.out_dir.empty()) ro.pretrained_dir = o.out_dir + "/pretrained";
  const auto save_seconds = [&] {
    if (!work.empty()) WriteFileAtomically(work + "/seconds", std::to_string(elapsed()) + "\n");
  };
  ro.on_checkpoint = save_seconds;
  // Every round's model (Fig. 6's test curve): on disk when the cell may be
  // continued by a later call, else in memory.
  std::vector<std::vector<uint8_t>> models;
  ro.on_model = [&](int round, const std::vector<uint8_t>& bytes) {
    if (work.empty()) {
      models.push_back(bytes);
      return;
    }
    WriteFileAtomically(work + "/model-" + std::to_string(round) + ".hndp",
                        std::string(bytes.begin(), bytes.end()));
    save_seconds();
  };
  if (!tr->Run([&](int) -> RoundExecutor* { return &sim; }, ro)) return cell;
  for (const RoundSummary& h : tr->state().history)
    cell.train_success.push_back(h.judged ? double(h.successes) / h.judged : 0.0);
  if (!work.empty())
    for (size_t r = 0; r < tr->state().history.size(); ++r)
      models.push_back(ReadBytes(work + "/model-" + std::to_string(r) + ".hndp"));
  if (m.iterative)
    for (const auto& bytes : models)
      cell.test_success.push_back(
          EvaluateModel(*task, bytes, Split::kTest, o.trials, kHeldOutSeed).rate());
  const std::vector<uint8_t> bytes = tr->ModelBytes();
  cell.validation = EvaluateModel(*task, bytes, Split::kTest, o.trials, kHeldOutSeed);
  cell.validation.details.clear();
  MeasureTest(*task, bytes, o, &cell);
  if (!fig4_path.empty()) Fig4(*task, *tr, bytes, fig4_path);
  if (!stem.empty()) WriteFileAtomically(stem + ".hndp", std::string(bytes.begin(), bytes.end()));
  cell.seconds = elapsed();
  cell.finished_utc = UtcNow();
  cell.trainer_source = TrainerSourceFingerprint();
  cell.done = true;
  return cell;
}

// Under mpirun (comm.h): the cells `train` picks are shared among the ranks
// in table order, each trained by its rank alone and kept in its stem's
// files, so that the table is then assembled from kept cells as a later run
// would. Every cell is the bytes it would be in one process.
void TrainCellsOnRanks(
    const std::vector<std::pair<const Table1Method*, std::string>>& cells, const TrainConfig& base,
    const Table1Options& o,
    const std::function<nlohmann::json(const Table1Method&, const std::string&)>& signature,
    const std::function<std::string(const Table1Method&, const std::string&)>& stem_of) {
  Comm& world = TrainingComm();
  {
    ScopedTrainingComm alone(SelfComm());
    Table1Options mine = o;
    if (o.log)
      mine.log = [&](const std::string& l) {
        o.log("rank " + std::to_string(world.rank()) + ": " + l);
      };
    mine.progress = o.progress && world.lead();
    for (size_t k = size_t(world.rank()); k < cells.size(); k += size_t(world.size())) {
      const Table1Method& m = *cells[k].first;
      const std::string& tn = cells[k].second;
      const std::string stem = stem_of(m, tn);
      const bool ours = m.iterative && m.head == nn::HeadType::kNdp;
      const Table1Cell cell =
          TrainCell(m, tn, base, mine, stem, ours ? o.out_dir + "/fig4_" + tn + "_joints.png" : "");
      WriteFileAtomically(stem + ".json", CellToJson(cell, signature(m, tn)).dump(1) + "\n");
      fs::remove_all(stem + ".work");
      if (mine.log) mine.log("trained " + m.key + " " + tn + " (kept in " + stem + ".json)");
    }
  }
  world.Barrier();
}

void Fig6(const Table1Result& res, const std::string& path) {
  Figure fig;
  fig.title = "success vs round (1x demos)";  // fits a one-task figure
  fig.columns = int(std::min<size_t>(3, res.tasks.size()));
  for (size_t ti = 0; ti < res.tasks.size(); ++ti) {
    Panel& p = fig.panels.emplace_back();
    p.title = TaskTitle(res.tasks[ti]);
    p.x_label = "round";
    p.y_label = "success rate";
    int color = 0;
    for (size_t mi = 0; mi < res.methods.size(); ++mi) {
      if (!res.methods[mi].iterative) continue;
      const Table1Cell* c = res.Cell(int(mi), int(ti));
      if (!c->done) {  // not run: no legend entry; each method keeps its colour
        ++color;
        continue;
      }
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
    if (p.series.empty()) p.title += " (no iterative method run)";  // one-round cells have no curve
  }
  SaveFigurePng(fig, path);
}

// The tasks of the table a run writes. A training run into a folder that
// keeps other tasks' cells shows those too, in the paper's order, so training
// one task's cell does not replace the folder's table with one column.
std::vector<std::string> TableTasks(const Table1Options& o, const std::string& cells_dir,
                                    const std::vector<Table1Method>& methods) {
  if (!o.train || cells_dir.empty()) return o.tasks;
  auto asked = [&o](const std::string& tn) {
    return std::find(o.tasks.begin(), o.tasks.end(), tn) != o.tasks.end();
  };
  auto kept = [&](const std::string& tn) {
    return std::any_of(methods.begin(), methods.end(), [&](const Table1Method& m) {
      return fs::exists(cells_dir + "/" + tn + "-" + m.key + ".json");
    });
  };
  const std::vector<std::string> paper_order = Table1Options().tasks;
  if (std::none_of(paper_order.begin(), paper_order.end(),
                   [&](const std::string& tn) { return !asked(tn) && kept(tn); }))
    return o.tasks;
  std::vector<std::string> tasks;
  for (const std::string& tn : paper_order)
    if (asked(tn) || kept(tn)) tasks.push_back(tn);
  for (const std::string& tn : o.tasks)
    if (std::find(tasks.begin(), tasks.end(), tn) == tasks.end()) tasks.push_back(tn);
  return tasks;
}

}  // namespace

Table1Result RunTable1(const Table1Options& o) {
  Table1Result res;
  res.methods = Table1Methods();
  for (const std::string& k : o.methods) {
    bool known = false;
    std::string keys;
    for (const Table1Method& m : res.methods) known |= m.key == k, keys += " " + m.key;
    if (!known) throw Table1Error("unknown method '" + k + "' (known:" + keys + ")");
  }
  if (!o.train && o.out_dir.empty())
    throw Table1Error("a table of the kept cells needs the folder they are kept in (out_dir)");
  const TrainConfig base = o.config ? *o.config : BudgetPreset(o.budget);
  const std::string cells_dir = o.out_dir.empty() ? "" : o.out_dir + "/cells";
  if (!cells_dir.empty() && o.train) fs::create_directories(cells_dir);
  res.tasks = TableTasks(o, cells_dir, res.methods);
  res.test_scenes = SceneSeedsText(o.test_seeds);
  res.complete = true;
  std::vector<TaskKind> kinds;  // per task: its own training defaults
  for (const std::string& tn : res.tasks) kinds.push_back({tn, WritesDigits(*MakeTask(tn))});
  Comm& comm = TrainingComm();
  std::optional<ScopedTrainingComm> alone;
  if (comm.size() > 1 && o.train && !cells_dir.empty() && o.max_epochs == 0) {
    auto task_index = [&](const std::string& tn) {
      return size_t(std::find(res.tasks.begin(), res.tasks.end(), tn) - res.tasks.begin());
    };
    auto signature = [&](const Table1Method& m, const std::string& tn) {
      return CellSignature(o, MethodConfig(m, base), kinds[task_index(tn)]);
    };
    auto stem_of = [&](const Table1Method& m, const std::string& tn) {
      return cells_dir + "/" + tn + "-" + m.key;
    };
    std::vector<std::pair<const Table1Method*, std::string>> todo;
    for (const Table1Method& m : res.methods)
      for (const std::string& tn : o.tasks)
        if ((o.methods.empty() ||
             std::find(o.methods.begin(), o.methods.end(), m.key) != o.methods.end()) &&
            !LoadCell(stem_of(m, tn) + ".json", signature(m, tn)).done)
          todo.push_back({&m, tn});
    TrainCellsOnRanks(todo, base, o, signature, stem_of);
    // The table, its JSON and figures: rank 0 alone, from the kept cells
    // (anything it still computes, it computes alone: no rank waits for it).
    if (!comm.lead()) return res;
    alone.emplace(SelfComm());
  }
  for (const Table1Method& m : res.methods) {
    const bool method_wanted =
        o.train && (o.methods.empty() ||
                    std::find(o.methods.begin(), o.methods.end(), m.key) != o.methods.end());
    for (size_t t = 0; t < res.tasks.size(); ++t) {
      const std::string& tn = res.tasks[t];
      const bool wanted = method_wanted && std::find(o.tasks.begin(), o.tasks.end(), tn) !=
                                               o.tasks.end();  // not a task only shown
      const std::string stem = cells_dir.empty() ? "" : cells_dir + "/" + tn + "-" + m.key;
      const nlohmann::json signature = CellSignature(o, MethodConfig(m, base), kinds[t]);
      Table1Cell cell;
      if (!stem.empty()) cell = LoadCell(stem + ".json", signature);
      if (cell.done) {
        if (o.log) o.log("kept " + m.key + " " + tn + " from " + stem + ".json" + KeptNote(cell));
        if (fs::exists(stem + ".hndp"))
          MeasureTest(*MakeTask(tn), ReadBytes(stem + ".hndp"), o, &cell);
      } else if (wanted) {
        const bool ours = m.iterative && m.head == nn::HeadType::kNdp;
        const std::string fig4 =
            ours && !o.out_dir.empty() ? o.out_dir + "/fig4_" + tn + "_joints.png" : "";
        if (!res.stopped) cell = TrainCell(m, tn, base, o, stem, fig4);
        if (!cell.done) {
          if (!res.stopped && o.log)
            o.log("stopped " + m.key + " " + tn + " after " + std::to_string(o.max_epochs) +
                  " epochs; the same command continues it");
          res.stopped = true;
          res.complete = false;
        } else if (!stem.empty()) {
          WriteFileAtomically(stem + ".json", CellToJson(cell, signature).dump(1) + "\n");
          fs::remove_all(stem + ".work");
        }
        if (cell.done && o.log) {
          char b[200];
          std::snprintf(b, sizeof b,
                        "%-13s %s %s %-6s test %d/%d (validation %d/%d)  RMS jerk %.1f rad/s^3  "
                        "%.0f s",
                        m.name.c_str(), m.demos == 1 ? "1x" : "5x", m.iterative ? "K" : "1",
                        tn.c_str(), cell.test.successes, cell.test.trials,
                        cell.validation.successes, cell.validation.trials, cell.test.rms_jerk,
                        cell.seconds);
          o.log(b);
        }
      } else {
        res.complete = false;
      }
      cell.task = tn, cell.method = m.name;  // kept and not-run cells too
      res.cells.push_back(std::move(cell));
    }
  }
  // A table of nothing would replace the table1.md of the run that kept its
  // cells elsewhere (a --report without --out reads the default folder).
  if (!o.train && std::none_of(res.cells.begin(), res.cells.end(),
                               [](const Table1Cell& c) { return c.done; })) {
    std::string tasks;
    for (const std::string& tn : o.tasks) tasks += (tasks.empty() ? "" : ",") + tn;
    throw Table1Error(cells_dir + ": no finished cell for tasks " + tasks +
                      "; nothing written (the table comes from the --out its cells were "
                      "trained in)");
  }
  if (!o.out_dir.empty()) {
    Fig6(res, o.out_dir + "/fig6_success_vs_round.png");
    nlohmann::json j = nlohmann::json::array();
    for (size_t mi = 0; mi < res.methods.size(); ++mi)
      for (size_t ti = 0; ti < res.tasks.size(); ++ti) {
        const Table1Cell* c = res.Cell(int(mi), int(ti));
        if (!c->done) continue;
        double lo, hi;
        WilsonInterval(c->test.successes, c->test.trials, &lo, &hi);
        double off_lo, off_hi;
        WilsonInterval(c->rates_off.successes, c->rates_off.trials, &off_lo, &off_hi);
        double val_lo, val_hi;
        WilsonInterval(c->validation.successes, c->validation.trials, &val_lo, &val_hi);
        j.push_back({{"method", res.methods[mi].name},
                     {"key", res.methods[mi].key},
                     {"demos", res.methods[mi].demos},
                     {"iterative", res.methods[mi].iterative},
                     {"task", c->task},
                     {"successes", c->test.successes},
                     {"trials", c->test.trials},
                     {"ci95", {lo, hi}},
                     {"test_scene_seeds", res.test_scenes},
                     {"rms_jerk", c->test.rms_jerk},
                     {"validation",
                      {{"successes", c->validation.successes},
                       {"trials", c->validation.trials},
                       {"ci95", {val_lo, val_hi}}}},
                     {"rate_limits_off",
                      {{"successes", c->rates_off.successes},
                       {"trials", c->rates_off.trials},
                       {"ci95", {off_lo, off_hi}},
                       {"over_rate_limits", c->rates_off.over_rate_limits}}},
                     {"train_success_per_round", c->train_success},
                     {"test_success_per_round", c->test_success},
                     {"seconds", c->seconds},
                     {"trainer_source", c->trainer_source}});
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
  const char* kTables[] = {"Test success (95% CI)", "RMS jerk [rad/s^3]",
                           "Rate-limit check off: success (95% CI), over a limit",
                           "Validation success (95% CI)"};
  for (int pass = 0; pass < 4; ++pass) {
    header(kTables[pass]);
    std::string group;
    for (size_t mi = 0; mi < r.methods.size(); ++mi) {
      const Table1Method& m = r.methods[mi];
      if (!m.group.empty() && m.group != group) {
        group = m.group;
        out += "| *" + group + ":* | | |";
        for (size_t i = 0; i < r.tasks.size(); ++i) out += " |";
        out += "\n";
      }
      const bool ours = m.iterative && m.head == nn::HeadType::kNdp;
      out += std::string("| ") + (ours ? "**" + m.name + "**" : m.name) + " | " +
             (m.demos == 1 ? "1x" : "5x") + " | " + (m.iterative ? "K" : "1") + " |";
      for (size_t ti = 0; ti < r.tasks.size(); ++ti) {
        const Table1Cell* c = r.Cell(int(mi), int(ti));
        const EvalResult& e = pass == 3 ? c->validation : pass == 2 ? c->rates_off : c->test;
        double lo, hi;
        WilsonInterval(e.successes, e.trials, &lo, &hi);
        if (!c->done || e.trials == 0)
          std::snprintf(b, sizeof b, " - |");
        else if (pass == 0 || pass == 3)
          std::snprintf(b, sizeof b, " %.2f [%.2f, %.2f] |", e.rate(), lo, hi);
        else if (pass == 1)
          std::snprintf(b, sizeof b, " %.1f |", e.rms_jerk);
        else
          std::snprintf(b, sizeof b, " %.2f [%.2f, %.2f], %d/%d over |", e.rate(), lo, hi,
                        e.over_rate_limits, e.trials);
        out += b;
      }
      out += "\n";
    }
    out += "\n";
  }
  out += "Test: one scene per test seed (" + r.test_scenes +
         ") per cell, nothing tuned on them; validation: the first " + std::to_string(trials) +
         " scenes of seed 0 (what presets and A/B tests tuned on, docs/TASKS.md \"Evaluation "
         "protocol\"). K = rounds of the budget." +
         (r.complete ? "" : " - = not run (`--methods`, `--report`).") + "\n";
  out +=
      "Rate-limit check off: the same test judging the motion without its velocity, "
      "acceleration and jerk limits (`hndp eval --ignore-rate-limits`), a diagnostic; "
      "over = trajectories that exceed one, which the runtime and the bridge refuse.\n";
  // Which code trained the cells (kept cells may be from earlier builds).
  std::vector<std::string> sources;
  for (const Table1Cell& c : r.cells)
    if (c.done && std::find(sources.begin(), sources.end(), c.trainer_source) == sources.end())
      sources.push_back(c.trainer_source);
  if (sources.size() == 1) {
    out += "Trainer source " + SourceName(sources[0]) + " (`hndp --version`) for every cell.\n";
  } else if (sources.size() > 1) {
    out += "Cells from " + std::to_string(sources.size()) + " trainer sources:";
    for (size_t mi = 0; mi < r.methods.size(); ++mi)
      for (size_t ti = 0; ti < r.tasks.size(); ++ti) {
        const Table1Cell* c = r.Cell(int(mi), int(ti));
        if (c->done)
          out += " " + r.tasks[ti] + "-" + r.methods[mi].key + " " + SourceName(c->trainer_source) +
                 ";";
      }
    out.back() = '.';
    out += "\n";
  }
  return out;
}

}  // namespace hndp::trainer::driver

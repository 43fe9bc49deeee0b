// `hndp replay`: replay-test a model on recordings made on the robot.
//
//   hndp replay --model new.hndp --recording recordings/scoop [more...]
//               [--tolerance 1e-3] [--junit replay.xml] [--plots plots/]
//
// For every recorded run: the recorded image and joint state go through
// Policy::Infer (with the safety check), the new trajectory is compared with
// the recorded approved one (max |diff| per joint, and where), then streamed
// into simulated CiA 402 drives starting at the recorded joint state (limits,
// following error, faults). One verdict line per run, a summary, optional
// JUnit XML and plots. Exit 0: no regression; 1: any run failed; 2: bad input
// (a corrupted recording is a named error, e.g. "wrong_column_count").
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli.h"
#include "hndp/deploy/drive_session.h"
#include "hndp/deploy/replay.h"
#include "hndp/io/atomic_file.h"
#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "hndp/policy.h"
#include "hndp/recording.h"
#include "hndp/safety.h"
#include "hndp/trainer/plot.h"

namespace {

using hndp::cli::Format;
using hndp::cli::UserError;

struct ReplayCliOptions {
  std::string model;
  std::vector<std::string> recordings;
  double tolerance = 1e-3;
  std::string junit;
  std::string plots;
  bool no_stream = false;
};

void Plot(const std::string& dir, const std::string& name, const hndp::RecordedRun& run,
          const hndp::TrajectoryView& now, const std::vector<std::string>& joints,
          double tolerance) {
  hndp::trainer::Figure fig;
  fig.title = name + ": recorded (blue) vs replayed (orange), tolerance " +
              Format("%.0e", tolerance) + " rad";
  fig.columns = 4;
  fig.panel_width = 360;
  fig.panel_height = 240;
  for (int j = 0; j < run.dof; ++j) {
    hndp::trainer::Panel& p = fig.panels.emplace_back();
    p.title = joints[size_t(j)];
    p.x_label = "t [s]";
    p.y_label = "q [rad]";
    hndp::trainer::Series rec{"recorded", {}, {}, hndp::trainer::kPlotBlue};
    hndp::trainer::Series cur{"replayed", {}, {}, hndp::trainer::kPlotOrange};
    cur.dashed = true;
    for (int i = 0; i < run.points; ++i) {
      const double t = (i + 1) * run.period;
      rec.x.push_back(t);
      rec.y.push_back(run.trajectory[size_t(i) * size_t(run.dof) + size_t(j)]);
      cur.x.push_back(t);
      cur.y.push_back(now.q(i, j));
    }
    p.series.push_back(std::move(rec));
    p.series.push_back(std::move(cur));
  }
  // "<recording folder name>_<run id>.png"
  std::string file = name;
  const size_t slash = file.find_last_of('/', file.find_last_of('/') - 1);
  if (slash != std::string::npos) file = file.substr(slash + 1);
  for (char& c : file)
    if (c == '/') c = '_';
  try {
    hndp::trainer::SaveFigurePng(fig, dir + "/" + file + ".png");
  } catch (const std::exception& e) {
    throw UserError(std::string("--plots: ") + e.what());
  }
}

void RunReplay(const ReplayCliOptions& o) {
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance))
    throw UserError("--tolerance: must be a positive number of radians");
  const std::shared_ptr<hndp::Model> model = hndp::cli::LoadModel(o.model);
  std::unique_ptr<hndp::Policy> policy;
  const hndp::Status cs = hndp::Policy::Create(model, &policy);
  if (!cs.ok()) throw UserError(o.model + ": " + cs.message());
  if (!o.plots.empty()) {  // std::filesystem, never a shell
    std::error_code ec;
    if (std::filesystem::exists(o.plots, ec) && !std::filesystem::is_directory(o.plots, ec))
      throw UserError("--plots " + o.plots + ": exists and is not a folder");
    std::filesystem::create_directories(o.plots, ec);
    if (ec) throw UserError("--plots " + o.plots + ": cannot create the folder: " + ec.message());
  }

  // Read (and check) every recording before replaying anything.
  std::vector<hndp::Recording> recs(o.recordings.size());
  for (size_t i = 0; i < o.recordings.size(); ++i) {
    std::string dir = o.recordings[i];
    while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
    const hndp::RecordingError e = hndp::ReadRecording(dir, &recs[i]);
    if (!e.ok()) throw UserError(std::string(hndp::RecordingErrorName(e.code)) + ": " + e.message);
  }
  size_t total = 0;
  for (const hndp::Recording& r : recs) total += r.runs.size();
  if (total == 0)
    throw UserError("--recording: no runs to replay (\"runs\": [] in every recording)");
  std::printf("replay %s (%s, hash %016" PRIx64 ") on %zu run%s, tolerance %.0e rad\n",
              o.model.c_str(), model->name(), model->content_hash(), total, total == 1 ? "" : "s",
              o.tolerance);

  hndp::deploy::ReplayOptions replay;
  replay.tolerance = o.tolerance;
  replay.stream = !o.no_stream;
  std::vector<hndp::deploy::RunResult> results;
  for (const hndp::Recording& rec : recs)
    for (const hndp::RecordedRun& run : rec.runs) {
      const auto t0 = std::chrono::steady_clock::now();
      hndp::TrajectoryView now;
      hndp::deploy::RunResult r = hndp::deploy::ReplayRun(*model, *policy, rec, run, replay, &now);
      if (!o.plots.empty())
        Plot(o.plots, rec.dir + "/" + run.id, run, now, rec.header.joint_names, o.tolerance);
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      // "PASS rec/run-0001", "FAIL rec/run-0002  regression: ..." (no trailing blanks)
      std::printf("%s %s/%s%s%s\n", r.verdict.c_str(), rec.dir.c_str(), run.id.c_str(),
                  r.reasons.empty() ? "" : "  ", r.reasons.empty() ? "" : r.reasons[0].c_str());
      for (size_t i = 1; i < r.reasons.size(); ++i)
        std::printf("       %s\n", r.reasons[i].c_str());
      for (const std::string& d : r.details) std::printf("       %s\n", d.c_str());
      results.push_back(std::move(r));
    }
  int passed = 0, failed = 0, skipped = 0;
  for (const hndp::deploy::RunResult& r : results) {
    passed += r.verdict == "PASS";
    failed += r.verdict == "FAIL";
    skipped += r.verdict == "SKIP";
  }
  std::printf("summary: %zu run%s: %d passed, %d failed, %d skipped -> %s\n", results.size(),
              results.size() == 1 ? "" : "s", passed, failed, skipped,
              failed ? "REGRESSION" : "ok");
  if (!o.junit.empty())
    hndp::io::WriteFileAtomic(o.junit, hndp::deploy::JunitXml(o.model, results));
  if (failed) throw hndp::cli::ExitWith{hndp::cli::kExitFailure};
}

hndp::cli::Registrar reg("replay", [](CLI::App& app) {
  auto o = std::make_shared<ReplayCliOptions>();
  auto* s = app.add_subcommand(
      "replay",
      "Replay-test a model on recordings: re-infer every recorded run, compare with the approved "
      "trajectory, stream into simulated drives; exit 1 on any regression");
  s->add_option("--model", o->model, "model to test (.hndp)")->required()->check(CLI::ExistingFile);
  s->add_option("--recording", o->recordings, "recording folder(s) written by hndp-run")
      ->required();
  s->add_option("--tolerance", o->tolerance, "max |joint difference| allowed [rad]")
      ->capture_default_str();
  s->add_option("--junit", o->junit, "write a JUnit XML report here");
  s->add_option("--plots", o->plots,
                "write one PNG per run (recorded vs replayed) into this folder");
  s->add_flag("--no-stream", o->no_stream, "skip streaming into simulated drives");
  s->callback([o] { RunReplay(*o); });
});

}  // namespace

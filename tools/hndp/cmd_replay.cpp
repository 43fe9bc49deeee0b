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
#include "drive_session.h"
#include "hndp/io/atomic_file.h"
#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "hndp/policy.h"
#include "hndp/recording.h"
#include "hndp/safety.h"
#include "hndp/trainer/plot.h"
#include "image_io.h"

namespace {

using hndp::cli::Format;
using hndp::cli::UserError;

struct ReplayOptions {
  std::string model;
  std::vector<std::string> recordings;
  double tolerance = 1e-3;
  std::string junit;
  std::string plots;
  bool no_stream = false;
};

struct JointDiff {
  double max_abs = 0;
  int point = 0;
  float recorded = 0, now = 0;
};

struct RunResult {
  std::string recording, id;
  std::string verdict;               // "PASS", "FAIL", "SKIP"
  std::vector<std::string> reasons;  // one line each, for the console and JUnit
  std::vector<std::string> details;
  double max_diff = 0;
  int max_joint = 0, max_point = 0;
  double seconds = 0;
};

std::string XmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

void WriteJunit(const std::string& path, const std::string& model,
                const std::vector<RunResult>& results) {
  int failures = 0, skipped = 0;
  double total = 0;
  for (const RunResult& r : results) {
    failures += r.verdict == "FAIL";
    skipped += r.verdict == "SKIP";
    total += r.seconds;
  }
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += Format(
      "<testsuites name=\"hndp replay\" tests=\"%zu\" failures=\"%d\" skipped=\"%d\" "
      "time=\"%.3f\">\n",
      results.size(), failures, skipped, total);
  x += Format(
      "  <testsuite name=\"replay %s\" tests=\"%zu\" failures=\"%d\" errors=\"0\" "
      "skipped=\"%d\" time=\"%.3f\">\n",
      XmlEscape(model).c_str(), results.size(), failures, skipped, total);
  for (const RunResult& r : results) {
    x += Format("    <testcase classname=\"%s\" name=\"%s\" time=\"%.3f\"",
                XmlEscape(r.recording).c_str(), XmlEscape(r.id).c_str(), r.seconds);
    std::string body;
    for (const std::string& d : r.details) body += d + "\n";
    if (r.verdict == "PASS") {
      x += "/>\n";
      continue;
    }
    std::string message;
    for (size_t i = 0; i < r.reasons.size(); ++i) message += (i ? "; " : "") + r.reasons[i];
    x += ">\n";
    if (r.verdict == "FAIL")
      x += "      <failure message=\"" + XmlEscape(message) + "\" type=\"regression\">" +
           XmlEscape(body) + "</failure>\n";
    else
      x += "      <skipped message=\"" + XmlEscape(message) + "\"/>\n";
    x += "    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  hndp::io::WriteFileAtomic(path, x);
}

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

RunResult ReplayRun(const ReplayOptions& o, const std::shared_ptr<const hndp::Model>& model,
                    hndp::Policy& policy, const hndp::Recording& rec,
                    const hndp::RecordedRun& run) {
  RunResult r;
  r.recording = rec.dir;
  r.id = run.id;
  const int dof = model->dof();
  std::vector<std::string> joints;
  for (int j = 0; j < dof; ++j) joints.push_back(model->joint_name(j));
  const std::string where = rec.dir + "/" + run.id;
  if (run.dof != dof || rec.header.joint_names != joints)
    throw UserError(where + ": recorded with joints " + std::to_string(run.dof) + " (" +
                    (rec.header.joint_names.empty() ? "" : rec.header.joint_names[0]) +
                    "...), the model has " + std::to_string(dof) + ": not the same robot");

  hndp::deploy::Image image;
  std::string error;
  if (!hndp::deploy::LoadImageFile(rec.ImagePath(run), model->image().channels, &image, &error))
    throw UserError(error);
  if (image.width != run.image_width || image.height != run.image_height)
    throw UserError(rec.ImagePath(run) + Format(": %dx%d, recording.json says %dx%d", image.width,
                                                image.height, run.image_width, run.image_height));
  if (run.model_hash != model->content_hash())
    r.details.push_back(Format("recorded with model %016" PRIx64 " (%s), replayed with %016" PRIx64,
                               run.model_hash, run.model_name.c_str(), model->content_hash()));

  hndp::JointState state;
  state.position = run.q.data();
  state.velocity = run.dq.empty() ? nullptr : run.dq.data();
  state.dof = dof;
  hndp::TrajectoryView now;
  const hndp::Status s = policy.Infer(image.view(), state, &now);
  if (!s.ok() && s.code() != hndp::StatusCode::kUnsafeTrajectory)
    throw UserError(where + ": infer: " + hndp::StatusCodeName(s.code()) + ": " + s.message());

  // 1. Regression: compare with the approved trajectory.
  bool compared = false;
  if (!run.approved) {
    r.verdict = "SKIP";
    r.reasons.push_back("recorded run was not approved (safety " +
                        std::string(run.safety_ok ? "ok" : "unsafe") + ", stream " +
                        run.stream_state + ")");
  } else if (now.points != run.points || std::fabs(now.period - run.period) > 1e-12) {
    r.verdict = "FAIL";
    r.reasons.push_back(
        Format("trajectory shape changed: %d points at %.4f s, recorded %d at %.4f s", now.points,
               now.period, run.points, run.period));
  } else {
    compared = true;
    std::vector<JointDiff> diff(static_cast<size_t>(dof));
    for (int i = 0; i < run.points; ++i)
      for (int j = 0; j < dof; ++j) {
        const float a = run.trajectory[size_t(i) * size_t(dof) + size_t(j)], b = now.q(i, j);
        const double d = std::fabs(double(a) - double(b));
        if (d > diff[size_t(j)].max_abs) diff[size_t(j)] = {d, i, a, b};
        if (d > r.max_diff) {
          r.max_diff = d;
          r.max_joint = j;
          r.max_point = i;
        }
      }
    int over = 0;
    for (int j = 0; j < dof; ++j) {
      const JointDiff& d = diff[size_t(j)];
      const bool bad = d.max_abs > o.tolerance;
      over += bad;
      if (bad)
        r.details.push_back(
            Format("%-4s max |diff| %.3e rad at point %d (t = %.2f s): recorded %.6f, now %.6f",
                   joints[size_t(j)].c_str(), d.max_abs, d.point, (d.point + 1) * run.period,
                   double(d.recorded), double(d.now)));
    }
    if (over > 0)
      r.reasons.push_back(Format("regression: %d joint%s over %.0e rad (max %.3e rad, %s point %d)",
                                 over, over == 1 ? "" : "s", o.tolerance, r.max_diff,
                                 joints[size_t(r.max_joint)].c_str(), r.max_point));
  }

  // 2. Limits of the robot (the policy's safety check).
  if (!s.ok()) {
    const hndp::SafetyReport& rep = policy.safety_report();
    r.reasons.push_back(Format("unsafe: %d limit violation%s", rep.violation_count,
                               rep.violation_count == 1 ? "" : "s"));
    for (int i = 0; i < rep.reported && i < 5; ++i) {
      char line[200];
      hndp::FormatViolation(rep.violations[i], model->joint_name(rep.violations[i].joint), line,
                            sizeof line);
      r.details.push_back(line);
    }
  }

  // 3. Simulated drives, starting where the robot was.
  std::string stream_note = "not streamed";
  if (s.ok() && !o.no_stream) {
    hndp::deploy::DriveSession drives;
    hndp::deploy::DriveOptions dopt;
    dopt.bus = "sim";
    dopt.sim_start = run.q;
    if (!drives.Open(model->robot(), joints, 1.0 / now.period, dopt, &error) ||
        !drives.Enable(&error)) {
      r.reasons.push_back("sim drives: " + error);  // "drive bring-up failed: ..."
    } else {
      hndp::deploy::StreamLog log;
      if (!drives.Stream(now, &log)) {
        r.reasons.push_back("sim drives: " + log.fault);
      }
      stream_note = Format("sim drives %s (%d cycles, tracking %.1e rad)", log.state.c_str(),
                           log.cycles(), log.max_tracking_error);
    }
  }

  if (r.verdict.empty())
    r.verdict = r.reasons.empty() ? "PASS" : "FAIL";
  else if (r.verdict == "SKIP" && r.reasons.size() > 1)
    r.verdict = "FAIL";  // unsafe/fault even if not compared
  std::string summary = compared ? Format("max |diff| %.1e rad (%s, point %d)", r.max_diff,
                                          joints[size_t(r.max_joint)].c_str(), r.max_point)
                                 : std::string("not compared");
  summary += std::string(", ") + (s.ok() ? "safe" : "UNSAFE") + ", " + stream_note;
  r.details.insert(r.details.begin(), summary);

  if (!o.plots.empty()) Plot(o.plots, where, run, now, joints, o.tolerance);
  return r;
}

void RunReplay(const ReplayOptions& o) {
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

  std::vector<RunResult> results;
  for (const hndp::Recording& rec : recs)
    for (const hndp::RecordedRun& run : rec.runs) {
      const auto t0 = std::chrono::steady_clock::now();
      RunResult r = ReplayRun(o, model, *policy, rec, run);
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
  for (const RunResult& r : results) {
    passed += r.verdict == "PASS";
    failed += r.verdict == "FAIL";
    skipped += r.verdict == "SKIP";
  }
  std::printf("summary: %zu run%s: %d passed, %d failed, %d skipped -> %s\n", results.size(),
              results.size() == 1 ? "" : "s", passed, failed, skipped,
              failed ? "REGRESSION" : "ok");
  if (!o.junit.empty()) WriteJunit(o.junit, o.model, results);
  if (failed) throw hndp::cli::ExitWith{hndp::cli::kExitFailure};
}

hndp::cli::Registrar reg("replay", [](CLI::App& app) {
  auto o = std::make_shared<ReplayOptions>();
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

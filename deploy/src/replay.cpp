#include "hndp/deploy/replay.h"

#include <cinttypes>
#include <cmath>
#include <string>
#include <vector>

#include "hndp/deploy/drive_session.h"
#include "hndp/deploy/image_io.h"
#include "hndp/io/error.h"
#include "hndp/io/format.h"
#include "hndp/safety.h"

namespace hndp::deploy {
namespace {

using io::Format;

struct JointDiff {
  double max_abs = 0;
  int point = 0;
  float recorded = 0, now = 0;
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

}  // namespace

std::string JunitXml(const std::string& model, const std::vector<RunResult>& results) {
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
  return x;
}

RunResult ReplayRun(const Model& model, Policy& policy, const Recording& rec,
                    const RecordedRun& run, const ReplayOptions& o, TrajectoryView* replayed) {
  RunResult r;
  r.recording = rec.dir;
  r.id = run.id;
  const int dof = model.dof();
  std::vector<std::string> joints;
  for (int j = 0; j < dof; ++j) joints.push_back(model.joint_name(j));
  const std::string where = rec.dir + "/" + run.id;
  if (run.dof != dof || rec.header.joint_names != joints)
    throw InputError(where + ": recorded with joints " + std::to_string(run.dof) + " (" +
                     (rec.header.joint_names.empty() ? "" : rec.header.joint_names[0]) +
                     "...), the model has " + std::to_string(dof) + ": not the same robot");

  Image image;
  std::string error;
  if (!LoadImageFile(rec.ImagePath(run), model.image().channels, &image, &error))
    throw InputError(error);
  if (image.width != run.image_width || image.height != run.image_height)
    throw InputError(rec.ImagePath(run) + Format(": %dx%d, recording.json says %dx%d", image.width,
                                                 image.height, run.image_width, run.image_height));
  if (run.model_hash != model.content_hash())
    r.details.push_back(Format("recorded with model %016" PRIx64 " (%s), replayed with %016" PRIx64,
                               run.model_hash, run.model_name.c_str(), model.content_hash()));

  JointState state;
  state.position = run.q.data();
  state.velocity = run.dq.empty() ? nullptr : run.dq.data();
  state.dof = dof;
  TrajectoryView now;
  const Status s = policy.Infer(image.view(), state, &now);
  if (!s.ok() && s.code() != StatusCode::kUnsafeTrajectory)
    throw InputError(where + ": infer: " + StatusCodeName(s.code()) + ": " + s.message());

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
    const SafetyReport& rep = policy.safety_report();
    r.reasons.push_back(Format("unsafe: %d limit violation%s", rep.violation_count,
                               rep.violation_count == 1 ? "" : "s"));
    for (int i = 0; i < rep.reported && i < 5; ++i) {
      char line[200];
      FormatViolation(rep.violations[i], model.joint_name(rep.violations[i].joint), line,
                      sizeof line);
      r.details.push_back(line);
    }
  }

  // 3. Simulated drives, starting where the robot was.
  std::string stream_note = "not streamed";
  if (s.ok() && !!o.stream) {
    DriveSession drives;
    DriveOptions dopt;
    dopt.bus = "sim";
    dopt.sim_start = run.q;
    if (!drives.Open(model.robot(), joints, 1.0 / now.period, dopt, &error) ||
        !drives.BringUp(&error) || !drives.Enable(&error)) {
      r.reasons.push_back("sim drives: " + error);  // "drive bring-up failed: ..."
    } else {
      StreamLog log;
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

  if (replayed) *replayed = now;
  return r;
}

}  // namespace hndp::deploy

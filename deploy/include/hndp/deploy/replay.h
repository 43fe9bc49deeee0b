// Replay testing (`hndp replay`, docs/RECORDING.md): a recorded run's image
// and joint state go through Policy::Infer again (with the safety check),
// the new trajectory is compared with the recorded approved one (max |diff|
// per joint, and where), then streamed into simulated CiA 402 drives that
// start at the recorded joint state. The verdict is a struct; the CLI
// prints it and writes the JUnit report.
#pragma once

#include <string>
#include <vector>

#include "hndp/model.h"
#include "hndp/policy.h"
#include "hndp/recording.h"
#include "hndp/trajectory.h"

namespace hndp::deploy {

struct ReplayOptions {
  double tolerance = 1e-3;  // max |joint difference| allowed [rad]
  bool stream = true;       // also stream into simulated drives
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

// Replays `run` of `rec` with `policy` (made from `model`). A run that
// cannot be replayed (other joints, unreadable image, a failed infer) is an
// hndp::InputError naming "<recording>/<run id>"; everything else is in the
// verdict. `replayed` (optional) gets the new trajectory, valid until the
// policy's next Infer. RunResult::seconds is left for the caller to time.
RunResult ReplayRun(const Model& model, Policy& policy, const Recording& rec,
                    const RecordedRun& run, const ReplayOptions& options,
                    TrajectoryView* replayed = nullptr);

// The JUnit XML report of `results` (one testsuite "replay <model>", one
// testcase per run: PASS plain, FAIL a <failure>, SKIP <skipped>).
std::string JunitXml(const std::string& model, const std::vector<RunResult>& results);

}  // namespace hndp::deploy

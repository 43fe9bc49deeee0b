// Per scene of an evaluation, the numbers behind its verdict, as CSV
// (`hndp eval --scenes-csv`): the scene's draw (object jitter, camera, light,
// noise), the verdict and its metrics, and how far the model's tool point is
// from the expert's where the expert's goes lowest. Failures on fresh
// scenes are read against these (docs/TASKS.md, "Why fresh scenes fail").
#pragma once

#include <string>

#include "hndp/trainer/driver/evaluate.h"

namespace hndp::trainer::driver {

// Header + one row per trial. Columns: scene seed, location, success, first
// reason; object_dx/dy [m] (its jitter); camera dx/dy/dz [m], roll/pitch/yaw
// [rad]; light gain/bias/azimuth, noise; object_x/y [m]; expert_low_t [s]:
// when the expert's plan for this scene has its tool point lowest (a scoop's
// dip, a pour's hold), and error_dx/dy/dz [m]: there the model's tool point
// minus the expert's (empty if the expert cannot plan the scene); then the
// verdict's metrics (the first trial's names; a trial without one leaves it
// empty).
std::string SceneDiagnosticsCsv(const Task& task, const EvalResult& result);

}  // namespace hndp::trainer::driver

// Joint trajectories from CSV files, for streaming without a model
// (`hndp stream --trajectory`).
#pragma once

#include <string>
#include <vector>

namespace hndp::deploy {

// A trajectory CSV: header "t,<joints>" (seconds; point i at t_i) or
// "k,q_0,..." (index; period from --period). One row per point.
struct CsvTrajectory {
  std::vector<float> q;
  int points = 0, dof = 0;
  double period = 0;
};

// Streaming ceilings: one point per 0.1 ms .. 1 s, a final hold of at most 10 min,
// at most 1e6 points (a 5.5 h trajectory at 50 Hz).
inline constexpr double kMinPeriod = 1e-4, kMaxPeriod = 1;
inline constexpr double kMaxHoldSeconds = 600;
inline constexpr int kMaxCsvPoints = 1000000;

// Reads a trajectory for `dof` joints; `k_period` [s] is the step of a 'k'
// file. Uniform time steps in [kMinPeriod, kMaxPeriod], 2..kMaxCsvPoints
// points. Throws hndp::InputError naming the file and line.
CsvTrajectory ReadTrajectoryCsv(const std::string& path, int dof, double k_period);

}  // namespace hndp::deploy

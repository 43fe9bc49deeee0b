// The training progress bar on stderr (`hndp train --progress`). Internal to
// the trainer.
#ifndef HNDP_TRAINER_DRIVER_PROGRESS_H_
#define HNDP_TRAINER_DRIVER_PROGRESS_H_

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "hndp/trainer/comm.h"

namespace hndp::trainer::driver {

// "1h05m", "3m20s", "42s"; "?" when unknown.
std::string FormatDuration(double s);

// "\r[round 2/5 distill] [#####     ] 12/40 epochs  loss 0.00123  ETA 1m20s" on stderr.
class Progress {
 public:
  Progress(bool on, int total)
      : on_(on), total_(std::max(total, 1)), ranks_(TrainingComm().size()), start_(Clock::now()) {}
  // ETA from the work (images through the network) done since this bar was
  // made and the work still to do, in the same unit.
  void Update(int done_total, const std::string& what, double loss, double work_done,
              double work_left) {
    if (!on_) return;
    const double el = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = work_done > 0 ? el / work_done * work_left : -1;
    const int w = 24, fill = std::min(w, w * done_total / total_);
    // Under mpirun: the ranks and what each puts through the network.
    char ranks[64] = "";
    if (ranks_ > 1 && el > 0)
      std::snprintf(ranks, sizeof ranks, "  %d ranks, %.1f images/s each", ranks_,
                    work_done / el / ranks_);
    std::fprintf(stderr, "\r[%s] [%s%s] %d/%d epochs  loss %.5f%s  ETA %s   ", what.c_str(),
                 std::string(fill, '#').c_str(), std::string(w - fill, ' ').c_str(), done_total,
                 total_, loss, ranks, FormatDuration(eta).c_str());
    std::fflush(stderr);
  }
  void Newline() {
    if (on_) std::fprintf(stderr, "\n");
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool on_;
  int total_;
  int ranks_;
  Clock::time_point start_;
};

}  // namespace hndp::trainer::driver

#endif  // HNDP_TRAINER_DRIVER_PROGRESS_H_

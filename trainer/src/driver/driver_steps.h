// Steps the H-NDP trainer's parts share (hndp_driver.cpp: rounds and
// distillation; pretrain.cpp: trunk pretraining). Internal to the trainer.
#ifndef HNDP_TRAINER_DRIVER_DRIVER_STEPS_H_
#define HNDP_TRAINER_DRIVER_DRIVER_STEPS_H_

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hndp/trainer/comm.h"
#include "hndp/trainer/driver/hndp_driver.h"
#include "hndp/trainer/nn/network.h"

namespace hndp::trainer::driver {

// splitmix64 over a few values: independent streams per (purpose, round, region, k).
inline uint64_t Mix(uint64_t a, uint64_t b, uint64_t c = 0, uint64_t d = 0) {
  uint64_t x = a;
  for (uint64_t v : {b, c, d}) {
    x += 0x9E3779B97F4A7C15ull + v;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    x ^= x >> 31;
  }
  return x;
}

inline std::vector<float> ToFloat(const std::vector<double>& v) { return {v.begin(), v.end()}; }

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

// The image in the network's input layout (channels converted as needed).
std::vector<float> PrepareFor(const cv::Mat& img, const nn::NetworkSpec& spec);
// The images of `observations`, loaded and prepared by the rank that owns each
// (TrainingComm(), comm.h), on every rank.
std::vector<std::vector<float>> PrepareShared(const ImageSource& images,
                                              const std::vector<const Observation*>& observations,
                                              const nn::NetworkSpec& spec);

// The head's layer starts with zero weights and its bias at the mean local
// expert (its DMP goal offset and weights, or its trajectory at the vanilla
// knots, in the head's normalised units), so the first policy is the mean
// trajectory for every image. A random head on a pretrained trunk (whose
// activations grow large, classification especially) makes the DMP diverge
// by metres and the first epochs only undo that.
void StartHeadAtMeanExpert(nn::Network<float>& net, const TrainingState& s);

}  // namespace hndp::trainer::driver

#endif  // HNDP_TRAINER_DRIVER_DRIVER_STEPS_H_

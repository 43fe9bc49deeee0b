// Steps the H-NDP trainer's parts share (local_experts.cpp, distill_round.cpp,
// pretrain.cpp, image_sources.cpp, ...). Internal to the trainer.
#ifndef HNDP_TRAINER_DRIVER_DRIVER_STEPS_H_
#define HNDP_TRAINER_DRIVER_DRIVER_STEPS_H_

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hndp/splitmix64.h"
#include "hndp/trainer/dmp_fit.h"
#include "hndp/trainer/driver/hndp_driver.h"
#include "hndp/trainer/nn/network.h"

namespace hndp::trainer::driver {

// splitmix64 over a few values: independent streams per (purpose, round, region, k).
inline uint64_t Mix(uint64_t a, uint64_t b, uint64_t c = 0, uint64_t d = 0) {
  uint64_t x = a;
  for (uint64_t v : {b, c, d}) {
    uint64_t state = x + v;
    x = SplitMix64(state);
  }
  return x;
}

inline std::vector<float> ToFloat(const std::vector<double>& v) { return {v.begin(), v.end()}; }

// What observation `o` records of a simulated scene: the start joints, the
// object's position, the label.
inline void SeeScene(const Scene& scene, int dof, Observation* o) {
  o->q.assign(scene.start_q.begin(), scene.start_q.begin() + dof);
  o->has_object = true;
  o->object[0] = scene.object.x, o->object[1] = scene.object.y, o->object[2] = scene.object.z;
  o->label = scene.label;
}

// The DMP settings of the local and global policies.
DmpSettings Settings(const TrainConfig& c, int dof, int points);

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

// Observation images: simulated scenes rendered, files decoded (image_source.h),
// and both prepared in the network's input layout (driver_steps.h).
#include "hndp/trainer/driver/image_source.h"

#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "hndp/io/error.h"
#include "hndp/trainer/comm.h"
#include "hndp/trainer/image_file.h"
#include "hndp/trainer/nn/image_input.h"

#include "driver/driver_steps.h"
#include "driver/observation_rounds.h"

namespace hndp::trainer::driver {

cv::Mat SimImageSource::Load(const Observation& o) const {
  Scene scene = task_.SampleScene(Split::kTrain, o.region, o.round, o.seed);
  if (o.round == kUserDigitRound)
    return task_.RenderObservation(task_.SceneFromImage(o.image, scene.label));
  if (o.round == kRealDigitRound || o.round == kHeldOutDigitRound)
    scene = task_.RealDigitScene(scene, o.seed, o.round == kHeldOutDigitRound);
  else if (o.round >= kPretrainRound)  // the pretraining stream
    scene = task_.PretrainingScene(scene, o.object[0], o.object[1], o.seed);
  return task_.RenderObservation(scene);
}

cv::Mat FileImageSource::Load(const Observation& o) const {
  if (o.image.empty() || (sim_ && o.round == kUserDigitRound)) {
    if (!sim_) throw hndp::Error("observation of a simulated scene but no simulated task");
    return sim_->Load(o);
  }
  cv::Mat img = ReadImageFile(o.image, cv::IMREAD_UNCHANGED);
  if (img.depth() != CV_8U) throw hndp::InputError(o.image + ": not an 8-bit image");
  cv::Mat rgb;
  if (img.channels() == 3)
    cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);
  else if (img.channels() == 4)
    cv::cvtColor(img, rgb, cv::COLOR_BGRA2RGB);
  else
    rgb = img;
  return rgb;
}

std::vector<float> PrepareFor(const cv::Mat& img, const nn::NetworkSpec& spec) {
  cv::Mat m = img;
  if (spec.image_channels == 1 && img.channels() == 3) cv::cvtColor(img, m, cv::COLOR_RGB2GRAY);
  if (spec.image_channels == 3 && img.channels() == 1) cv::cvtColor(img, m, cv::COLOR_GRAY2RGB);
  return nn::PrepareImage(m.data, m.cols, m.rows, m.channels(), m.step[0], spec);
}

std::vector<std::vector<float>> PrepareShared(const ImageSource& images,
                                              const std::vector<const Observation*>& observations,
                                              const nn::NetworkSpec& spec) {
  // One thread per rank: image sources (renderers, decoders) are used by one thread today.
  const auto shared = ShareIndexed(TrainingComm(), int(observations.size()), 1, [&](int k) {
    const std::vector<float> img = PrepareFor(images.Load(*observations[k]), spec);
    std::vector<uint8_t> b(img.size() * sizeof(float));
    if (!b.empty()) std::memcpy(b.data(), img.data(), b.size());
    return b;
  });
  std::vector<std::vector<float>> out(shared.size());
  for (size_t k = 0; k < shared.size(); ++k) {
    out[k].resize(shared[k].size() / sizeof(float));
    if (!out[k].empty()) std::memcpy(out[k].data(), shared[k].data(), shared[k].size());
  }
  return out;
}

}  // namespace hndp::trainer::driver

// Where the trainer's observation images come from: the simulated task's
// renders or image files (dataset, recordings). Images are RGB or gray
// 8-bit cv::Mat in the task's native size.
#pragma once

#include <opencv2/core.hpp>

#include "hndp/trainer/driver/training_state.h"
#include "hndp/trainer/task.h"

namespace hndp::trainer::driver {

// Supplies observation images (renders simulated scenes, reads files).
class ImageSource {
 public:
  virtual ~ImageSource() = default;
  virtual cv::Mat Load(const Observation& o) const = 0;
};

// The task's render of the observation's scene (region, round, seed).
class SimImageSource : public ImageSource {
 public:
  explicit SimImageSource(const Task& task) : task_(task) {}
  cv::Mat Load(const Observation& o) const override;

 private:
  const Task& task_;
};
// Files (dataset or recording images); simulated scenes through `sim` if given.
class FileImageSource : public ImageSource {
 public:
  explicit FileImageSource(const ImageSource* sim = nullptr) : sim_(sim) {}
  cv::Mat Load(const Observation& o) const override;

 private:
  const ImageSource* sim_;
};

}  // namespace hndp::trainer::driver

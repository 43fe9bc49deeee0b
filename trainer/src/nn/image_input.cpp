#include "hndp/trainer/nn/image_input.h"

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace hndp::trainer::nn {

std::vector<float> PrepareImage(const uint8_t* data, int width, int height, int channels,
                                size_t row_bytes, const NetworkSpec& spec) {
  if (!data || width <= 0 || height <= 0)
    throw std::invalid_argument("image: empty (" + std::to_string(width) + "x" +
                                std::to_string(height) + ")");
  if (channels != spec.image_channels)
    throw std::invalid_argument("image: has " + std::to_string(channels) +
                                " channels, the network expects " +
                                std::to_string(spec.image_channels));
  if (row_bytes == 0) row_bytes = size_t(width) * channels;
  const cv::Mat src(height, width, CV_8UC(channels), const_cast<uint8_t*>(data), row_bytes);
  cv::Mat f;
  src.convertTo(f, CV_32FC(channels));  // interpolate in float, like the runtime
  cv::Mat sized = f;
  if (width != spec.image_width || height != spec.image_height)
    cv::resize(f, sized, cv::Size(spec.image_width, spec.image_height), 0, 0, cv::INTER_LINEAR);
  std::vector<float> out(size_t(spec.image_width) * spec.image_height * channels);
  for (int y = 0; y < spec.image_height; ++y) {
    const float* row = sized.ptr<float>(y);
    for (int x = 0; x < spec.image_width; ++x)
      for (int c = 0; c < channels; ++c) {
        const float p = row[x * channels + c];
        out[(size_t(y) * spec.image_width + x) * channels + c] =
            (p / 255.0f - spec.mean[c]) / spec.std[c];
      }
  }
  return out;
}

}  // namespace hndp::trainer::nn

// Our resize + normalise against cv::resize(INTER_LINEAR), the trainer's
// implementation, on random images and sizes (up and down, gray and RGB).
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "kernels/kernels.h"

namespace hk = hndp::kernels;

namespace {

struct Case {
  int sw, sh, c, dw, dh;
};
const Case kCases[] = {{640, 480, 3, 224, 224}, {100, 100, 1, 100, 100},  {57, 31, 3, 224, 224},
                       {320, 240, 1, 100, 100}, {1280, 720, 3, 224, 224}, {13, 200, 1, 100, 7},
                       {2, 2, 3, 5, 5}};
const float kMean[3] = {0.485f, 0.456f, 0.406f}, kStd[3] = {0.229f, 0.224f, 0.225f};

cv::Mat RandomImage(const Case& cs, std::mt19937& rng) {
  cv::Mat img(cs.sh, cs.sw, cs.c == 3 ? CV_8UC3 : CV_8UC1);
  std::uniform_int_distribution<int> px(0, 255);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols * cs.c; ++x) img.ptr<uint8_t>(y)[x] = uint8_t(px(rng));
  return img;
}

std::vector<float> Ours(const hk::KernelSet& k, const cv::Mat& img, const Case& cs) {
  std::vector<float> out(size_t(cs.dw) * cs.dh * cs.c);
  k.resize_normalize({img.data, img.cols, img.rows, cs.c, img.step[0]}, cs.dw, cs.dh, kMean, kStd,
                     out.data());
  return out;
}

// cv::resize on the image converted to float: the same interpolation without
// the 8-bit rounding. This is what the runtime computes (trainer: do the same).
TEST(ResizeVsOpenCv, FloatImageMatchesTo1e5) {
  std::mt19937 rng(21);
  for (const Case& cs : kCases) {
    const cv::Mat img = RandomImage(cs, rng);
    cv::Mat f, r;
    img.convertTo(f, CV_32F);
    cv::resize(f, r, cv::Size(cs.dw, cs.dh), 0, 0, cv::INTER_LINEAR);
    for (hk::Isa isa : {hk::Isa::kPortable, hk::DetectIsa()}) {
      const auto ours = Ours(hk::SelectKernels(isa), img, cs);
      std::vector<float> ref(ours.size());
      hk::ref::ResizeNormalize({img.data, img.cols, img.rows, cs.c, img.step[0]}, cs.dw, cs.dh,
                               kMean, kStd, ref.data());
      for (int y = 0; y < cs.dh; ++y)
        for (int x = 0; x < cs.dw * cs.c; ++x) {
          const int c = x % cs.c;
          const float cv_norm = (r.ptr<float>(y)[x] / 255.0f - kMean[c]) / kStd[c];
          const size_t i = size_t(y) * cs.dw * cs.c + x;
          ASSERT_NEAR(ours[i], cv_norm, 1e-5f * std::max(1.0f, std::fabs(cv_norm)))
              << hk::IsaName(isa) << " " << cs.sw << "x" << cs.sh << "->" << cs.dw << "x" << cs.dh
              << " at y " << y << " x " << x;
          ASSERT_NEAR(ref[i], cv_norm, 1e-5f * std::max(1.0f, std::fabs(cv_norm)));
        }
    }
  }
}

// cv::resize on the 8-bit image rounds to whole grey levels (11-bit fixed
// point): within one grey level of ours, never more.
TEST(ResizeVsOpenCv, EightBitImageWithinOneGreyLevel) {
  std::mt19937 rng(22);
  for (const Case& cs : kCases) {
    const cv::Mat img = RandomImage(cs, rng);
    cv::Mat r;
    cv::resize(img, r, cv::Size(cs.dw, cs.dh), 0, 0, cv::INTER_LINEAR);
    const auto ours = Ours(hk::BestKernels(), img, cs);
    for (int y = 0; y < cs.dh; ++y)
      for (int x = 0; x < cs.dw * cs.c; ++x) {
        const int c = x % cs.c;
        const float grey = (ours[size_t(y) * cs.dw * cs.c + x] * kStd[c] + kMean[c]) * 255.0f;
        ASSERT_LE(std::fabs(grey - float(r.ptr<uint8_t>(y)[x])), 1.0f)
            << cs.sw << "x" << cs.sh << "->" << cs.dw << "x" << cs.dh << " at y " << y << " x "
            << x;
      }
  }
}

}  // namespace

#include "hndp/trainer/writing/mnist_digits.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "hndp/io/error.h"
#include "hndp/trainer/writing/digit_photo.h"

namespace hndp::trainer::writing {
namespace {

constexpr std::uintmax_t kMaxFileBytes = 8u << 20;  // the largest file (0.json) is 2.3 MB

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw hndp::InputError(path + ": " + why);
}

// {"data": [v, v, ...]}: 784 grey values in 0..1 per digit, row by row.
std::vector<cv::Mat> ReadDigitFile(const std::string& path, int expected) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec)
    Fail(path, "MNIST digits missing (cache " + std::filesystem::path(path).parent_path().string() +
                   "): run tools/bootstrap");
  if (bytes > kMaxFileBytes)
    Fail(path, std::to_string(bytes) + " bytes, more than an MNIST digit file can hold");
  std::ifstream in(path, std::ios::binary);
  std::string text(bytes, '\0');
  if (!in.read(text.data(), std::streamsize(bytes))) Fail(path, "cannot read");
  const char* p = text.data();
  const char* const end = p + text.size();
  auto skip_space = [&] {
    while (p < end && (*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t')) ++p;
  };
  auto expect = [&](const std::string& token) {
    skip_space();
    if (std::string_view(p, std::min<size_t>(token.size(), size_t(end - p))) != token)
      Fail(path, "not an MNIST digit file: expected '" + token + "' at byte " +
                     std::to_string(p - text.data()));
    p += token.size();
  };
  expect("{");
  expect("\"data\"");
  expect(":");
  expect("[");
  std::vector<uint8_t> grey;
  grey.reserve(size_t(expected) * kMnistSide * kMnistSide);
  for (;;) {
    skip_space();
    double v = 0;
    const auto r = std::from_chars(p, end, v);
    if (r.ec != std::errc())
      Fail(path, "expected a number at byte " + std::to_string(p - text.data()));
    if (!(v >= 0 && v <= 1))
      Fail(path, "value " + std::string(p, r.ptr) + " at byte " + std::to_string(p - text.data()) +
                     " is outside 0..1");
    if (grey.size() == size_t(expected) * kMnistSide * kMnistSide)
      Fail(path, "more than " + std::to_string(expected) + " digits");
    grey.push_back(uint8_t(std::lround(v * 255)));
    p = r.ptr;
    skip_space();
    if (p < end && *p == ',') {
      ++p;
      continue;
    }
    break;
  }
  expect("]");
  expect("}");
  skip_space();
  if (p != end) Fail(path, "text after the digits at byte " + std::to_string(p - text.data()));
  const size_t per = kMnistSide * kMnistSide;
  if (grey.size() != size_t(expected) * per)
    Fail(path, std::to_string(grey.size()) + " values, expected " + std::to_string(expected) +
                   " digits of " + std::to_string(per) + " (mnist 1.1.0)");
  std::vector<cv::Mat> images;
  for (int k = 0; k < expected; ++k)
    images.push_back(cv::Mat(kMnistSide, kMnistSide, CV_8UC1, grey.data() + k * per).clone());
  return images;
}

}  // namespace

std::string DataCacheDir() {
  if (const char* d = std::getenv("HNDP_DATA_CACHE"); d && *d) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/hndp";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/hndp";
  throw hndp::InputError("no data cache: set HNDP_DATA_CACHE (or HOME) and run tools/bootstrap");
}

std::string MnistCacheDir() { return DataCacheDir() + "/" + kMnistFolder; }

MnistDigits LoadMnistDigits(const std::string& dir) {
  MnistDigits m;
  for (int d = 0; d < 10; ++d)
    m.images[d] = ReadDigitFile(dir + "/" + std::to_string(d) + ".json", kMnistCount[d]);
  return m;
}

const MnistDigits& CachedMnistDigits() {
  static const MnistDigits digits = LoadMnistDigits(MnistCacheDir());
  return digits;
}

cv::Mat MnistPhoto(const cv::Mat& digit) {
  cv::Mat photo;
  cv::resize(digit, photo, cv::Size(kDigitImageSize, kDigitImageSize), 0, 0, cv::INTER_LINEAR);
  return photo;
}

cv::Mat MnistObservation(const cv::Mat& digit) {
  return DigitObservationFromImage(MnistPhoto(digit));
}

}  // namespace hndp::trainer::writing

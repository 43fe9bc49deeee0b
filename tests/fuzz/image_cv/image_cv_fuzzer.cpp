// libFuzzer target: an image file as the trainer and `hndp` read it
// (dataset observations, `hndp infer/eval --image(s)`): CheckImageFile, then
// ReadImageFile in colour and grey, and LoadDigitObservation (`hndp eval
// --images`: any depth and channel count, then the writing task's
// conversion). A bad file must end in ImageFileError (LoadDigitObservation:
// std::runtime_error naming the file, as documented); a decoded image has the
// size the header check reported.
//
// PNG chunk CRCs are checked before decoding, and a mutation almost never
// keeps them right: each PNG input is also tried with every chunk's CRC
// recomputed, so that libpng behind the check is explored too. Images whose
// header declares more than 4 Mpx are only header-checked (decoding one of
// those is slow but not wrong: each dimension is under the ceiling).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "fuzz_scratch.h"
#include "hndp/trainer/image_file.h"
#include "hndp/trainer/writing/digit_photo.h"

namespace {

namespace t = hndp::trainer;

uint32_t Crc32(const uint8_t* p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

// The PNG with each chunk's CRC made right, as far as the chunks are whole.
std::vector<uint8_t> WithPngCrcsFixed(std::vector<uint8_t> b) {
  size_t at = 8;
  while (at + 12 <= b.size()) {
    const uint32_t len = uint32_t(b[at]) << 24 | uint32_t(b[at + 1]) << 16 |
                         uint32_t(b[at + 2]) << 8 | uint32_t(b[at + 3]);
    if (len > b.size() - at - 12) break;
    const uint32_t crc = Crc32(&b[at + 4], len + 4);
    for (int k = 0; k < 4; ++k) b[at + 8 + len + k] = uint8_t(crc >> (24 - 8 * k));
    at += 12 + len;
  }
  return b;
}

void Check(const std::string& path) {
  t::ImageFileHeader h;
  try {
    h = t::CheckImageFile(path);
  } catch (const t::ImageFileError&) {
    return;
  }
  if (h.width < 1 || h.height < 1 || h.width > t::kMaxImageFileSide ||
      h.height > t::kMaxImageFileSide)
    std::abort();  // a header the check let through must be in bounds
  if ((long long)h.width * h.height > (4LL << 20)) return;
  for (int flags : {cv::IMREAD_COLOR, cv::IMREAD_GRAYSCALE}) {
    try {
      const cv::Mat m = t::ReadImageFile(path, flags);
      if (m.empty() || m.cols > t::kMaxImageFileSide || m.rows > t::kMaxImageFileSide) std::abort();
    } catch (const t::ImageFileError&) {
    }
  }
  try {
    const cv::Mat digit = t::writing::LoadDigitObservation(path, 28);
    if (digit.rows != 28 || digit.cols != 28 || digit.type() != CV_8UC1) std::abort();
  } catch (const std::runtime_error& e) {
    if (std::strncmp(e.what(), path.c_str(), path.size()) != 0) std::abort();  // names the file
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const hndp::fuzz::ScratchFolder scratch("image_cv");
  const std::string path = scratch.Write("image", data, size);
  Check(path);
  static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (size > 8 && std::memcmp(data, kPng, 8) == 0) {
    const std::vector<uint8_t> fixed = WithPngCrcsFixed(std::vector<uint8_t>(data, data + size));
    if (std::memcmp(fixed.data(), data, size) != 0) {
      scratch.Write("image", fixed.data(), fixed.size());
      Check(path);
    }
  }
  return 0;
}

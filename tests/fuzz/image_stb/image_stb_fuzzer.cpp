// libFuzzer target: a camera image file as the controller reads it
// (`hndp-run --image`, `hndp replay`): deploy::LoadImageFile (stb_image) into
// 1 and 3 channels. A bad file must return false with one line naming the
// file; an image accepted has its pixels, width x height x channels.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_scratch.h"
#include "hndp/deploy/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const hndp::fuzz::ScratchFolder scratch("image_stb");
  const std::string path = scratch.Write("image", data, size);
  for (int channels : {1, 3}) {
    hndp::deploy::Image image;
    std::string error;
    if (!hndp::deploy::LoadImageFile(path, channels, &image, &error)) {
      if (error.rfind(path + ": ", 0) != 0 || error.find('\n') != std::string::npos) std::abort();
      continue;
    }
    if (image.width < 1 || image.height < 1 || image.channels != channels ||
        image.pixels.size() != size_t(image.width) * size_t(image.height) * size_t(channels))
      std::abort();
  }
  return 0;
}

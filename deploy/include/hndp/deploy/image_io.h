// Camera images for the controller: decode a PNG/JPEG file (stb_image, in
// every build), grab one frame from a V4L2 camera (through OpenCV, in a
// plugin loaded only when asked for; absent in HNDP_RUNTIME_ONLY builds), and
// encode the exact pixels as PNG for the recording (lossless, so replay sees
// what the policy saw).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hndp/policy.h"

namespace hndp::deploy {

struct Image {
  int width = 0, height = 0, channels = 0;  // channels 1 (gray) or 3 (RGB, R first)
  std::vector<uint8_t> pixels;              // tightly packed rows
  ImageView view() const {
    ImageView v;
    v.data = pixels.data();
    v.width = width;
    v.height = height;
    v.channels = channels;
    return v;
  }
};

// Decodes `path` into `channels` (1 or 3) channels, converting gray <-> RGB as needed.
// false + `error` ("scene.png: cannot decode: ...") on failure.
bool LoadImageFile(const std::string& path, int channels, Image* out, std::string* error);

// One frame from a camera ("/dev/video0" or an index "0") via the plugin
// libhndp_camera_opencv.so. False with a clear message when this build has
// no camera support (HNDP_RUNTIME_ONLY).
bool GrabCameraFrame(const std::string& device, int channels, Image* out, std::string* error);

// PNG bytes of `image` (8-bit, 1 or 3 channels).
bool EncodePng(const Image& image, std::vector<uint8_t>* png, std::string* error);

// The file decoder: "stb_image".
const char* ImageBackendName();

}  // namespace hndp::deploy

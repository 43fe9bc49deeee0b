// Camera plugin for hndp-run (libhndp_camera_opencv.so): one frame from a
// V4L2 camera through OpenCV's videoio. A separate module that hndp-run
// loads with dlopen() only when --camera is given, so the controller binary
// itself never pays OpenCV's start-up cost (~1-2 s of loading 240 shared
// libraries) and never needs OpenCV installed to run from image files.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>

extern "C" {

// Grabs one frame as `channels` (1 gray, 3 RGB) 8-bit channels, tightly
// packed; *pixels is malloc'ed (free with hndp_camera_free). 0 on success,
// else -1 with a message in `error`.
__attribute__((visibility("default"))) int hndp_camera_grab(const char* device, int channels,
                                                            int* width, int* height,
                                                            unsigned char** pixels, char* error,
                                                            int error_size) {
  try {
    const std::string dev = device;
    cv::VideoCapture cap;
    const bool is_index = !dev.empty() && dev.find_first_not_of("0123456789") == std::string::npos;
    const bool opened =
        is_index ? cap.open(std::atoi(dev.c_str()), cv::CAP_V4L2) : cap.open(dev, cv::CAP_V4L2);
    if (!opened || !cap.isOpened()) {
      std::snprintf(error, size_t(error_size), "camera %s: cannot open (V4L2)", device);
      return -1;
    }
    cv::Mat frame;
    // Many webcams deliver dark frames while auto exposure settles.
    for (int i = 0; i < 5; ++i) cap.read(frame);
    if (frame.empty() || frame.depth() != CV_8U) {
      std::snprintf(error, size_t(error_size), "camera %s: no 8-bit frame", device);
      return -1;
    }
    cv::Mat out;
    const int n = frame.channels();
    if (channels == 1)
      n == 1 ? void(out = frame)
             : cv::cvtColor(frame, out, n == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    else
      n == 1 ? cv::cvtColor(frame, out, cv::COLOR_GRAY2RGB)
             : cv::cvtColor(frame, out, n == 4 ? cv::COLOR_BGRA2RGB : cv::COLOR_BGR2RGB);
    const size_t row = size_t(out.cols) * size_t(channels);
    *pixels = static_cast<unsigned char*>(std::malloc(row * size_t(out.rows)));
    if (!*pixels) {
      std::snprintf(error, size_t(error_size), "camera %s: out of memory", device);
      return -1;
    }
    for (int y = 0; y < out.rows; ++y) std::memcpy(*pixels + row * size_t(y), out.ptr(y), row);
    *width = out.cols;
    *height = out.rows;
    return 0;
  } catch (const std::exception& e) {
    std::snprintf(error, size_t(error_size), "camera %s: %s", device, e.what());
    return -1;
  }
}

__attribute__((visibility("default"))) void hndp_camera_free(unsigned char* pixels) {
  std::free(pixels);
}

}  // extern "C"

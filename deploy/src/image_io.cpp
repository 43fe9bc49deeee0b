#include "hndp/deploy/image_io.h"

#include <dlfcn.h>

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>
#include <cstring>

#include "hndp/deploy/program_dir.h"

namespace hndp::deploy {
namespace {

// Entry points of libhndp_camera_opencv.so (camera_opencv.cpp).
using GrabFn = int (*)(const char*, int, int*, int*, unsigned char**, char*, int);
using FreeFn = void (*)(unsigned char*);

}  // namespace

const char* ImageBackendName() { return "stb_image"; }

bool LoadImageFile(const std::string& path, int channels, Image* out, std::string* error) {
  if (channels != 1 && channels != 3) {
    *error = path + ": the model wants " + std::to_string(channels) +
             " channels (only 1 or 3 supported)";
    return false;
  }
  // stb_image in every build (not OpenCV): the same file decodes to the same
  // pixels on every controller, whichever way hndp-run was built.
  int w = 0, h = 0, n = 0;
  stbi_uc* data = stbi_load(path.c_str(), &w, &h, &n, channels);
  if (!data) {
    *error =
        path + ": cannot read or decode the image (PNG/JPEG expected): " + stbi_failure_reason();
    return false;
  }
  out->width = w;
  out->height = h;
  out->channels = channels;
  out->pixels.assign(data, data + size_t(w) * size_t(h) * size_t(channels));
  stbi_image_free(data);
  return true;
}

bool GrabCameraFrame(const std::string& device, int channels, Image* out, std::string* error) {
  // The OpenCV camera plugin, loaded only now: next to the executable (build
  // tree) or in <prefix>/lib/hndp (installed).
  const std::string dir = ProgramDir();
  void* lib = nullptr;
  std::string tried;
  for (const std::string& p :
       {dir + "/libhndp_camera_opencv.so", dir + "/../lib/hndp/libhndp_camera_opencv.so"}) {
    lib = ::dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (lib) break;
    tried += (tried.empty() ? "" : ", ") + p;
  }
  if (!lib) {
    *error =
        "camera " + device +
        ": no camera support in this build (libhndp_camera_opencv.so not found: built only with "
        "OpenCV, not with HNDP_RUNTIME_ONLY); pass --image FILE";
    return false;
  }
  auto grab = reinterpret_cast<GrabFn>(::dlsym(lib, "hndp_camera_grab"));
  auto release = reinterpret_cast<FreeFn>(::dlsym(lib, "hndp_camera_free"));
  if (!grab || !release) {
    *error = "camera plugin: missing hndp_camera_grab/hndp_camera_free";
    return false;
  }
  char msg[256] = {};
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  if (grab(device.c_str(), channels, &w, &h, &pixels, msg, int(sizeof msg)) != 0) {
    *error = msg;
    return false;
  }
  out->width = w;
  out->height = h;
  out->channels = channels;
  out->pixels.assign(pixels, pixels + size_t(w) * size_t(h) * size_t(channels));
  release(pixels);
  return true;  // the plugin stays loaded (OpenCV does not like being unloaded)
}

bool EncodePng(const Image& image, std::vector<uint8_t>* png, std::string* error) {
  png->clear();
  auto sink = [](void* ctx, void* data, int size) {
    auto* v = static_cast<std::vector<uint8_t>*>(ctx);
    v->insert(v->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
  };
  const int ok = stbi_write_png_to_func(sink, png, image.width, image.height, image.channels,
                                        image.pixels.data(), image.width * image.channels);
  if (!ok || png->empty()) {
    *error = "cannot encode the image as PNG";
    return false;
  }
  return true;
}

}  // namespace hndp::deploy

#include "egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>

#include "hndp/rl/frames.h"

namespace hndp::rl {
namespace {

std::string EglError(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", unsigned(eglGetError()));
  return std::string("frames: no headless OpenGL: ") + what + " failed (EGL error " + code +
         "); Mesa's EGL and software rasteriser (libegl-mesa0, libgl1-mesa-dri, tools/bootstrap) "
         "provide one";
}

// One display for the process, initialised once and never terminated (EGL
// terminates a display for every user at once).
EGLDisplay Display() {
  static std::once_flag once;
  static EGLDisplay display = EGL_NO_DISPLAY;
  static std::string failure;
  std::call_once(once, [] {
    const char* extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (extensions && std::strstr(extensions, "EGL_MESA_platform_surfaceless") &&
        get_platform_display) {
      display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    }
    if (display == EGL_NO_DISPLAY) display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (display == EGL_NO_DISPLAY) {
      failure = EglError("eglGetDisplay");
      return;
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) {
      failure = EglError("eglInitialize");
      display = EGL_NO_DISPLAY;
    }
  });
  if (display == EGL_NO_DISPLAY) throw FrameError(failure);
  return display;
}

}  // namespace

EglContext::EglContext() {
  EGLDisplay display = Display();
  const EGLint attributes[] = {EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_ALPHA_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_STENCIL_SIZE,
                               8,
                               EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,  // EGL_WINDOW_BIT by default
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint found = 0;
  if (!eglChooseConfig(display, attributes, &config, 1, &found) || found < 1) {
    throw FrameError(EglError("eglChooseConfig (RGBA8, depth 24, desktop OpenGL)"));
  }
  if (!eglBindAPI(EGL_OPENGL_API)) throw FrameError(EglError("eglBindAPI(OpenGL)"));
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) throw FrameError(EglError("eglCreateContext"));
  display_ = display;
  context_ = context;
  MakeCurrent();
}

EglContext::~EglContext() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
}

void EglContext::MakeCurrent() {
  // No surface: MuJoCo renders into its own offscreen framebuffer.
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
    throw FrameError(EglError("eglMakeCurrent (surfaceless)"));
  }
}

}  // namespace hndp::rl

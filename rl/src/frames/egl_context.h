// A headless OpenGL context: EGL without a window (Mesa's surfaceless
// platform where there is one, else the default display), the kind MuJoCo's
// offscreen renderer needs.
#ifndef HNDP_RL_SRC_FRAMES_EGL_CONTEXT_H_
#define HNDP_RL_SRC_FRAMES_EGL_CONTEXT_H_

namespace hndp::rl {

class EglContext {
 public:
  // Throws FrameError saying what failed (no display, no config, no context).
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes the context current on this thread.
  void MakeCurrent();

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
};

}  // namespace hndp::rl

#endif  // HNDP_RL_SRC_FRAMES_EGL_CONTEXT_H_

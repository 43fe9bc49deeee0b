#include <mujoco/mujoco.h>

#include <algorithm>
#include <string>

#include "egl_context.h"
#include "hndp/rl/frames.h"

namespace hndp::rl {

struct FrameRenderer::Impl {
  const JacoEnv& env;
  FrameOptions options;
  EglContext gl;
  mjvScene scene;
  mjvCamera camera;
  mjvOption visual;
  mjrContext context;

  Impl(const JacoEnv& e, const FrameOptions& o) : env(e), options(o) {
    const mjModel* m = env.model();
    const int camera_id = mj_name2id(m, mjOBJ_CAMERA, options.camera.c_str());
    if (camera_id < 0) {
      throw FrameError("frames: the " + env.spec().task + " scene has no camera '" +
                       options.camera + "'");
    }
    if (options.width < 1 || options.height < 1 || options.width > m->vis.global.offwidth ||
        options.height > m->vis.global.offheight) {
      throw FrameError("frames: " + std::to_string(options.width) + "x" +
                       std::to_string(options.height) + " does not fit the scene's " +
                       std::to_string(m->vis.global.offwidth) + "x" +
                       std::to_string(m->vis.global.offheight) + " offscreen buffer");
    }
    mjv_defaultScene(&scene);
    mjv_defaultCamera(&camera);
    mjv_defaultOption(&visual);
    mjr_defaultContext(&context);
    camera.type = mjCAMERA_FIXED;
    camera.fixedcamid = camera_id;
    mjv_makeScene(m, &scene, 2000);
    mjr_makeContext(m, &context, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &context);
    if (context.currentBuffer != mjFB_OFFSCREEN) {
      mjr_freeContext(&context);
      mjv_freeScene(&scene);
      throw FrameError("frames: MuJoCo's offscreen framebuffer is not available");
    }
  }

  ~Impl() {
    gl.MakeCurrent();
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
  }
};

FrameRenderer::FrameRenderer(const JacoEnv& env, const FrameOptions& options)
    : impl_(std::make_unique<Impl>(env, options)) {}

FrameRenderer::~FrameRenderer() = default;

Frame FrameRenderer::Render() {
  Impl& r = *impl_;
  r.gl.MakeCurrent();
  const mjrRect viewport = {0, 0, r.options.width, r.options.height};
  // mjv_updateScene only reads the simulation; its C signature is not const.
  mjv_updateScene(r.env.model(), const_cast<mjData*>(r.env.data()), &r.visual, nullptr, &r.camera,
                  mjCAT_ALL, &r.scene);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  mjr_render(viewport, &r.scene, &r.context);
  Frame frame;
  frame.width = r.options.width;
  frame.height = r.options.height;
  std::vector<uint8_t> bottom_up(size_t(frame.width) * size_t(frame.height) * 3);
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &r.context);
  // OpenGL's rows run bottom to top.
  frame.rgb.resize(bottom_up.size());
  const size_t row = size_t(frame.width) * 3;
  for (int y = 0; y < frame.height; ++y) {
    std::copy_n(bottom_up.data() + size_t(frame.height - 1 - y) * row, row,
                frame.rgb.data() + size_t(y) * row);
  }
  return frame;
}

}  // namespace hndp::rl

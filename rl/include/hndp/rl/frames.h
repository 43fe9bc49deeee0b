// Frames of an episode (docs/RL.md, "Frames"): MuJoCo's own renderer, off
// screen, in a headless OpenGL context (EGL on Mesa's software rasteriser
// when there is no GPU), from the scene's fixed camera, written as PNG so a
// person can see the throw.
#ifndef HNDP_RL_FRAMES_H_
#define HNDP_RL_FRAMES_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "hndp/rl/jaco_env.h"

namespace hndp::rl {

// No headless OpenGL context, a camera the scene lacks, a size its offscreen
// buffer cannot hold, a file that cannot be written.
struct FrameError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// 8-bit RGB, rows top to bottom.
struct Frame {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
};

struct FrameOptions {
  int width = 640, height = 480;  // at most the scene's offscreen buffer (1280 x 960)
  std::string camera = "overview";
};

class FrameRenderer {
 public:
  // Renders `env`'s scene; the environment must outlive the renderer.
  explicit FrameRenderer(const JacoEnv& env, const FrameOptions& options = {});
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  // The scene as the environment's simulation has it now. The same state
  // gives the same pixels.
  Frame Render();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes `frame` as PNG (atomically: a reader never sees half a file).
void WritePng(const Frame& frame, const std::string& path);

// The frames side by side, `columns` a row, in order (a contact sheet).
Frame ContactSheet(const std::vector<Frame>& frames, int columns);

// A policy for RecordEpisode: the observation in, the action out.
using EpisodePolicy =
    std::function<void(std::span<const double> observation, std::span<double> action)>;

struct RecordedEpisode {
  std::vector<std::string> files;  // frame_000.png (the start) .. frame_050.png, sheet.png
  double episode_return = 0;
  bool success = false;  // the task's criterion at the last step
};

// Runs one episode of `env` from `context` with `policy`, renders the start
// and every step into `dir` (which must exist) and a contact sheet of every
// `sheet_every`-th frame.
RecordedEpisode RecordEpisode(JacoEnv& env, std::span<const double> context,
                              const EpisodePolicy& policy, const std::string& dir,
                              const FrameOptions& options = {}, int sheet_every = 5);

}  // namespace hndp::rl

#endif  // HNDP_RL_FRAMES_H_

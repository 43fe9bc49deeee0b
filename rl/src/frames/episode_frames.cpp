#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <string>

#include "hndp/rl/frames.h"
#include "hndp/trainer/atomic_file.h"

namespace hndp::rl {

void WritePng(const Frame& frame, const std::string& path) {
  if (frame.width < 1 || frame.height < 1 ||
      frame.rgb.size() != size_t(frame.width) * size_t(frame.height) * 3) {
    throw FrameError("frames: " + path + ": the frame has no pixels or the wrong number");
  }
  // OpenCV wants BGR.
  cv::Mat rgb(frame.height, frame.width, CV_8UC3, const_cast<uint8_t*>(frame.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", bgr, png))
    throw FrameError("frames: " + path + ": PNG encoding failed");
  try {
    trainer::WriteFileAtomically(path, std::string(png.begin(), png.end()));
  } catch (const std::exception& e) {
    throw FrameError(std::string("frames: ") + e.what());
  }
}

Frame ContactSheet(const std::vector<Frame>& frames, int columns) {
  if (frames.empty() || columns < 1) throw FrameError("frames: a contact sheet needs frames");
  const int w = frames[0].width, h = frames[0].height;
  for (const Frame& f : frames) {
    if (f.width != w || f.height != h) throw FrameError("frames: contact sheet of mixed sizes");
  }
  columns = std::min(columns, int(frames.size()));
  const int rows = (int(frames.size()) + columns - 1) / columns;
  Frame sheet;
  sheet.width = w * columns;
  sheet.height = h * rows;
  sheet.rgb.assign(size_t(sheet.width) * size_t(sheet.height) * 3, 255);
  for (size_t i = 0; i < frames.size(); ++i) {
    const int x0 = int(i) % columns * w, y0 = int(i) / columns * h;
    for (int y = 0; y < h; ++y) {
      std::copy_n(frames[i].rgb.data() + size_t(y) * size_t(w) * 3, size_t(w) * 3,
                  sheet.rgb.data() + (size_t(y0 + y) * size_t(sheet.width) + size_t(x0)) * 3);
    }
  }
  return sheet;
}

RecordedEpisode RecordEpisode(JacoEnv& env, std::span<const double> context,
                              const EpisodePolicy& policy, const std::string& dir,
                              const FrameOptions& options, int sheet_every) {
  if (sheet_every < 1) throw FrameError("frames: sheet_every must be at least 1");
  FrameRenderer renderer(env, options);
  const EnvSpec& spec = env.spec();
  std::vector<double> observation(size_t(spec.observation_size)), action(size_t(spec.action_size));
  env.Reset(context, observation);
  RecordedEpisode episode;
  std::vector<Frame> sheet;
  auto keep = [&](int step) {
    Frame frame = renderer.Render();
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%03d.png", step);
    episode.files.push_back(dir + name);
    WritePng(frame, episode.files.back());
    if (step % sheet_every == 0) sheet.push_back(std::move(frame));
  };
  keep(0);
  for (int step = 1; step <= spec.episode_steps; ++step) {
    std::fill(action.begin(), action.end(), 0.0);
    policy(observation, action);
    const StepResult r = env.Step(action, observation);
    episode.episode_return += r.reward;
    episode.success = r.success;
    keep(step);
  }
  episode.files.push_back(dir + "/sheet.png");
  WritePng(ContactSheet(sheet, 6), episode.files.back());
  return episode;
}

}  // namespace hndp::rl

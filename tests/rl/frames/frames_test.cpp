// Frames: MuJoCo's renderer headless; the pixels show where the bodies are.
#include "hndp/rl/frames.h"

#include <mujoco/mujoco.h>

#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hndp/rl/jaco_env.h"
#include "scratch_dir.h"

namespace hndp::rl {
namespace {

void PlaceCube(JacoEnv& env, const std::array<double, 3>& p) {
  const mjModel* m = env.model();
  double* q = env.data()->qpos + m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "cube")];
  q[0] = p[0];
  q[1] = p[1];
  q[2] = p[2];
  env.Score();  // recomputes the kinematics
}

// Where the scene's fixed camera sees world point p [pixels from the top
// left]: the pinhole model of MuJoCo's camera (looking along its -z, y up,
// vertical field of view fovy).
std::array<double, 2> Project(const JacoEnv& env, const std::array<double, 3>& p, int w, int h) {
  const mjModel* m = env.model();
  const int cam = mj_name2id(m, mjOBJ_CAMERA, "overview");
  const double* c = env.data()->cam_xpos + 3 * cam;
  const double* R = env.data()->cam_xmat + 9 * cam;
  double local[3];
  for (int i = 0; i < 3; ++i) {
    local[i] = R[0 + i] * (p[0] - c[0]) + R[3 + i] * (p[1] - c[1]) + R[6 + i] * (p[2] - c[2]);
  }
  const double f = 0.5 * h / std::tan(0.5 * m->cam_fovy[cam] * M_PI / 180);
  return {0.5 * w + f * local[0] / -local[2], 0.5 * h - f * local[1] / -local[2]};
}

// The centroid of the red (cube) pixels.
std::array<double, 2> RedCentroid(const Frame& f, int* count) {
  double sx = 0, sy = 0;
  int n = 0;
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const uint8_t* p = f.rgb.data() + (size_t(y) * size_t(f.width) + size_t(x)) * 3;
      if (p[0] > 120 && p[1] < 60 && p[2] < 60) {
        sx += x;
        sy += y;
        ++n;
      }
    }
  }
  *count = n;
  return {n ? sx / n : -1, n ? sy / n : -1};
}

TEST(RlFrames, SameStateSameBytes) {
  auto env = MakeJacoEnv("throw", 1);
  std::vector<double> obs(25);
  env->Reset(std::vector<double>{0.2}, obs);
  FrameOptions small;
  small.width = 320;
  small.height = 240;
  FrameRenderer a(*env, small);
  const Frame first = a.Render();
  ASSERT_EQ(first.width, 320);
  ASSERT_EQ(first.rgb.size(), 320u * 240 * 3);
  EXPECT_EQ(a.Render().rgb, first.rgb);
  FrameRenderer b(*env, small);
  EXPECT_EQ(b.Render().rgb, first.rgb);
  // Not a blank image: the sky, the floor and the blue box are all in it.
  int blue = 0;
  for (size_t i = 0; i < first.rgb.size(); i += 3) {
    blue += first.rgb[i + 2] > 150 && first.rgb[i] < 80 && first.rgb[i + 1] < 120;
  }
  EXPECT_GT(blue, 500);
}

TEST(RlFrames, CubeIsDrawnWhereItsBodyIs) {
  auto env = MakeJacoEnv("pick", 1);
  std::vector<double> obs(23);
  env->Reset(std::vector<double>{0.6, 0.2}, obs);
  FrameRenderer renderer(*env);
  const int w = 640, h = 480;
  // Away from the arm, on the floor and in the air.
  for (const std::array<double, 3> p :
       {std::array<double, 3>{0.3, -0.3, 0.025}, {0.9, -0.2, 0.4}, {0.5, -0.5, 0.2}}) {
    PlaceCube(*env, p);
    int pixels = 0;
    const auto seen = RedCentroid(renderer.Render(), &pixels);
    const auto expected = Project(*env, p, w, h);
    EXPECT_GT(pixels, 50);
    EXPECT_NEAR(seen[0], expected[0], 3.0) << p[0] << " " << p[1] << " " << p[2];
    EXPECT_NEAR(seen[1], expected[1], 3.0) << p[0] << " " << p[1] << " " << p[2];
  }
}

TEST(RlFrames, PngHoldsTheFrame) {
  test::ScratchDir dir("rl_frames");
  Frame f;
  f.width = 3;
  f.height = 2;
  f.rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30, 40, 50, 60, 70, 80, 90};
  WritePng(f, dir / "f.png");
  const cv::Mat back = cv::imread(dir / "f.png", cv::IMREAD_COLOR);
  ASSERT_EQ(back.cols, 3);
  ASSERT_EQ(back.rows, 2);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 3; ++x) {
      const cv::Vec3b bgr = back.at<cv::Vec3b>(y, x);
      const uint8_t* rgb = f.rgb.data() + (y * 3 + x) * 3;
      EXPECT_EQ(bgr[2], rgb[0]);
      EXPECT_EQ(bgr[1], rgb[1]);
      EXPECT_EQ(bgr[0], rgb[2]);
    }
  }
  // Only the file: the atomic writer's temporary is gone.
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);
}

TEST(RlFrames, ContactSheetTilesFramesInOrder) {
  std::vector<Frame> frames(3);
  for (int i = 0; i < 3; ++i) {
    frames[size_t(i)].width = 2;
    frames[size_t(i)].height = 1;
    frames[size_t(i)].rgb.assign(6, uint8_t(10 * (i + 1)));
  }
  const Frame sheet = ContactSheet(frames, 2);
  ASSERT_EQ(sheet.width, 4);
  ASSERT_EQ(sheet.height, 2);
  const std::vector<uint8_t> expected = {10, 10, 10, 10, 10, 10, 20,  20,  20,  20,  20,  20,
                                         30, 30, 30, 30, 30, 30, 255, 255, 255, 255, 255, 255};
  EXPECT_EQ(sheet.rgb, expected);
}

TEST(RlFrames, RecordingAnEpisodeDoesNotChangeIt) {
  test::ScratchDir dir("rl_episode");
  FrameOptions small;
  small.width = 160;
  small.height = 120;
  auto policy = [](std::span<const double>, std::span<double> a) {
    for (size_t i = 0; i < a.size(); ++i) a[i] = i % 2 ? 0.5 : -0.3;
  };
  auto env = MakeJacoEnv("catch", 4);
  const std::vector<double> context = {0.0, 1.6};
  const RecordedEpisode rec = RecordEpisode(*env, context, policy, dir.path(), small, 10);
  ASSERT_EQ(rec.files.size(), 52u);
  EXPECT_EQ(rec.files.front(), dir / "frame_000.png");
  EXPECT_EQ(rec.files[50], dir / "frame_050.png");
  EXPECT_EQ(rec.files.back(), dir / "sheet.png");
  for (const std::string& f : rec.files) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  const cv::Mat sheet = cv::imread(dir / "sheet.png");
  EXPECT_EQ(sheet.cols, 6 * 160);  // frames 0, 10, .., 50
  EXPECT_EQ(sheet.rows, 120);
  // The same episode without frames: the same return, the same last state.
  auto plain = MakeJacoEnv("catch", 4);
  std::vector<double> obs(23), action(7);
  plain->Reset(context, obs);
  double ret = 0;
  for (int t = 0; t < 50; ++t) {
    policy(obs, action);
    ret += plain->Step(action, obs).reward;
  }
  EXPECT_EQ(rec.episode_return, ret);
  std::vector<double> last(23);
  env->Observe(last);
  EXPECT_EQ(last, obs);
}

TEST(RlFrames, BadOptionsAreNamed) {
  auto env = MakeJacoEnv("pick", 1);
  FrameOptions o;
  o.camera = "top";
  try {
    FrameRenderer r(*env, o);
    FAIL();
  } catch (const FrameError& e) {
    EXPECT_STREQ(e.what(), "frames: the pick scene has no camera 'top'");
  }
  o.camera = "overview";
  o.width = 2000;
  try {
    FrameRenderer r(*env, o);
    FAIL();
  } catch (const FrameError& e) {
    EXPECT_STREQ(e.what(), "frames: 2000x480 does not fit the scene's 1280x960 offscreen buffer");
  }
}

}  // namespace
}  // namespace hndp::rl

// Digit writing (paper §IV-A, appendix "Writing"; docs/WRITING.md): a marker in
// the Panda's hand, a whiteboard in front of it, a 100 x 100 MNIST-like image
// of the digit to write. Regions are digits: train = the 10 template images
// (the demonstrator's own digits), test = 10 held-out images from the
// handwriting generator. The judge reads the pen-down path of the executed
// trajectory with a recogniser trained on generator images only.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "hndp/constants.h"
#include "hndp/kinematics.h"
#include "hndp/trainer/rng.h"
#include "hndp/trainer/tabletop.h"
#include "hndp/trainer/task.h"
#include "hndp/trainer/trajectory_check.h"
#include "hndp/trainer/writing/digit_image.h"
#include "hndp/trainer/writing/digit_photo.h"
#include "hndp/trainer/writing/digit_recogniser.h"
#include "hndp/trainer/writing/digit_strokes.h"
#include "hndp/trainer/writing/handwriting.h"
#include "hndp/trainer/writing/mnist_digits.h"
#include "hndp/trainer/writing/pen_writing.h"

namespace hndp::trainer {
namespace {

using namespace writing;  // NOLINT: this file is the writing task

// Judge thresholds.
constexpr double kMinInk = 0.03;        // [m] drawn line length
constexpr double kMinDrawnSize = 0.04;  // [m] taller or wider than this
// A clear digit: linear score, lead over the runner-up, and not unlike the
// generator's images of that digit (novelty; see digit_recogniser.h). On
// 3000 held-out generator images these reject 0.3 % of correctly classified
// digits, and 39 of 50 random scribbles (docs/WRITING.md).
constexpr double kMinScore = 0.35;
constexpr double kMinMargin = 0.20;
constexpr double kMaxNovelty = 3.0;
constexpr double kMinArmClearance = 0.04;  // [m] arm above the table
// StreamSeed(kTaskTest, i) for i < kTestWriters: the nominal held-out images.
constexpr std::uint64_t kTestWriters = 10;

std::string Format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

// The observation nuisance of a photographed digit (the paper photographs
// the board and converts to MNIST-like images): small shift, scale and
// rotation, gain, blur and sensor noise. Stored in Scene::extra["image"].
nlohmann::json SampleImageNuisance(Rng& rng) {
  return {{"shift_px", {rng.Uniform(-2, 2), rng.Uniform(-2, 2)}},
          {"scale", rng.Uniform(0.95, 1.03)},
          {"rotate_rad", rng.Uniform(-3, 3) * kPi / 180},
          {"gain", rng.Uniform(0.85, 1.0)},
          {"blur_sigma", rng.Uniform(0, 0.8)},
          {"noise_sigma", rng.Uniform(0, 6)},
          {"noise_seed", rng.Next() >> 11}};
}

nlohmann::json NoNuisance() {
  return {{"shift_px", {0.0, 0.0}}, {"scale", 1.0},       {"rotate_rad", 0.0}, {"gain", 1.0},
          {"blur_sigma", 0.0},      {"noise_sigma", 0.0}, {"noise_seed", 0}};
}

double Num(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number())
    throw std::invalid_argument(std::string("write scene: extra.image.") + key +
                                " is missing or not a number");
  return j[key].get<double>();
}

cv::Mat ApplyNuisance(const cv::Mat& clean, const nlohmann::json& n) {
  const double c = (clean.cols - 1) / 2.0;
  if (!n.contains("shift_px") || !n["shift_px"].is_array() || n["shift_px"].size() != 2)
    throw std::invalid_argument("write scene: extra.image.shift_px must be [dx, dy]");
  cv::Matx23d m = cv::getRotationMatrix2D(cv::Point2f(static_cast<float>(c), static_cast<float>(c)),
                                          Num(n, "rotate_rad") * 180 / kPi, Num(n, "scale"));
  m(0, 2) += n["shift_px"][0].get<double>();
  m(1, 2) += n["shift_px"][1].get<double>();
  cv::Mat img;
  cv::warpAffine(clean, img, m, clean.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
  const double blur = Num(n, "blur_sigma");
  if (blur > 0.05) cv::GaussianBlur(img, img, cv::Size(), blur, blur);
  const double gain = Num(n, "gain"), sigma = Num(n, "noise_sigma");
  Rng rng(static_cast<std::uint64_t>(Num(n, "noise_seed")));
  std::uint8_t* p = img.ptr<std::uint8_t>();
  const int count = img.rows * img.cols;
  for (int i = 0; i < count; i += 2) {
    double a = 0, b = 0;
    if (sigma > 0) rng.NormalPair(&a, &b);
    p[i] = cv::saturate_cast<std::uint8_t>(gain * p[i] + sigma * a);
    if (i + 1 < count) p[i + 1] = cv::saturate_cast<std::uint8_t>(gain * p[i + 1] + sigma * b);
  }
  return img;
}

class WriteTask final : public Task {
 public:
  WriteTask() : robot_(PenRobot()) {}

  std::string Name() const override { return "write"; }
  const RobotModel& Robot() const override { return robot_; }
  ImageSpec Image() const override { return {kDigitImageSize, kDigitImageSize, 1}; }

  int RegionCount(Split) const override { return kDigitCount; }

  Region GetRegion(Split split, int index) const override {
    CheckIndex(split, index);
    Region r;
    r.id = index;
    r.name = (split == Split::kTrain ? "digit-" : "test-digit-") + std::to_string(index);
    r.object = board_.Pose();
    r.label = index;
    return r;
  }

  Scene NominalScene(Split split, int index) const override {
    const Region r = GetRegion(split, index);
    Scene s;
    s.task = "write";
    s.split = split;
    s.region = index;
    s.object = r.object;
    std::copy(kPandaHome, kPandaHome + kPandaDof, s.start_q.begin());
    s.label = r.label;
    s.extra = {{"digit", r.label}, {"image", NoNuisance()}};
    // Held-out digits are someone else's handwriting; the training images
    // are the demonstrator's own digits (the templates).
    if (split == Split::kTest)
      s.extra["handwriting_seed"] =
          StreamSeed(HandwritingStream::kTaskTest, static_cast<std::uint64_t>(index));
    return s;
  }

  Scene SampleScene(Split split, int index, int round, uint64_t seed) const override {
    Scene s = NominalScene(split, index);
    s.round = round;
    s.seed = seed;
    Rng rng(MixSeed("write", split, index, round, seed));
    s.extra["image"] = SampleImageNuisance(rng);
    // Every held-out scene is another writer's digit, so N test trials judge
    // N writers, not the 10 nominal images N/10 times.
    if (split == Split::kTest)
      s.extra["handwriting_seed"] =
          StreamSeed(HandwritingStream::kTaskTest, kTestWriters + rng.Next());
    s.perturbation.light_gain = s.extra["image"]["gain"].get<double>();
    s.perturbation.noise_sigma = s.extra["image"]["noise_sigma"].get<double>();
    return s;
  }

  Scene PretrainingScene(Scene scene, double, double, uint64_t seed) const override {
    scene.extra["handwriting_seed"] = StreamSeed(HandwritingStream::kPolicyPretrain, seed);
    scene.extra["hands"] = "pretrain";  // PolicyPretrainHandwriting
    return scene;
  }

  Scene RealDigitScene(Scene scene, uint64_t seed, bool held_out) const override {
    const int digit = SceneDigit(scene);
    const uint64_t index = held_out ? MnistDigits::TrainCount(digit) + seed % kMnistHeldOut
                                    : seed % uint64_t(MnistDigits::TrainCount(digit));
    scene.extra.erase("handwriting_seed");
    scene.extra.erase("hands");
    scene.extra["mnist_index"] = index;
    if (held_out) scene.extra.erase("image");  // scored as it is: no photo nuisance
    return scene;
  }

  Scene SceneFromImage(const std::string& image_file, int label) const override {
    if (label < 0 || label >= kDigitCount)
      throw std::invalid_argument("write: digit " + std::to_string(label) + " is not 0..9");
    Scene s = NominalScene(Split::kTest, label);
    s.extra.erase("handwriting_seed");
    s.extra.erase("image");  // the photo is used as it is
    s.extra["image_file"] = image_file;
    return s;
  }

  JointTrajectory ExpertDemo(const Scene& scene) const override {
    const int digit = SceneDigit(scene);
    return WritingDemo(robot_, WritingBoard::FromPose(scene.object), DigitTemplate(digit),
                       scene.start_q.data());
  }

  cv::Mat RenderObservation(const Scene& scene) const override {
    const int digit = SceneDigit(scene);
    if (scene.extra.contains("image_file"))
      return LoadDigitObservation(scene.extra["image_file"].get<std::string>());
    cv::Mat clean;
    if (scene.extra.contains("mnist_index")) {  // a real digit, RealDigitScene
      const auto& i = scene.extra["mnist_index"];
      if (!i.is_number_unsigned() || i.get<uint64_t>() >= uint64_t(kMnistCount[digit]))
        throw std::invalid_argument("write scene: extra.mnist_index must be 0.." +
                                    std::to_string(kMnistCount[digit] - 1) + " for digit " +
                                    std::to_string(digit));
      clean = MnistObservation(CachedMnistDigits().images[digit][i.get<size_t>()]);
    } else if (scene.extra.contains("handwriting_seed")) {
      const auto& hs = scene.extra["handwriting_seed"];
      if (!hs.is_number_unsigned())
        throw std::invalid_argument(
            "write scene: extra.handwriting_seed must be an unsigned integer");
      HandwritingParams hand;  // the held-out writers' hands
      if (scene.extra.contains("hands")) {
        const auto& h = scene.extra["hands"];
        if (h != "pretrain")
          throw std::invalid_argument("write scene: extra.hands must be \"pretrain\" or absent");
        hand = PolicyPretrainHandwriting();
      }
      clean = GenerateHandwrittenDigit(digit, hs.get<std::uint64_t>(), hand);
    } else {
      clean = RenderDigitImage(DigitTemplate(digit));
    }
    if (!scene.extra.contains("image")) return clean;
    return ApplyNuisance(clean, scene.extra["image"]);
  }

  Verdict Judge(const Scene& scene, const JointTrajectory& executed) const override {
    Verdict v;
    if (executed.dof != robot_.dof || executed.points() != kDemoPoints ||
        executed.q.size() != static_cast<size_t>(kDemoPoints) * robot_.dof) {
      v.reasons.push_back("trajectory has " + std::to_string(executed.points()) + " points of " +
                          std::to_string(executed.dof) + " joints, expected " +
                          std::to_string(kDemoPoints) + " of " + std::to_string(robot_.dof));
      return v;
    }
    if (scene.label < 0 || scene.label >= kDigitCount) {
      v.reasons.push_back("scene has no digit to write (label " + std::to_string(scene.label) +
                          ")");
      return v;
    }
    if (!PassesJointLimits(robot_, scene.start_q.data(), executed, check_rate_limits_, &v))
      return v;
    double lowest = 1e9, lowest_t = 0;
    for (int k = 0; k < executed.points(); ++k) {
      const double z = ArmLowestPoint(robot_, executed.point(k));
      if (z < lowest) lowest = z, lowest_t = (k + 1) * executed.period;
    }
    if (lowest < kMinArmClearance)
      v.reasons.push_back(
          Format("arm hits the table at t=%.2f s (%.3f m above it)", lowest_t, lowest));

    const WritingBoard board = WritingBoard::FromPose(scene.object);
    const PenTrace trace = TracePen(robot_, board, scene.start_q.data(), executed);
    v.metrics.emplace_back("closest_to_board_m", trace.closest);
    v.metrics.emplace_back("ink_length_m", trace.ink_length);
    v.metrics.emplace_back("pen_down_s", trace.contact_samples * executed.period);
    v.metrics.emplace_back("pen_strokes", static_cast<double>(trace.drawn.size()));
    if (trace.closest < -kMaxPressDepth)
      v.reasons.push_back(Format(
          "pen pushes %.1f cm into the board at t=%.2f s (more than %.1f cm: it hits the board)",
          -trace.closest * 100, trace.closest_time, kMaxPressDepth * 100));
    if (trace.off_board_samples > 0)
      v.reasons.push_back(Format(
          "pen runs into the board frame at t=%.2f s (at writing depth outside the %.0f x %.0f cm "
          "writing area)",
          trace.off_board_time, board.width * 100, board.height * 100));
    if (trace.deepest_link < 0)
      v.reasons.push_back(Format("the hand or arm passes through the board at t=%.2f s (%.1f cm)",
                                 trace.deepest_link_time, -trace.deepest_link * 100));
    if (trace.contact_samples == 0) {
      v.reasons.push_back(
          Format("pen never touches the board (closest %.1f cm in front of it at t=%.2f s)",
                 trace.closest * 100, trace.closest_time));
      return Finish(v);
    }
    Eigen::Vector2d lo, hi;
    StrokeBounds(trace.drawn, &lo, &hi);
    const Eigen::Vector2d size = hi - lo;
    v.metrics.emplace_back("drawn_width_m", size.x());
    v.metrics.emplace_back("drawn_height_m", size.y());
    if (trace.ink_length < kMinInk) {
      v.reasons.push_back(Format("pen draws only %.1f cm of line (need %.0f cm for a digit)",
                                 trace.ink_length * 100, kMinInk * 100));
      return Finish(v);
    }
    if (size.maxCoeff() < kMinDrawnSize) {
      v.reasons.push_back(Format("drawing is only %.1f x %.1f cm (a digit needs %.0f cm)",
                                 size.x() * 100, size.y() * 100, kMinDrawnSize * 100));
      return Finish(v);
    }
    const Recognition r = JudgeRecogniser().Recognise(RenderDigitImage(trace.drawn));
    v.metrics.emplace_back("recognised_digit", r.digit);
    v.metrics.emplace_back("recognition_score", r.score);
    v.metrics.emplace_back("recognition_margin", r.margin);
    v.metrics.emplace_back("recognition_novelty", r.novelty);
    if (r.digit != scene.label) {
      v.reasons.push_back(Format("drawn digit reads as %.0f (score %.2f), expected %.0f", r.digit,
                                 r.score, scene.label));
    } else if (r.score < kMinScore || r.margin < kMinMargin) {
      v.reasons.push_back(Format(
          "drawn shape is not a clear %.0f (recogniser score %.2f, lead %.2f over the next digit)",
          scene.label, r.score, r.margin));
    } else if (r.novelty > kMaxNovelty) {
      v.reasons.push_back(Format(
          "drawn shape reads as %.0f but is unlike any handwritten one (novelty %.1f > %.1f)",
          scene.label, r.novelty, kMaxNovelty));
    }
    return Finish(v);
  }

  cv::Mat RenderOutcome(const Scene& scene, const JointTrajectory& executed) const override {
    // [ input image | drawn digit (as the judge saw it) ], 3x, RGB, with the verdict.
    constexpr int kScale = 2, kPanel = kDigitImageSize * kScale;
    cv::Mat out(kPanel + 40, 2 * kPanel + 30, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::Mat input, drawn_img;
    cv::resize(RenderObservation(scene), input, cv::Size(kPanel, kPanel), 0, 0, cv::INTER_NEAREST);
    cv::cvtColor(input, input, cv::COLOR_GRAY2RGB);
    input.copyTo(out(cv::Rect(10, 10, kPanel, kPanel)));
    cv::Mat drawn(kDigitImageSize, kDigitImageSize, CV_8UC1, cv::Scalar(0));
    if (executed.dof == robot_.dof && executed.points() > 0) {
      const PenTrace trace =
          TracePen(robot_, WritingBoard::FromPose(scene.object), scene.start_q.data(), executed);
      drawn = RenderDigitImage(trace.drawn);
    }
    cv::resize(drawn, drawn_img, cv::Size(kPanel, kPanel), 0, 0, cv::INTER_NEAREST);
    cv::cvtColor(drawn_img, drawn_img, cv::COLOR_GRAY2RGB);
    drawn_img.copyTo(out(cv::Rect(20 + kPanel, 10, kPanel, kPanel)));
    const Verdict v = Judge(scene, executed);
    std::string text = "want " + std::to_string(scene.label) + ": ";
    text += v.success ? "success" : (v.reasons.empty() ? "failure" : v.reasons.front());
    if (text.size() > 60) text = text.substr(0, 57) + "...";
    cv::putText(out, text, cv::Point(10, kPanel + 30), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                v.success ? cv::Scalar(0, 120, 0) : cv::Scalar(200, 0, 0), 1, cv::LINE_AA);
    return out;
  }

  nlohmann::json Metadata() const override {
    const WritingStyle st;
    return {{"name", "write"},
            {"description",
             "marker in the Panda hand writes the digit shown in a 100x100 MNIST-like image on a "
             "vertical whiteboard"},
            {"tool",
             {{"kind", "pen"},
              {"tcp", "pen tip"},
              {"fingertip_depth_m", kFingertipDepth},
              {"forward_m", kPenForward}}},
            {"object",
             {{"kind", "whiteboard"},
              {"centre_m", {board_.centre.x(), board_.centre.y(), board_.centre.z()}},
              {"yaw_rad", board_.yaw},
              {"normal", "toward the robot; u = writer's right, v = up"},
              {"width_m", board_.width},
              {"height_m", board_.height}}},
            {"expert",
             {{"digit_height_m", st.digit_height},
              {"press_depth_m", st.press_depth},
              {"lift_m", st.lift},
              {"mean_speed_m_s", st.mean_speed}}},
            {"success",
             {{"contact_distance_m", kContactDistance},
              {"max_press_depth_m", kMaxPressDepth},
              {"min_ink_m", kMinInk},
              {"min_drawn_size_m", kMinDrawnSize},
              {"min_recognition_score", kMinScore},
              {"min_recognition_margin", kMinMargin},
              {"max_recognition_novelty", kMaxNovelty},
              {"recogniser",
               "HOG + 14x14 pixels, ridge-regression linear classifier trained on handwriting-"
               "generator images only"}}},
            {"image", {{"width", kDigitImageSize}, {"height", kDigitImageSize}, {"channels", 1}}}};
  }

 private:
  static void CheckIndex(Split split, int index) {
    if (index < 0 || index >= kDigitCount)
      throw std::out_of_range(std::string("write: region ") + std::to_string(index) + " of split " +
                              SplitName(split) + " is not in 0.." +
                              std::to_string(kDigitCount - 1));
  }
  static int SceneDigit(const Scene& scene) {
    if (scene.label < 0 || scene.label >= kDigitCount)
      throw std::invalid_argument("write scene: label " + std::to_string(scene.label) +
                                  " is not a digit 0..9");
    return scene.label;
  }
  static Verdict Finish(Verdict v) {
    v.success = v.reasons.empty();
    return v;
  }

  RobotModel robot_;
  WritingBoard board_;
};

// Writing's own training defaults (docs/HNDP.md). Its trunk is pretrained to
// classify handwriting: at the tabletop rates fine-tuning on the
// demonstrator's 10 digits forgets the other writers, so it distils at a
// lower rate, and its later rounds, which must keep learning other people's
// hands, at the full rate (small budget: refine_lr 0.25 wrote 29/40 held-out
// writers and 201/320 font photos, 1 wrote 31 and 233). writer_obs: images
// of each digit in other writers' hands learning its expert from round 0
// (small: 20 wrote 36/50 held-out writers, 60 wrote 40-43/50). alpha 1: L_g
// weighs as much as L_BC. On real handwriting (docs/WRITING.md, small
// budget, held-out MNIST digits) the head generalises from the writer_obs:
// 150 instead of 60 wrote 57 % instead of 38 % after round 0 (150 epochs on
// the 60: 51 %, a higher lr: 37 %); pretrain_scenes 3000 instead of 1000
// lifts the trunk's classification from 91.2 % to 94.5 %.
nlohmann::json WriteTrainingDefaults(const std::string& budget) {
  const double lr = budget == "tiny" ? 5e-5 : budget == "small" ? 3e-5 : 1.5e-5;
  if (budget == "tiny") return {{"lr", lr}, {"refine_lr", 1.0}, {"writer_obs", 2}, {"alpha", 1.0}};
  return {{"lr", lr},
          {"refine_lr", 1.0},
          {"writer_obs", 150},
          {"alpha", 1.0},
          {"pretrain_scenes", 3000}};
}

}  // namespace

HNDP_REGISTER_TASK(write, {"write", [] { return std::unique_ptr<Task>(new WriteTask); },
                           WriteTrainingDefaults, /*digit_labels=*/true});

}  // namespace hndp::trainer

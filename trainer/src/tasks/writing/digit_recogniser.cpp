// Recogniser features and training. HOG follows Dalal & Triggs (unsigned
// gradients, 9 orientation bins, 7 x 7 px cells, 2 x 2-cell blocks with L2-Hys
// normalisation) on the 28 x 28 MNIST-normalised crop; the 14 x 14 average-
// pooled pixels are appended so that stroke *position* is seen as well as
// stroke direction (a 6 and a 0 differ mostly in where the ink is).
#include "hndp/trainer/writing/digit_recogniser.h"

#include "hndp/trainer/writing/digit_strokes.h"
#include "hndp/trainer/writing/handwriting.h"

#include <Eigen/Cholesky>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hndp::trainer::writing {
namespace {

constexpr int kSide = 28, kBox = 20;
constexpr int kCell = 7, kCells = kSide / kCell, kBins = 9;

// MNIST normalisation of an arbitrary digit image: crop to the ink, fit the
// longer side into 20 px, centre by mass in 28 x 28. Float in [0, 1].
bool Normalise(const cv::Mat& image, cv::Mat* out) {
  if (image.empty() || image.type() != CV_8UC1 || image.rows < 8 || image.cols < 8)
    throw std::invalid_argument("digit recogniser: expected a CV_8UC1 image of at least 8x8");
  cv::Mat smooth;
  const double s = std::max(image.rows, image.cols) / 100.0;
  cv::GaussianBlur(image, smooth, cv::Size(), s, s);
  double peak = 0;
  cv::minMaxLoc(smooth, nullptr, &peak);
  if (peak < 32) return false;  // nothing but background and noise
  cv::Mat mask = smooth > 0.35 * peak;
  const cv::Rect ink = cv::boundingRect(mask);
  if (ink.area() == 0) return false;
  cv::Mat crop;
  image(ink).convertTo(crop, CV_32F, 1.0 / 255.0);
  // Suppress background noise below the ink threshold (as MNIST's clean
  // background) before scaling.
  cv::Mat crop_mask;
  mask(ink).convertTo(crop_mask, CV_32F, 1.0 / 255.0);
  cv::dilate(crop_mask, crop_mask, cv::Mat(), cv::Point(-1, -1), 2);
  crop = crop.mul(crop_mask);
  const double f = static_cast<double>(kBox) / std::max(ink.width, ink.height);
  const int w = std::max(1, static_cast<int>(std::lround(ink.width * f)));
  const int h = std::max(1, static_cast<int>(std::lround(ink.height * f)));
  cv::Mat small;
  cv::resize(crop, small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  const cv::Moments m = cv::moments(small, false);
  if (m.m00 <= 0) return false;
  const double cx = m.m10 / m.m00, cy = m.m01 / m.m00;
  const cv::Matx23d shift(1, 0, (kSide - 1) / 2.0 - cx, 0, 1, (kSide - 1) / 2.0 - cy);
  cv::warpAffine(small, *out, shift, cv::Size(kSide, kSide), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                 0);
  return true;
}

void AppendHog(const cv::Mat& img, std::vector<double>* f) {
  double hist[kCells][kCells][kBins] = {};
  for (int r = 0; r < kSide; ++r)
    for (int c = 0; c < kSide; ++c) {
      const auto at = [&](int rr, int cc) {
        rr = std::clamp(rr, 0, kSide - 1);
        cc = std::clamp(cc, 0, kSide - 1);
        return static_cast<double>(img.at<float>(rr, cc));
      };
      const double gx = at(r, c + 1) - at(r, c - 1), gy = at(r + 1, c) - at(r - 1, c);
      const double mag = std::hypot(gx, gy);
      if (mag <= 0) continue;
      double angle = std::atan2(gy, gx);
      if (angle < 0) angle += M_PI;  // unsigned orientation in [0, pi)
      // Linear interpolation between the two nearest bins.
      const double pos = angle / M_PI * kBins - 0.5;
      const int b0 = static_cast<int>(std::floor(pos));
      const double w1 = pos - b0;
      hist[r / kCell][c / kCell][(b0 + kBins) % kBins] += mag * (1 - w1);
      hist[r / kCell][c / kCell][(b0 + 1) % kBins] += mag * w1;
    }
  for (int br = 0; br + 1 < kCells; ++br)
    for (int bc = 0; bc + 1 < kCells; ++bc) {
      double block[4 * kBins];
      int k = 0;
      for (int dr = 0; dr < 2; ++dr)
        for (int dc = 0; dc < 2; ++dc)
          for (int b = 0; b < kBins; ++b) block[k++] = hist[br + dr][bc + dc][b];
      // L2-Hys: normalise, clip at 0.2, renormalise.
      for (int pass = 0; pass < 2; ++pass) {
        double norm = 1e-6;
        for (double v : block) norm += v * v;
        norm = std::sqrt(norm);
        for (double& v : block) v = pass == 0 ? std::min(v / norm, 0.2) : v / norm;
      }
      f->insert(f->end(), block, block + 4 * kBins);
    }
}

}  // namespace

std::vector<double> DigitRecogniser::Features(const cv::Mat& image) {
  cv::Mat norm;
  if (!Normalise(image, &norm)) return {};
  std::vector<double> f;
  f.reserve(3 * 3 * 4 * kBins + 14 * 14);
  AppendHog(norm, &f);
  cv::Mat pooled;
  cv::resize(norm, pooled, cv::Size(14, 14), 0, 0, cv::INTER_AREA);
  for (int r = 0; r < 14; ++r)
    for (int c = 0; c < 14; ++c) f.push_back(pooled.at<float>(r, c));
  return f;
}

DigitRecogniser DigitRecogniser::Train(const RecogniserTraining& options) {
  if (options.images_per_digit < 2)
    throw std::invalid_argument("digit recogniser: images_per_digit must be >= 2");
  std::vector<std::vector<double>> rows;
  std::vector<int> labels;
  for (int i = 0; i < options.images_per_digit; ++i)
    for (int d = 0; d < kDigitCount; ++d) {
      const std::uint64_t seed =
          StreamSeed(HandwritingStream::kRecogniserTrain, static_cast<std::uint64_t>(i));
      std::vector<double> f = Features(GenerateHandwrittenDigit(d, seed));
      if (f.empty()) continue;
      rows.push_back(std::move(f));
      labels.push_back(d);
    }
  const int n = static_cast<int>(rows.size()), dim = static_cast<int>(rows.front().size());
  Eigen::MatrixXd x(n, dim);
  for (int i = 0; i < n; ++i) x.row(i) = Eigen::Map<const Eigen::RowVectorXd>(rows[i].data(), dim);
  DigitRecogniser r;
  r.mean_ = x.colwise().mean().transpose();
  const Eigen::VectorXd var =
      ((x.rowwise() - r.mean_.transpose()).array().square().colwise().sum() / n).transpose();
  r.inv_std_ = (var.array() + 1e-6).rsqrt().matrix();
  Eigen::MatrixXd z(n, dim + 1);
  z.leftCols(dim) =
      ((x.rowwise() - r.mean_.transpose()).array().rowwise() * r.inv_std_.transpose().array())
          .matrix();
  z.col(dim).setOnes();
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(n, kDigitCount);
  for (int i = 0; i < n; ++i) y(i, labels[i]) = 1.0;
  Eigen::MatrixXd gram = z.transpose() * z;
  gram.diagonal().head(dim).array() += options.ridge;  // the bias is not penalised
  r.weights_ = gram.ldlt().solve(z.transpose() * y);

  // Novelty scale per class: leave-one-out nearest-neighbour distances
  // within the class, 99th percentile.
  r.class_features_.assign(kDigitCount, Eigen::MatrixXd());
  for (int d = 0; d < kDigitCount; ++d) {
    std::vector<int> rows_d;
    for (int i = 0; i < n; ++i)
      if (labels[i] == d) rows_d.push_back(i);
    Eigen::MatrixXd f(static_cast<Eigen::Index>(rows_d.size()), dim);
    for (size_t i = 0; i < rows_d.size(); ++i) f.row(i) = z.row(rows_d[i]).head(dim);
    const Eigen::VectorXd sq = f.rowwise().squaredNorm();
    Eigen::MatrixXd dist2 = -2.0 * f * f.transpose();
    dist2.colwise() += sq;
    dist2.rowwise() += sq.transpose();
    dist2.diagonal().setConstant(1e300);
    std::vector<double> nn(rows_d.size());
    for (size_t i = 0; i < rows_d.size(); ++i)
      nn[i] = std::sqrt(std::max(0.0, dist2.row(i).minCoeff()));
    std::sort(nn.begin(), nn.end());
    if (!nn.empty()) r.novelty_scale_[d] = std::max(1e-9, nn[(nn.size() - 1) * 99 / 100]);
    r.class_features_[d] = std::move(f);
  }
  return r;
}

Recognition DigitRecogniser::Recognise(const cv::Mat& image) const {
  Recognition out;
  const std::vector<double> f = Features(image);
  if (f.empty() || weights_.size() == 0) return out;
  const int dim = static_cast<int>(f.size());
  Eigen::VectorXd z(dim + 1);
  z.head(dim) = (Eigen::Map<const Eigen::VectorXd>(f.data(), dim) - mean_).cwiseProduct(inv_std_);
  z[dim] = 1.0;
  out.scores = weights_.transpose() * z;
  Eigen::Index best = 0;
  out.score = out.scores.maxCoeff(&best);
  out.digit = static_cast<int>(best);
  double second = -1e300;
  for (int d = 0; d < kDigitCount; ++d)
    if (d != out.digit) second = std::max(second, out.scores[d]);
  out.margin = out.score - second;
  const Eigen::MatrixXd& f_d = class_features_[static_cast<size_t>(out.digit)];
  if (f_d.rows() > 0) {
    const Eigen::VectorXd diff2 = (f_d.rowwise() - z.head(dim).transpose()).rowwise().squaredNorm();
    out.novelty = std::sqrt(diff2.minCoeff()) / novelty_scale_[out.digit];
  }
  return out;
}

const DigitRecogniser& JudgeRecogniser() {
  static const DigitRecogniser kRecogniser = DigitRecogniser::Train();
  return kRecogniser;
}

}  // namespace hndp::trainer::writing

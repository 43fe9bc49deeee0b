// The writing judge's digit recogniser: HOG + pixel features on an MNIST-
// normalised 28 x 28 crop, and a linear classifier (ridge regression onto
// one-hot targets, closed form). Trained only on handwriting-generator images
// (HandwritingStream::kRecogniserTrain); never on the task's test images or
// the templates as such. Deterministic: same options -> same weights.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace hndp::trainer::writing {

struct Recognition {
  int digit = -1;     // -1: nothing to recognise (blank image)
  double score = 0;   // classifier output of `digit` (~1 for a clear digit)
  double margin = 0;  // score minus the runner-up's score
  // Novelty: distance (standardised feature space) to the nearest training
  // image of `digit`, divided by that class's typical nearest-neighbour
  // distance (99th percentile, leave-one-out on the training set). Well
  // above 1 the image is unlike anything the recogniser saw for that digit
  // (a scribble, a line, half a digit) even if the linear score says `digit`.
  double novelty = 0;
  Eigen::Matrix<double, 10, 1> scores = Eigen::Matrix<double, 10, 1>::Zero();
};

struct RecogniserTraining {
  int images_per_digit = 200;
  double ridge = 1.0;  // L2 penalty on standardised features
};

class DigitRecogniser {
 public:
  // Trains on generator images; takes about a second for the default options.
  static DigitRecogniser Train(const RecogniserTraining& options = {});

  // `image`: CV_8UC1, white digit on black, any size >= 8 x 8.
  Recognition Recognise(const cv::Mat& image) const;

  // Feature vector of an image (empty if the image is blank). Exposed for tests.
  static std::vector<double> Features(const cv::Mat& image);

 private:
  Eigen::VectorXd mean_, inv_std_;
  Eigen::MatrixXd weights_;  // (features + 1) x 10, last row is the bias
  // Standardised training features per class (rows) and the novelty scale.
  std::vector<Eigen::MatrixXd> class_features_;
  Eigen::Matrix<double, 10, 1> novelty_scale_ = Eigen::Matrix<double, 10, 1>::Ones();
};

// The recogniser the writing task's judge uses (trained on first use with the
// default options; thread-safe).
const DigitRecogniser& JudgeRecogniser();

}  // namespace hndp::trainer::writing

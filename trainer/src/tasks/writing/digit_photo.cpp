#include "hndp/trainer/writing/digit_photo.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "hndp/io/error.h"
#include "hndp/trainer/image_file.h"
#include "hndp/trainer/path_inside.h"

namespace hndp::trainer::writing {
namespace {

// Pen width of the training images at 100 px (DigitImageOptions) and the
// thinnest the handwriting generator draws: thinner strokes are thickened.
constexpr double kTrainingPen = 8.0, kThinnestPen = 6.0;

cv::Mat ToGrey8(const cv::Mat& image) {
  cv::Mat grey;
  if (image.channels() == 1) {
    grey = image;
  } else if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    // A transparent background (a PNG drawn in an editor) is paper: white.
    std::vector<cv::Mat> c;
    cv::split(image, c);
    cv::Mat rgb, alpha;
    cv::merge(std::vector<cv::Mat>{c[0], c[1], c[2]}, rgb);
    cv::cvtColor(rgb, grey, cv::COLOR_BGR2GRAY);
    const double full = image.depth() == CV_16U ? 65535.0 : 255.0;
    grey.convertTo(grey, CV_32F);
    c[3].convertTo(alpha, CV_32F, 1.0 / full);
    grey = grey.mul(alpha) + (1.0 - alpha) * full;
    grey.convertTo(grey, image.depth());
  } else {
    throw std::invalid_argument("expected 1, 3 or 4 channels, got " +
                                std::to_string(image.channels()));
  }
  if (grey.depth() == CV_16U) {
    grey.convertTo(grey, CV_8U, 1.0 / 257.0);
  } else if (grey.depth() != CV_8U) {
    throw std::invalid_argument("expected 8- or 16-bit pixels");
  }
  return grey;
}

// Median of the outermost row and column of pixels: the paper or board.
int BorderMedian(const cv::Mat& g) {
  std::vector<uint8_t> v;
  for (int c = 0; c < g.cols; ++c)
    v.push_back(g.at<uint8_t>(0, c)), v.push_back(g.at<uint8_t>(g.rows - 1, c));
  for (int r = 1; r + 1 < g.rows; ++r)
    v.push_back(g.at<uint8_t>(r, 0)), v.push_back(g.at<uint8_t>(r, g.cols - 1));
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

double EstimatePenWidth(const cv::Mat& image) {
  const cv::Mat ink = image > 127;
  const double area = cv::countNonZero(ink);
  if (area == 0) return 0;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(ink.clone(), contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  double perimeter = 0;
  for (const auto& c : contours) perimeter += cv::arcLength(c, true);
  return perimeter > 0 ? 2 * area / perimeter : 0;
}

cv::Mat DigitObservationFromImage(const cv::Mat& image, int size) {
  if (image.empty() || image.rows < 8 || image.cols < 8)
    throw std::invalid_argument("image smaller than 8 x 8 pixels");
  cv::Mat g = ToGrey8(image).clone();
  // Ink is what differs from the border: dark marker on a white board is
  // inverted, an MNIST-style white-on-black image is kept.
  if (BorderMedian(g) > 127) cv::bitwise_not(g, g);
  const int background = BorderMedian(g);
  cv::subtract(g, cv::Scalar(background), g);  // saturates at 0
  cv::Mat smooth;
  const double s = std::max(1.0, std::max(g.rows, g.cols) / 200.0);
  cv::GaussianBlur(g, smooth, cv::Size(), s, s);
  double peak = 0;
  cv::minMaxLoc(smooth, nullptr, &peak);
  if (peak < 24)
    throw std::invalid_argument("no digit in the image: ink and background differ by " +
                                std::to_string(int(peak)) + " grey levels (need 24)");
  // Only the ink: background noise outside the (slightly grown) strokes is
  // dropped, as MNIST's background is clean. The box that is fitted reaches
  // to the strokes' soft edges, as the training images' box does.
  cv::Mat keep;
  cv::dilate(smooth > 0.35 * peak, keep, cv::Mat(), cv::Point(-1, -1), 2);
  const cv::Rect box = cv::boundingRect(keep & (g > 0.1 * peak));
  cv::Mat ink;
  g.copyTo(ink, keep);
  ink = ink(box);
  ink.convertTo(ink, CV_32F, 255.0 / peak);  // the stroke's core is white
  cv::min(ink, 255.0, ink);
  // Fit the digit into the box (longer side), keeping its aspect ratio.
  auto fit_into = [&](double box_px) {
    const double f = box_px / std::max(box.width, box.height);
    const int w = std::max(1, int(std::lround(box.width * f)));
    const int h = std::max(1, int(std::lround(box.height * f)));
    cv::Mat small;
    cv::resize(ink, small, cv::Size(w, h), 0, 0, f < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    cv::Mat out(size, size, CV_32F, cv::Scalar(0));
    small.copyTo(out(cv::Rect((size - w) / 2, (size - h) / 2, w, h)));
    out.convertTo(out, CV_8U);
    return out;
  };
  const double box_px = DigitImageOptions{}.box_fraction * size;
  cv::Mat out = fit_into(box_px);
  // A fine pen photographed from afar is a hairline after the fit; the
  // models learnt from 6-12 px strokes (at 100 px): thicken it to the
  // training pen, inside the same box.
  const double scale = size / double(kDigitImageSize);
  const double pen = EstimatePenWidth(out);
  if (pen > 0 && pen < kThinnestPen * scale) {
    const int grow = int(std::lround((kTrainingPen * scale - pen) / 2));
    if (grow > 0) {
      out = fit_into(box_px - 2 * grow);
      const cv::Mat disc =
          cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * grow + 1, 2 * grow + 1));
      cv::dilate(out, out, disc);
    }
  }
  return CentreByMass(out);
}

cv::Mat LoadDigitObservation(const std::string& path, int size) {
  const cv::Mat raw = ReadImageFile(path, cv::IMREAD_UNCHANGED);
  try {
    return DigitObservationFromImage(raw, size);
  } catch (const std::invalid_argument& e) {
    throw hndp::InputError(path + ": " + e.what());
  }
}

namespace {

std::string LowerExtension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

bool IsImageFile(const std::filesystem::path& p) {
  const std::string e = LowerExtension(p);
  for (const char* k : {".png", ".jpg", ".jpeg", ".bmp", ".pgm", ".ppm"})
    if (e == k) return true;
  return false;
}

// Formats ReadImageFile refuses (nothing checks them before decoding):
// named here, so that such a folder fails before any work, not mid-run.
bool IsRefusedImageFile(const std::filesystem::path& p) {
  const std::string e = LowerExtension(p);
  return e == ".tif" || e == ".tiff" || e == ".webp";
}

// The digit a name starts with ("3", "3_a", "3-a", "3.png"), or -1.
int LeadingDigit(const std::string& name, bool whole) {
  if (name.empty() || !std::isdigit(static_cast<unsigned char>(name[0]))) return -1;
  if (whole) return name.size() == 1 ? name[0] - '0' : -1;
  return name.size() > 1 && (name[1] == '_' || name[1] == '-' || name[1] == '.') ? name[0] - '0'
                                                                                 : -1;
}

}  // namespace

std::vector<DigitImageFile> ListDigitImages(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw hndp::InputError(dir + ": not a folder");
  std::vector<DigitImageFile> out;
  long long entries = 0;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir, ec)) {
    if (++entries > kMaxDigitFolderEntries)
      throw hndp::InputError(dir + ": more than " + std::to_string(kMaxDigitFolderEntries) +
                             " files and folders; a digit folder may have at most that many");
    if (!e.is_regular_file()) continue;
    if (IsRefusedImageFile(e.path()))
      throw hndp::InputError(e.path().string() +
                             ": TIFF and WebP images are not read (nothing checks them before "
                             "decoding); convert to PNG");
    if (!IsImageFile(e.path())) continue;
    // Lexically: fs::relative would resolve a symlink first and name its target.
    const fs::path rel = e.path().lexically_relative(dir);
    // A symlink may not lead the trainer out of the folder (docs/FORMATS.md, "Paths").
    if (ResolveInsideFolder(dir, rel.string()).empty())
      throw hndp::InputError(e.path().string() + ": '" + rel.string() +
                             "' must be a path inside the digit folder " + dir);
    if (out.size() >= size_t(kMaxDigitImages))
      throw hndp::InputError(dir + ": more than " + std::to_string(kMaxDigitImages) +
                             " digit images; a digit folder may have at most that many");
    int digit = -1;
    if (rel.has_parent_path()) {
      const fs::path parent = rel.parent_path();
      if (parent.has_parent_path() == false) digit = LeadingDigit(parent.string(), true);
    } else {
      digit = LeadingDigit(rel.filename().string(), false);
    }
    if (digit < 0)
      throw hndp::InputError(e.path().string() +
                             ": cannot tell which digit it shows: name it <digit>_<name>" +
                             e.path().extension().string() + " or put it in " + dir + "/<digit>/");
    out.push_back({e.path().string(), rel.string(), digit});
  }
  if (ec) throw hndp::InputError(dir + ": " + ec.message());
  if (out.empty())
    throw hndp::InputError(dir + ": no digit images (DIR/<digit>/*.png or DIR/<digit>_*.png)");
  std::sort(out.begin(), out.end(), [](const DigitImageFile& a, const DigitImageFile& b) {
    return a.relative < b.relative;
  });
  return out;
}

}  // namespace hndp::trainer::writing

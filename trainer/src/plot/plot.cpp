#include "hndp/trainer/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "hndp/io/error.h"
#include "hndp/trainer/atomic_file.h"

namespace hndp::trainer {
namespace {

const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kWhite(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar Bgr(PlotColor c) { return cv::Scalar(c.b, c.g, c.r); }

std::string TickLabel(double v, double step) {
  // Enough decimals to tell neighbouring ticks apart.
  int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  if (std::abs(step * std::pow(10, decimals) - std::round(step * std::pow(10, decimals))) > 1e-6)
    ++decimals;
  decimals = std::min(decimals, 6);
  if (std::abs(v) < step * 1e-6) v = 0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void Text(cv::Mat& img, const std::string& s, cv::Point at, double scale, cv::Scalar color,
          int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, color, thickness, cv::LINE_AA);
}

cv::Size TextSize(const std::string& s, double scale, int thickness = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &base);
}

void DrawPanel(cv::Mat& img, const Panel& p, cv::Rect box) {
  // Data range over finite points.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Series& s : p.series) {
    const size_t n = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  }
  const int title_h = 24, left = 62, right = 14, bottom = p.x_label.empty() ? 30 : 46;
  if (!p.title.empty()) {
    const cv::Size ts = TextSize(p.title, 0.55, 1);
    Text(img, p.title, {box.x + (box.width - ts.width) / 2, box.y + 18}, 0.55, kInk, 1);
  }
  const cv::Rect plot(box.x + left, box.y + title_h, box.width - left - right,
                      box.height - title_h - bottom);
  cv::rectangle(img, plot, kInk, 1);
  if (!(x0 <= x1)) {
    Text(img, "no data", {plot.x + plot.width / 2 - 30, plot.y + plot.height / 2}, 0.5, kInk);
    return;
  }
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  bool any_markers = false;
  for (const Series& s : p.series) any_markers = any_markers || s.markers;
  if (any_markers) {  // keep markers at the data's edge visible
    const double pad = 0.02 * (x1 - x0);
    x0 -= pad, x1 += pad;
  }
  if (y1 - y0 < 1e-12 * (1 + std::abs(y0))) {
    const double pad = std::max(1e-3, 0.05 * std::abs(y0));
    y0 -= pad, y1 += pad;
  } else {
    const double pad = 0.06 * (y1 - y0);
    y0 -= pad, y1 += pad;
  }
  auto px = [&](double x) { return plot.x + (x - x0) / (x1 - x0) * plot.width; };
  auto py = [&](double y) { return plot.y + plot.height - (y - y0) / (y1 - y0) * plot.height; };

  // Grid and tick labels.
  const std::vector<double> xt = NiceTicks(x0, x1, 6), yt = NiceTicks(y0, y1, 5);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1, ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double v : xt) {
    const int x = static_cast<int>(std::lround(px(v)));
    cv::line(img, {x, plot.y + 1}, {x, plot.y + plot.height - 1}, kGrid, 1);
    cv::line(img, {x, plot.y + plot.height}, {x, plot.y + plot.height + 4}, kInk, 1);
    const std::string s = TickLabel(v, xs);
    const cv::Size ts = TextSize(s, 0.4);
    Text(img, s, {x - ts.width / 2, plot.y + plot.height + 18}, 0.4, kInk);
  }
  for (double v : yt) {
    const int y = static_cast<int>(std::lround(py(v)));
    cv::line(img, {plot.x + 1, y}, {plot.x + plot.width - 1, y}, kGrid, 1);
    cv::line(img, {plot.x - 4, y}, {plot.x, y}, kInk, 1);
    const std::string s = TickLabel(v, ys);
    const cv::Size ts = TextSize(s, 0.4);
    Text(img, s, {plot.x - 7 - ts.width, y + ts.height / 2}, 0.4, kInk);
  }
  cv::rectangle(img, plot, kInk, 1);
  if (!p.x_label.empty()) {
    const cv::Size ts = TextSize(p.x_label, 0.45);
    Text(img, p.x_label, {plot.x + (plot.width - ts.width) / 2, box.y + box.height - 8}, 0.45,
         kInk);
  }
  if (!p.y_label.empty()) {
    // Rotated label: draw on a strip and rotate it 90 degrees.
    const cv::Size ts = TextSize(p.y_label, 0.45);
    cv::Mat strip(ts.height + 8, ts.width + 4, CV_8UC3, kWhite);
    Text(strip, p.y_label, {2, ts.height + 2}, 0.45, kInk);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int cy = plot.y + (plot.height - rotated.rows) / 2;
    const cv::Rect dst(box.x + 2, std::max(box.y, cy), rotated.cols,
                       std::min(rotated.rows, box.height));
    if (dst.x + dst.width <= img.cols && dst.y + dst.height <= img.rows)
      rotated(cv::Rect(0, 0, dst.width, dst.height)).copyTo(img(dst));
  }

  // Series, clipped to the plot area.
  cv::Mat area = img(plot);
  const cv::Point2d off(plot.x, plot.y);
  for (const Series& s : p.series) {
    const size_t n = std::min(s.x.size(), s.y.size());
    const cv::Scalar c = Bgr(s.color);
    cv::Point prev;
    bool have = false;
    double dash = 0;
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        have = false;
        continue;
      }
      // Fixed-point (shift 4) keeps thin lines smooth.
      const cv::Point q(static_cast<int>(std::lround((px(s.x[i]) - off.x) * 16)),
                        static_cast<int>(std::lround((py(s.y[i]) - off.y) * 16)));
      if (s.markers) {
        cv::circle(area, q, 2 * 16, c, cv::FILLED, cv::LINE_AA, 4);
      } else if (have) {
        const double len = std::hypot(q.x - prev.x, q.y - prev.y) / 16;
        if (!s.dashed) {
          cv::line(area, prev, q, c, s.thickness, cv::LINE_AA, 4);
        } else {
          // 8 px on, 6 px off along the polyline, cut inside each segment
          // (a segment is often longer than the whole pattern).
          auto at = [&](double t) {
            const double f = len > 0 ? t / len : 0;
            return cv::Point(static_cast<int>(std::lround(prev.x + f * (q.x - prev.x))),
                             static_cast<int>(std::lround(prev.y + f * (q.y - prev.y))));
          };
          for (double t = 0; t < len;) {
            const double phase = std::fmod(dash + t, 14.0);
            const double step = phase < 8.0 ? std::min(8.0 - phase, len - t) : 14.0 - phase;
            if (phase < 8.0) cv::line(area, at(t), at(t + step), c, s.thickness, cv::LINE_AA, 4);
            t += step;
          }
        }
        dash += len;
      }
      prev = q;
      have = true;
    }
  }

  // Legend inside the plot.
  std::vector<const Series*> named;
  for (const Series& s : p.series)
    if (!s.label.empty()) named.push_back(&s);
  if (!named.empty()) {
    int w = 0;
    for (const Series* s : named) w = std::max(w, TextSize(s->label, 0.42).width);
    const int row = 18, lw = w + 44, lh = row * static_cast<int>(named.size()) + 8;
    // The place that covers the least of the drawn data: a corner, else the
    // middle of a side. Lines count along their length, not at their samples
    // only (five points a curve, as in Fig. 6, leave every corner "empty").
    const int mid_y = plot.y + (plot.height - lh) / 2;
    const int right_x = plot.x + plot.width - lw - 8, left_x = plot.x + 8;
    const int top_y = plot.y + 8, bottom_y = plot.y + plot.height - lh - 8;
    const cv::Rect places[] = {{right_x, top_y, lw, lh},    {left_x, top_y, lw, lh},
                               {right_x, bottom_y, lw, lh}, {left_x, bottom_y, lw, lh},
                               {right_x, mid_y, lw, lh},    {left_x, mid_y, lw, lh}};
    cv::Rect lr = places[0];
    size_t best = SIZE_MAX;
    for (const cv::Rect& r : places) {
      size_t covered = 0;
      for (const Series& s : p.series) {
        const size_t n = std::min(s.x.size(), s.y.size());
        for (size_t i = 0; i < n; ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
          const cv::Point2d a(px(s.x[i]), py(s.y[i]));
          const bool line_on =
              !s.markers && i + 1 < n && std::isfinite(s.x[i + 1]) && std::isfinite(s.y[i + 1]);
          const cv::Point2d b = line_on ? cv::Point2d(px(s.x[i + 1]), py(s.y[i + 1])) : a;
          const int steps = std::max(1, static_cast<int>(cv::norm(b - a) / 4));  // every ~4 px
          for (int k = 0; k < steps; ++k) {
            const cv::Point2d q = a + (b - a) * (static_cast<double>(k) / steps);
            covered += r.contains(cv::Point(static_cast<int>(q.x), static_cast<int>(q.y)));
          }
        }
      }
      if (covered < best) best = covered, lr = r;
    }
    cv::Mat roi = img(lr);
    cv::Mat white(roi.size(), roi.type(), kWhite);
    cv::addWeighted(roi, 0.15, white, 0.85, 0, roi);
    cv::rectangle(img, lr, cv::Scalar(180, 180, 180), 1);
    for (size_t i = 0; i < named.size(); ++i) {
      const int y = lr.y + 4 + row * static_cast<int>(i) + row / 2;
      const cv::Scalar c = Bgr(named[i]->color);
      if (named[i]->markers) {
        cv::circle(img, {lr.x + 18, y}, 3, c, cv::FILLED, cv::LINE_AA);
      } else if (named[i]->dashed) {
        cv::line(img, {lr.x + 6, y}, {lr.x + 14, y}, c, named[i]->thickness, cv::LINE_AA);
        cv::line(img, {lr.x + 22, y}, {lr.x + 30, y}, c, named[i]->thickness, cv::LINE_AA);
      } else {
        cv::line(img, {lr.x + 6, y}, {lr.x + 30, y}, c, named[i]->thickness, cv::LINE_AA);
      }
      Text(img, named[i]->label, {lr.x + 38, y + 5}, 0.42, kInk);
    }
  }
}

}  // namespace

PlotColor PlotCycleColor(int i) {
  static constexpr PlotColor cycle[] = {kPlotBlue,      kPlotOrange,   kPlotGreen,      kPlotRed,
                                        kPlotPurple,    {140, 86, 75}, {227, 119, 194}, kPlotGray,
                                        {188, 189, 34}, {23, 190, 207}};
  return cycle[((i % 10) + 10) % 10];
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

cv::Mat RenderFigure(const Figure& fig) {
  const int n = static_cast<int>(fig.panels.size());
  const int cols = std::max(1, std::min(fig.columns, std::max(n, 1)));
  const int rows = std::max(1, (n + cols - 1) / cols);
  const int head = fig.title.empty() ? 0 : 34;
  cv::Mat img(head + rows * fig.panel_height, cols * fig.panel_width, CV_8UC3, kWhite);
  if (!fig.title.empty()) {
    const cv::Size ts = TextSize(fig.title, 0.7, 2);
    Text(img, fig.title, {(img.cols - ts.width) / 2, 24}, 0.7, kInk, 2);
  }
  for (int i = 0; i < n; ++i) {
    const cv::Rect box((i % cols) * fig.panel_width, head + (i / cols) * fig.panel_height,
                       fig.panel_width, fig.panel_height);
    DrawPanel(img, fig.panels[i], box);
  }
  return img;
}

void SaveFigurePng(const Figure& fig, const std::string& path) {
  const cv::Mat img = RenderFigure(fig);
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png)) throw hndp::Error(path + ": PNG encoding failed");
  WriteFileAtomically(path, std::string(png.begin(), png.end()));
}

}  // namespace hndp::trainer

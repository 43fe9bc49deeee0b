// Small line-plot figures drawn with OpenCV: a grid of panels, each with a
// title, axes with tick labels, optional axis labels, a legend, and any number
// of line series. For fit/eval/inference reports, not publication plots.
//
//   Figure fig;
//   fig.title = "demo vs fit";
//   Panel& p = fig.panels.emplace_back();
//   p.title = "j1"; p.x_label = "t [s]"; p.y_label = "q [rad]";
//   p.series.push_back({"demo", t, q, kPlotBlue});
//   SaveFigurePng(fig, "fit.png");
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace hndp::trainer {

struct PlotColor {
  std::uint8_t r = 0, g = 0, b = 0;
};
// A colour-blind-friendly cycle (matplotlib's tab10 order).
inline constexpr PlotColor kPlotBlue{31, 119, 180}, kPlotOrange{255, 127, 14},
    kPlotGreen{44, 160, 44}, kPlotRed{214, 39, 40}, kPlotPurple{148, 103, 189},
    kPlotGray{127, 127, 127};
PlotColor PlotCycleColor(int i);

struct Series {
  std::string label;  // empty = not in the legend
  std::vector<double> x, y;
  PlotColor color = kPlotBlue;
  int thickness = 2;  // px
  bool dashed = false;
  bool markers = false;  // small dots at the samples, no line
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Series> series;
};

struct Figure {
  std::string title;       // above the grid; empty = none
  int columns = 2;         // panels per row
  int panel_width = 520;   // px
  int panel_height = 320;  // px
  std::vector<Panel> panels;
};

// 8-bit BGR image of the figure. Non-finite points are skipped; a panel with no
// finite data shows "no data".
cv::Mat RenderFigure(const Figure& fig);

// Renders and writes a PNG atomically (temp file + rename). Throws
// std::runtime_error naming the path on failure.
void SaveFigurePng(const Figure& fig, const std::string& path);

// "Nice" tick positions (steps 1, 2, 2.5 or 5 x 10^k) covering [lo, hi], about
// `target` of them. Exposed for tests.
std::vector<double> NiceTicks(double lo, double hi, int target = 5);

}  // namespace hndp::trainer

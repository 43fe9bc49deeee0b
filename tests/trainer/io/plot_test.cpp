// The plotting module: ticks, that series land where they should, a legend
// that hides no line, PNG output.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "hndp/trainer/plot.h"
#include "scratch_dir.h"

namespace hndp::trainer {
namespace {

TEST(Plot, NiceTicks) {
  EXPECT_EQ(NiceTicks(0, 1, 5), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  const std::vector<double> t = NiceTicks(-2.37, 0.41, 5);
  ASSERT_GE(t.size(), 3u);
  EXPECT_GE(t.front(), -2.37);
  EXPECT_LE(t.back(), 0.41);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 1.0);  // 2.78 / 5 = 0.56 -> next nice step
}

int CountColour(const cv::Mat& img, PlotColor c) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (p[0] == c.b && p[1] == c.g && p[2] == c.r) ++n;
    }
  return n;
}

TEST(Plot, DrawsEachSeriesInItsColourInsideItsPanel) {
  Figure fig;
  fig.title = "two panels";
  fig.columns = 2;
  for (int k = 0; k < 2; ++k) {
    Panel& p = fig.panels.emplace_back();
    p.title = "panel " + std::to_string(k);
    p.x_label = "t [s]";
    Series s{k == 0 ? "red" : "", {0, 1, 2}, {0, 1, 0}, k == 0 ? kPlotRed : kPlotGreen, 3};
    p.series.push_back(s);
  }
  const cv::Mat img = RenderFigure(fig);
  EXPECT_EQ(img.cols, 2 * fig.panel_width);
  EXPECT_EQ(img.rows, 34 + fig.panel_height);
  const cv::Mat left = img(cv::Rect(0, 0, fig.panel_width, img.rows));
  const cv::Mat right = img(cv::Rect(fig.panel_width, 0, fig.panel_width, img.rows));
  EXPECT_GT(CountColour(left, kPlotRed), 200);
  EXPECT_EQ(CountColour(right, kPlotRed), 0);
  EXPECT_GT(CountColour(right, kPlotGreen), 200);
}

// Pixels within an anti-aliasing blend of the colour (on white).
int CountNear(const cv::Mat& img, PlotColor c) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      n += std::abs(p[0] - c.b) + std::abs(p[1] - c.g) + std::abs(p[2] - c.r) < 120;
    }
  return n;
}

// Fig. 6 draws its test curves dashed through 5 points: every segment must
// show dashes, not be drawn whole or dropped whole.
TEST(Plot, DashedSeriesIsDashedAlongEverySegment) {
  auto render = [](bool dashed) {
    Figure fig;
    fig.columns = 1;
    Panel& p = fig.panels.emplace_back();
    p.series.push_back({"", {1, 2, 3, 4, 5}, {0.6, 0.7, 0.6, 0.8, 0.65}, kPlotOrange, 2, dashed});
    p.series.push_back({"", {1, 5}, {0, 1}, kPlotGray, 1, false, true});  // fixes the axes
    return RenderFigure(fig);
  };
  const cv::Mat solid = render(false), dashed = render(true);
  const int w = solid.cols / 4;
  for (int k = 0; k < 4; ++k) {  // one column band per segment
    const cv::Rect band(k * w, 0, w, solid.rows);
    const int full = CountNear(solid(band), kPlotOrange);
    const int part = CountNear(dashed(band), kPlotOrange);
    EXPECT_GT(full, 50) << "segment " << k;
    EXPECT_GT(part, full / 4) << "segment " << k;
    EXPECT_LT(part, full * 4 / 5) << "segment " << k;
  }
}

// Fig. 6's panels: two curves high, two at zero, five points each. The
// legend must cover none of their lines (it fades what it covers), though no
// corner holds a sample point of them.
TEST(Plot, LegendCoversNoLineEvenBetweenSparseSamples) {
  auto render = [](bool labels) {
    Figure fig;
    fig.columns = 1;
    Panel& p = fig.panels.emplace_back();
    const std::vector<double> x = {1, 2, 3, 4, 5};
    p.series.push_back({labels ? "GPS train" : "", x, {0, 0, 0, 0, 0}, kPlotBlue});
    p.series.push_back({labels ? "GPS test" : "", x, {0, 0, 0, 0, 0}, kPlotBlue, 2, true});
    p.series.push_back({labels ? "H-NDP train" : "", x, {0.7, 0.8, 1.0, 0.9, 1.0}, kPlotOrange});
    p.series.push_back(
        {labels ? "H-NDP test" : "", x, {0.6, 0.6, 0.77, 0.83, 0.87}, kPlotOrange, 2, true});
    return RenderFigure(fig);
  };
  const cv::Mat bare = render(false), legend = render(true);
  // The legend only adds its swatches in the series' colours.
  EXPECT_GE(CountColour(legend, kPlotOrange), CountColour(bare, kPlotOrange));
  EXPECT_GE(CountColour(legend, kPlotBlue), CountColour(bare, kPlotBlue));
  EXPECT_GT(CountColour(legend, kPlotOrange), CountColour(bare, kPlotOrange));  // it is drawn
}

TEST(Plot, SavesAReadablePng) {
  const hndp::test::ScratchDir scratch("hndp_plot_test");
  const std::string path = scratch / "plot.png";
  Figure fig;
  fig.panels.push_back({"empty", "", "", {}});
  SaveFigurePng(fig, path);
  const cv::Mat back = cv::imread(path);
  EXPECT_EQ(back.cols, fig.panel_width);
  EXPECT_THROW(SaveFigurePng(fig, "/nonexistent/dir/x.png"), std::runtime_error);
}

}  // namespace
}  // namespace hndp::trainer

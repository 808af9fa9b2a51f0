// Tests of the OpenCV charts: image sizes, bar heights in pixels proportional to their values on
// a fixed axis, missing (NaN) bars leaving the plot's background, error bars, legends, box-plot
// geometry against known percentiles, reference lines, determinism and argument checks. Colours
// are chosen to appear nowhere else in a chart, so a bar is exactly the pixels of its colour.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "report/report.hpp"

using namespace symgrasp;
using namespace symgrasp::report;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Rgb kWhite{255, 255, 255};
const Rgb kRed{200, 0, 0}, kBlue{0, 0, 200}, kMagenta{255, 0, 255};

/// The bounding box of one connected blob of a colour.
struct Blob {
  int u0, u1, v0, v1;
  int centre() const { return (u0 + u1) / 2; }
  int height() const { return v1 - v0 + 1; }
};

/// The 8-connected blobs of exactly colour c, left to right (then top to bottom).
std::vector<Blob> blobs(const Image<Rgb>& img, Rgb c) {
  cv::Mat mask(img.height, img.width, CV_8U, cv::Scalar(0));
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u)
      if (img.at(u, v) == c) mask.at<std::uint8_t>(v, u) = 255;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  std::vector<Blob> runs;
  for (int i = 1; i < n; ++i) {  // 0 is the background
    const int x = stats.at<int>(i, cv::CC_STAT_LEFT), y = stats.at<int>(i, cv::CC_STAT_TOP);
    runs.push_back({x, x + stats.at<int>(i, cv::CC_STAT_WIDTH) - 1, y, y + stats.at<int>(i, cv::CC_STAT_HEIGHT) - 1});
  }
  std::sort(runs.begin(), runs.end(), [](const Blob& a, const Blob& b) {
    return a.u0 != b.u0 ? a.u0 < b.u0 : a.v0 < b.v0;
  });
  return runs;
}

int count(const Image<Rgb>& img, Rgb c, int v_from = 0, int v_to = -1) {
  if (v_to < 0) v_to = img.height - 1;
  int n = 0;
  for (int v = v_from; v <= v_to; ++v)
    for (int u = 0; u < img.width; ++u) n += img.at(u, v) == c;
  return n;
}

BarChart two_bars() {
  BarChart c;
  c.title = "Two bars";
  c.y_label = "value (mm)";
  c.groups = {"one", "two"};
  c.series = {"s"};
  c.values = {{1.0, 2.0}};
  c.y_min = 0.0;
  c.y_max = 2.0;
  c.colours = {kRed};
  return c;
}

}  // namespace

TEST(Charts, DefaultAndCustomSizes) {
  BarChart c = two_bars();
  Image<Rgb> img = bar_chart(c);
  EXPECT_EQ(img.width, 1024);
  EXPECT_EQ(img.height, 576);
  c.width = 640;
  c.height = 360;
  img = bar_chart(c);
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 360);
  BoxPlot b;
  b.groups = {"a"};
  b.series = {""};
  b.values = {{{1.0, 2.0, 3.0}}};
  img = box_plot(b);
  EXPECT_EQ(img.width, 1024);
  EXPECT_EQ(img.height, 576);
  b.width = 2048;
  b.height = 1152;
  img = box_plot(b);
  EXPECT_EQ(img.width, 2048);
  EXPECT_EQ(img.height, 1152);
}

TEST(Charts, BarHeightsAreProportionalToTheirValuesOnAFixedAxis) {
  const Image<Rgb> img = bar_chart(two_bars());
  const std::vector<Blob> bars = blobs(img, kRed);
  ASSERT_EQ(bars.size(), 2u);
  // Filled columns: every column of a bar holds its full height.
  for (const Blob& b : bars) {
    for (int u = b.u0; u <= b.u1; ++u) {
      int n = 0;
      for (int v = b.v0; v <= b.v1; ++v) n += img.at(u, v) == kRed;
      EXPECT_EQ(n, b.height()) << "column " << u;
    }
  }
  EXPECT_EQ(bars[0].v1, bars[1].v1);  // a common baseline
  EXPECT_EQ(bars[0].u1 - bars[0].u0, bars[1].u1 - bars[1].u0);
  EXPECT_NEAR(bars[1].height(), 2.0 * bars[0].height(), 1.0);
  EXPECT_GT(bars[0].height(), 150);  // a readable plot at 1024 × 576
  // The axis line lies just under the bars, the top of the value-2 bar at the axis top (y_max).
  EXPECT_NE(img.at(bars[0].centre(), bars[0].v1 + 1), kWhite);
}

TEST(Charts, AutomaticAxisStartsAtZero) {
  BarChart c = two_bars();
  c.y_min = kNaN;
  c.y_max = kNaN;
  c.values = {{3.0, 6.0}};
  const std::vector<Blob> bars = blobs(bar_chart(c), kRed);
  ASSERT_EQ(bars.size(), 2u);
  EXPECT_NEAR(bars[1].height(), 2.0 * bars[0].height(), 1.0);
}

TEST(Charts, MissingBarLeavesThePlotBackground) {
  BarChart c = two_bars();
  c.groups = {"a", "b", "c"};
  c.values = {{1.0, kNaN, 2.0}};
  const Image<Rgb> img = bar_chart(c);
  const std::vector<Blob> bars = blobs(img, kRed);
  ASSERT_EQ(bars.size(), 2u);  // only a and c
  const int top = bars[1].v0, bottom = bars[1].v1;
  const int missing = (bars[0].centre() + bars[1].centre()) / 2;  // where b's bar would stand
  const int gap = (bars[0].u1 + (missing - (bars[0].u1 - bars[0].u0) / 2)) / 2;  // between a and b
  for (int v = top; v <= bottom; ++v)
    ASSERT_EQ(img.at(missing, v), img.at(gap, v)) << "row " << v;  // background and grid lines only
  // The gap really is background: white apart from the few grid-line rows.
  int white = 0;
  for (int v = top; v <= bottom; ++v) white += img.at(missing, v) == kWhite;
  EXPECT_GT(white, (bottom - top + 1) - 12);
}

TEST(Charts, ErrorBarsAndLabelsDrawAboveTheBar) {
  BarChart c = two_bars();
  c.intervals = {{Interval{0.5, 1.5}, Interval{}}};
  c.labels = {{"12", ""}};
  const Image<Rgb> with = bar_chart(c);
  const Image<Rgb> without = bar_chart(two_bars());
  const std::vector<Blob> bars = blobs(with, kRed);
  ASSERT_EQ(bars.size(), 2u);
  // The whisker runs above the value-1 bar, up to three quarters of the axis (1.5 of 2).
  const Blob& b = bars[0];
  const int axis_top = bars[1].v0;
  const int base = b.v1 + 1;  // the axis row
  const int row_15 = base - int(std::lround(1.5 / 2.0 * (base - axis_top)));
  int dark = 0;
  for (int v = row_15 - 1; v < b.v0; ++v) dark += with.at(b.centre(), v) == Rgb{40, 40, 40};
  EXPECT_GT(dark, (b.v0 - row_15) - 3);
  EXPECT_EQ(without.at(b.centre(), (row_15 + b.v0) / 2), kWhite);
  // The label sits above the whisker's top.
  int ink = 0;
  for (int v = row_15 - 30; v < row_15 - 2; ++v)
    for (int u = b.u0; u <= b.u1; ++u) ink += with.at(u, v) != kWhite && with.at(u, v) != Rgb{225, 225, 225};
  EXPECT_GT(ink, 10);
}

TEST(Charts, LegendOnlyWithMoreThanOneSeries) {
  BarChart one = two_bars();
  const Image<Rgb> a = bar_chart(one);
  const std::vector<Blob> bars = blobs(a, kRed);
  ASSERT_EQ(bars.size(), 2u);
  EXPECT_EQ(count(a, kRed, 0, bars[1].v0 - 1), 0);  // nothing red above the plot

  BarChart two = two_bars();
  two.series = {"ours", "paper"};
  two.values = {{1.0, 2.0}, {1.5, kNaN}};
  two.colours = {kRed, kBlue};
  const Image<Rgb> b = bar_chart(two);
  // Per colour: one legend swatch (a small square above the plot) and its bars (one blue bar is
  // missing).
  const std::vector<Blob> red = blobs(b, kRed), blue = blobs(b, kBlue);
  ASSERT_EQ(red.size(), 3u);
  ASSERT_EQ(blue.size(), 2u);
  int plot_top = b.height;  // the value-2 bar reaches the axis top
  for (const Blob& r : red) plot_top = r.height() > 100 ? std::min(plot_top, r.v0) : plot_top;
  int swatches = 0;
  for (const std::vector<Blob>* runs : {&red, &blue})
    for (const Blob& r : *runs)
      if (r.v1 < plot_top) {
        ++swatches;
        EXPECT_NEAR(r.height(), 14, 2);
        EXPECT_NEAR(r.u1 - r.u0 + 1, 14, 2);
      }
  EXPECT_EQ(swatches, 2);
}

TEST(Charts, DeterministicOutput) {
  BarChart c = two_bars();
  c.labels = {{"a", "b"}};
  c.references = {{1.2, "paper: 1.2 mm"}};
  EXPECT_EQ(bar_chart(c).pixels, bar_chart(c).pixels);
  BoxPlot b;
  b.groups = {"x", "y"};
  b.series = {"s"};
  b.values = {{{1, 2, 3, 4, 10}, {2, 3}}};
  b.references = {{2.0, "paper: 2 mm"}};
  EXPECT_EQ(box_plot(b).pixels, box_plot(b).pixels);
}

TEST(Charts, BadArgumentsThrow) {
  BarChart c = two_bars();
  c.values = {{1.0}};
  EXPECT_THROW(bar_chart(c), std::invalid_argument);
  c = two_bars();
  c.values = {{1.0, 2.0}, {1.0, 2.0}};
  EXPECT_THROW(bar_chart(c), std::invalid_argument);
  c = two_bars();
  c.intervals = {{Interval{}}};
  EXPECT_THROW(bar_chart(c), std::invalid_argument);
  c = two_bars();
  c.labels = {{"a"}};
  EXPECT_THROW(bar_chart(c), std::invalid_argument);
  c = two_bars();
  c.width = 100;
  EXPECT_THROW(bar_chart(c), std::invalid_argument);
  c = two_bars();
  c.height = 179;
  EXPECT_THROW(bar_chart(c), std::invalid_argument);
  c = two_bars();
  c.y_min = 3.0;
  EXPECT_THROW(bar_chart(c), std::invalid_argument);
  BoxPlot b;
  b.groups = {"x"};
  b.series = {"s", "t"};
  b.values = {{{1.0}}};
  EXPECT_THROW(box_plot(b), std::invalid_argument);
}

TEST(Charts, EmptyChartsStillDrawTheirFrame) {
  BarChart c;
  c.title = "nothing yet";
  const Image<Rgb> img = bar_chart(c);
  EXPECT_EQ(img.width, 1024);
  EXPECT_GT(count(img, Rgb{30, 30, 30}), 100);  // axes and text
  BoxPlot b;
  b.groups = {"a", "b"};
  b.series = {""};
  b.values = {{{}, {kNaN}}};
  EXPECT_EQ(box_plot(b).height, 576);
}

TEST(Charts, TheSmallestSizeStillFitsEverything) {
  BarChart c = two_bars();
  c.series = {"ours", "paper"};
  c.values = {{1.0, 2.0}, {0.5, kNaN}};
  c.labels = {{"1", "2"}, {"3", ""}};
  c.x_label = "object";
  c.groups = {"household/soda_can C3", "mug\nupright"};
  c.width = 320;
  c.height = 180;
  c.colours = {kRed, kBlue};
  const Image<Rgb> img = bar_chart(c);
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(blobs(img, kRed).size(), 3u);  // a swatch and two bars
}

TEST(Charts, LongGroupNamesAndManyGroupsFit) {
  BarChart c;
  c.y_label = "success (%)";
  c.series = {"ours symmetry", "ours plain", "paper symmetry"};
  for (int g = 0; g < 24; ++g) c.groups.push_back("household/object_with_a_long_name_" + std::to_string(g) + " C3");
  c.values.assign(3, std::vector<double>(24, 50.0));
  const Image<Rgb> img = bar_chart(c);  // must not throw or draw outside the image
  EXPECT_EQ(img.width, 1024);
}

TEST(BoxStats, PercentilesInterpolateLinearly) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  v.push_back(kNaN);
  v.push_back(std::numeric_limits<double>::infinity());
  const BoxStats s = box_stats(v);
  EXPECT_EQ(s.n, 100u);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 100.0);
  EXPECT_NEAR(s.median, 50.5, 1e-12);
  EXPECT_NEAR(s.q1, 25.75, 1e-12);
  EXPECT_NEAR(s.q3, 75.25, 1e-12);
  EXPECT_NEAR(s.p5, 5.95, 1e-12);
  EXPECT_NEAR(s.p95, 95.05, 1e-12);
  const BoxStats one = box_stats({4.0});
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.p5, 4.0);
  EXPECT_DOUBLE_EQ(one.p95, 4.0);
  const BoxStats none = box_stats({kNaN});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.median));
}

TEST(Charts, BoxPlotGeometryFollowsThePercentiles) {
  BoxPlot b;
  b.title = "error per object";
  b.y_label = "error (mm)";
  b.groups = {"uniform", "missing"};
  b.series = {"ours"};
  std::vector<double> v;
  for (int i = 0; i <= 100; ++i) v.push_back(i);  // p5 5, q1 25, median 50, q3 75, p95 95
  v.push_back(150.0);                             // one outlier above the range: not drawn
  b.values = {{v, {}}};
  b.y_min = 0.0;
  b.y_max = 100.0;
  b.colours = {kBlue};
  b.references = {{60.0, "paper", kMagenta}};
  const Image<Rgb> img = box_plot(b);
  const std::vector<Blob> outline = blobs(img, kBlue);
  ASSERT_GE(outline.size(), 1u);
  // The first blue run is the box (the legend is absent with one series).
  const Blob& box = outline[0];
  const int q3_row = box.v0, q1_row = box.v1;
  const int cx = box.centre();
  int p95_row = -1, p5_row = -1;
  for (int v = 0; v < img.height; ++v)
    if (img.at(cx, v) == Rgb{40, 40, 40}) {
      if (p95_row < 0) p95_row = v;
      p5_row = v;
    }
  ASSERT_GE(p95_row, 0);
  const double per_unit = (q1_row - q3_row) / 50.0;  // px per mm from the box
  EXPECT_NEAR((p5_row - p95_row) / per_unit, 90.0, 1.5);
  EXPECT_NEAR((q3_row - p95_row) / per_unit, 20.0, 1.5);
  EXPECT_NEAR((p5_row - q1_row) / per_unit, 20.0, 1.5);
  // The median line (the series colour darkened: 0.55 × 200 = 110) sits halfway.
  const std::vector<Blob> median = blobs(img, Rgb{0, 0, 110});
  ASSERT_EQ(median.size(), 1u);
  EXPECT_NEAR(((median[0].v0 + median[0].v1) / 2.0 - q3_row) / per_unit, 25.0, 1.5);
  // The reference line is dashed across the plot at 60 mm.
  int ref_row = -1, ref_px = 0;
  for (int v = 0; v < img.height; ++v) {
    int n = 0;
    for (int u = 0; u < img.width; ++u) n += img.at(u, v) == kMagenta;
    if (n > ref_px) ref_px = n, ref_row = v;
  }
  EXPECT_NEAR((q1_row - ref_row) / per_unit, 35.0, 1.5);
  EXPECT_GT(ref_px, img.width / 3);
  EXPECT_LT(ref_px, img.width * 3 / 4);  // dashes, not a solid line
  // The empty group has no box.
  for (const Blob& r : outline) EXPECT_LT(r.u1, img.width / 2 + 40);
}

TEST(Charts, HersheyAsciiTransliterates) {
  EXPECT_EQ(hershey_ascii("error (mm)"), "error (mm)");
  EXPECT_EQ(hershey_ascii("a – b × c"), "a - b x c");
  EXPECT_EQ(hershey_ascii("angle (°)"), "angle (deg)");
  EXPECT_EQ(hershey_ascii("area (cm²)"), "area (cm^2)");
  EXPECT_EQ(hershey_ascii("±1 µm"), "+/-1 um");
  EXPECT_EQ(hershey_ascii("ψ ≤ θ"), "psi <= theta");
  EXPECT_EQ(hershey_ascii("caf\xc3\xa9 \xff"), "caf? ?");
  EXPECT_EQ(hershey_ascii("a\tb\nc"), "a b c");
}

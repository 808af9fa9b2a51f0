// Charts for a run's figures/: grouped bar charts and box plots drawn with OpenCV into an
// Image<Rgb>. Both share one frame (title, legend, y axis with round ticks and grid lines, group
// names and notes under the x axis, axis labels), laid out from the text sizes so nothing
// overlaps at any image size. Axis-aligned strokes (bars, boxes, grid, axes, error bars, dashes)
// are filled pixel rectangles, exact at integer coordinates and so testable to the pixel (an
// anti-aliased horizontal line smears over two rows); text and circles are anti-aliased.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "report/report.hpp"

namespace symgrasp::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const Rgb kWhite{255, 255, 255};
const Rgb kInk{30, 30, 30};        // text, axes
const Rgb kMuted{110, 110, 110};   // notes under the axis ("n=12", "n/a")
const Rgb kGrid{225, 225, 225};    // horizontal grid lines
const Rgb kWhisker{40, 40, 40};    // error bars

// Image<Rgb> stores R, G, B in memory order and the cv::Mat below is a plain 3-channel view of
// it, so a Scalar's channels go in as (r, g, b): no BGR swap here (write_png does that).
cv::Scalar scalar(Rgb c) { return cv::Scalar(c.r, c.g, c.b); }

Rgb mix(Rgb a, Rgb b, double t) {
  auto ch = [t](std::uint8_t x, std::uint8_t y) {
    return std::uint8_t(std::lround((1.0 - t) * x + t * y));
  };
  return {ch(a.r, b.r), ch(a.g, b.g), ch(a.b, b.b)};
}

// ---------------------------------------------------------------------------------------------
// Text.

struct Font {
  int face = cv::FONT_HERSHEY_SIMPLEX;
  double scale = 0.5;
  int thickness = 1;
};

struct TextSize {
  int width = 0, ascent = 0, descent = 0;  // pixels; ascent above the baseline, descent below
  int height() const { return ascent + descent; }
};

TextSize measure(const std::string& ascii, const Font& f) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(ascii, f.face, f.scale, f.thickness, &baseline);
  return {size.width, size.height, baseline};
}

/// Draws ASCII text with its baseline's left end at (x, baseline).
void put(cv::Mat& m, const std::string& ascii, int x, int baseline, const Font& f, Rgb c) {
  if (!ascii.empty())
    cv::putText(m, ascii, cv::Point(x, baseline), f.face, f.scale, scalar(c), f.thickness, cv::LINE_AA);
}

void put_centred(cv::Mat& m, const std::string& ascii, int cx, int baseline, const Font& f, Rgb c) {
  put(m, ascii, cx - measure(ascii, f).width / 2, baseline, f, c);
}

void put_right(cv::Mat& m, const std::string& ascii, int right, int baseline, const Font& f, Rgb c) {
  put(m, ascii, right - measure(ascii, f).width, baseline, f, c);
}

/// Draws text turned 90° counter-clockwise (reading bottom to top), centred on (cx, cy): drawn
/// upright on white, rotated, then combined by taking the darker pixel, so it composes with
/// whatever light background is already there.
void put_rotated(cv::Mat& m, const std::string& ascii, int cx, int cy, const Font& f, Rgb c) {
  if (ascii.empty()) return;
  const TextSize t = measure(ascii, f);
  cv::Mat upright(t.height() + 2, t.width + 2, CV_8UC3, scalar(kWhite));
  put(upright, ascii, 1, 1 + t.ascent, f, c);
  cv::Mat turned;
  cv::rotate(upright, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect want(cx - turned.cols / 2, cy - turned.rows / 2, turned.cols, turned.rows);
  const cv::Rect dst = want & cv::Rect(0, 0, m.cols, m.rows);
  if (dst.empty()) return;
  cv::Mat target = m(dst);
  cv::min(target, turned(cv::Rect(dst.x - want.x, dst.y - want.y, dst.width, dst.height)), target);
}

/// hershey_ascii line by line, keeping the '\n' breaks (group names may be given on two lines).
std::string hershey_ascii_lines(const std::string& text) {
  std::string out;
  std::size_t start = 0;
  for (std::size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1)
    out += hershey_ascii(text.substr(start, nl - start)) + '\n';
  return out + hershey_ascii(text.substr(start));
}

/// `text` cut with ".." to at most `max_width` pixels in `f` (whole if it fits).
std::string cut_to(const std::string& text, const Font& f, int max_width) {
  if (measure(text, f).width <= max_width) return text;
  std::string t = text;
  while (!t.empty() && measure(t + "..", f).width > max_width) t.pop_back();
  return t.empty() ? std::string() : t + "..";
}

/// The largest scale from `f.scale` down to `min_scale` (steps of 0.95) at which `text` fits
/// `max_width`; the text is then cut if it still does not fit.
std::pair<std::string, Font> fit(const std::string& text, Font f, double min_scale, int max_width) {
  while (measure(text, f).width > max_width && f.scale * 0.95 >= min_scale) f.scale *= 0.95;
  return {cut_to(text, f, max_width), f};
}

/// Splits `text` into lines at '\n', then wraps each line greedily to `max_width`, breaking at
/// spaces (dropped) or after a '/' (kept: "household/" + "soda_can", as object names read).
std::vector<std::string> wrap(const std::string& text, const Font& f, int max_width) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (true) {
    const std::size_t nl = text.find('\n', start);
    const std::string para = text.substr(start, nl == std::string::npos ? std::string::npos : nl - start);
    // Pieces with the separator that goes before each: "" after a '/', " " after a space.
    std::vector<std::pair<std::string, std::string>> pieces;
    std::string piece, before;
    for (char c : para) {
      if (c == ' ') {
        pieces.emplace_back(before, piece);
        piece.clear();
        before = " ";
      } else {
        piece += c;
        if (c == '/') {
          pieces.emplace_back(before, piece);
          piece.clear();
          before.clear();
        }
      }
    }
    if (!piece.empty() || pieces.empty()) pieces.emplace_back(before, piece);
    std::string line;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const auto& [sep, word] = pieces[k];
      const std::string joined = k == 0 ? word : line + sep + word;
      if (k > 0 && !line.empty() && measure(joined, f).width > max_width) {
        lines.push_back(line);
        line = word;
      } else {
        line = joined;
      }
    }
    lines.push_back(line);
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return lines;
}

// ---------------------------------------------------------------------------------------------
// Axis-aligned strokes as filled rectangles (inclusive pixel ranges, clipped by OpenCV).

void fill(cv::Mat& m, int x0, int y0, int x1, int y1, Rgb c) {
  if (x1 < x0) std::swap(x0, x1);
  if (y1 < y0) std::swap(y0, y1);
  cv::rectangle(m, cv::Point(x0, y0), cv::Point(x1, y1), scalar(c), cv::FILLED, cv::LINE_8);
}

void hline(cv::Mat& m, int x0, int x1, int y, int thickness, Rgb c) {
  fill(m, x0, y - (thickness - 1) / 2, x1, y + thickness / 2, c);
}

void vline(cv::Mat& m, int x, int y0, int y1, int thickness, Rgb c) {
  fill(m, x - (thickness - 1) / 2, y0, x + thickness / 2, y1, c);
}

// ---------------------------------------------------------------------------------------------
// The y axis: a range and round ticks.

struct Axis {
  double lo = 0.0, hi = 1.0;
  double step = 0.2;
  int decimals = 1;      // digits after the point in tick labels; -1 = %g (very large or small)
  std::vector<double> ticks;
};

/// 1, 2, 2.5 or 5 × 10^e, the round step nearest above span / target.
double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  const double m = r <= 1.0 ? 1.0 : r <= 2.0 ? 2.0 : r <= 2.5 ? 2.5 : r <= 5.0 ? 5.0 : 10.0;
  return m * mag;
}

/// The axis for data in [data_lo, data_hi] (NaN = no data) with the caller's fixed ends (NaN =
/// automatic). Automatic ends start from 0 unless the data go below it and are rounded outward
/// to the tick step.
Axis make_axis(double data_lo, double data_hi, double fixed_lo, double fixed_hi, int target_ticks,
               const char* what) {
  const bool auto_lo = std::isnan(fixed_lo), auto_hi = std::isnan(fixed_hi);
  if (!auto_lo && !std::isfinite(fixed_lo)) throw std::invalid_argument(std::string(what) + ": y_min must be finite or NaN");
  if (!auto_hi && !std::isfinite(fixed_hi)) throw std::invalid_argument(std::string(what) + ": y_max must be finite or NaN");
  const bool data = std::isfinite(data_lo) && std::isfinite(data_hi);
  Axis a;
  a.lo = auto_lo ? (data ? std::min(0.0, data_lo) : 0.0) : fixed_lo;
  a.hi = auto_hi ? (data ? data_hi : a.lo + 1.0) : fixed_hi;
  if (!(a.hi > a.lo)) {  // all values equal (or all zero), or one end fixed on the wrong side
    if (!auto_lo && !auto_hi)
      throw std::invalid_argument(std::string(what) + ": y_min must be below y_max");
    if (auto_hi) a.hi = a.lo + std::max(1.0, std::abs(a.lo));
    else a.lo = a.hi - std::max(1.0, std::abs(a.hi));
  }
  a.step = nice_step(a.hi - a.lo, target_ticks);
  // Rounded outward to whole steps; the epsilon keeps a value already on a step where it is.
  if (auto_lo) a.lo = std::floor(a.lo / a.step + 1e-9) * a.step;
  if (auto_hi) a.hi = std::ceil(a.hi / a.step - 1e-9) * a.step;
  for (long k = long(std::ceil(a.lo / a.step - 1e-9)); k <= long(std::floor(a.hi / a.step + 1e-9)); ++k)
    a.ticks.push_back(k == 0 ? 0.0 : double(k) * a.step);  // never "-0"
  const int e = int(std::floor(std::log10(a.step) + 1e-9));
  const bool two_and_a_half = std::abs(a.step / std::pow(10.0, e) - 2.5) < 1e-6;
  a.decimals = std::max(0, -e + (two_and_a_half ? 1 : 0));
  if (a.decimals > 6 || std::max(std::abs(a.lo), std::abs(a.hi)) >= 1e7) a.decimals = -1;
  return a;
}

std::string tick_label(double v, int decimals) {
  char buf[64];
  if (decimals < 0) std::snprintf(buf, sizeof buf, "%g", v);
  else std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// ---------------------------------------------------------------------------------------------
// The frame shared by both charts.

enum class Swatch { kFilled, kTintedBox };

struct FrameSpec {
  const char* what = "chart";  // for error messages
  std::string title, y_label, x_label;
  std::vector<std::string> groups;
  std::vector<std::string> series;
  std::vector<Rgb> colours;  // one per series
  Swatch swatch = Swatch::kFilled;
  double data_lo = kNaN, data_hi = kNaN, y_min = kNaN, y_max = kNaN;
  bool notes = false;       // reserve a row under the axis for per-bar notes
  bool top_labels = false;  // reserve a band above the plot for labels over bars at the top
  int width = 1024, height = 576;
};

struct LegendEntry {
  std::string text;
  Rgb colour;
  int x = 0, baseline = 0;  // swatch left edge, text baseline
};

struct Frame {
  double s = 1.0;
  Font title_font, legend_font, tick_font, label_font, x_label_font, group_font, note_font;
  int pad = 12, tick_len = 5;
  int label_band = 0;  // pixels above the plot kept free for bar labels
  cv::Rect plot;  // plot area; the x axis is its bottom row, the y axis its left column
  Axis axis;
  std::string title;
  int title_baseline = 0;
  std::vector<LegendEntry> legend;
  int swatch = 14;
  std::vector<std::vector<std::string>> group_lines;
  int group_top = 0, group_line_height = 0;
  int note_baseline = 0;
  std::string y_label, x_label;
  int x_label_baseline = 0;

  int top() const { return plot.y; }
  int bottom() const { return plot.y + plot.height - 1; }
  int left() const { return plot.x; }
  int right() const { return plot.x + plot.width - 1; }
  /// Row of value v (unclamped; fractional).
  double y_of(double v) const {
    return bottom() - (v - axis.lo) / (axis.hi - axis.lo) * (bottom() - top());
  }
  /// Row of v clamped to the plot, rounded.
  int row(double v) const { return int(std::lround(y_of(std::clamp(v, axis.lo, axis.hi)))); }
  /// Group g's slot: [x0, x1) in fractional columns, spanning the plot's width after the y axis.
  double slot_width() const { return double(right() - left()) / std::max<std::size_t>(1, group_lines.size()); }
  double slot_x0(std::size_t g) const { return left() + 1 + slot_width() * double(g); }
};

void check_size(const char* what, int width, int height) {
  if (width < 320 || width > 8192 || height < 180 || height > 8192)
    throw std::invalid_argument(std::string(what) + ": image size " + std::to_string(width) + " x " +
                                std::to_string(height) + " px is outside 320..8192 x 180..8192");
}

/// Space between stacked elements at scale s, px.
int gap_at(double s) { return std::max(2, int(std::lround(6 * s))); }

/// The frame's scale, fonts and spacings: below 0.7 of the default size, text would shrink past
/// easy reading, so it stops shrinking there and the plot gives up the room instead.
Frame scaled_frame(const FrameSpec& spec) {
  Frame f;
  const double s = std::clamp(std::min(spec.width / 1024.0, spec.height / 576.0), 0.7, 8.0);
  const int thick = std::max(1, int(std::lround(s)));
  f.s = s;
  f.title_font = {cv::FONT_HERSHEY_DUPLEX, 0.8 * s, thick};
  f.legend_font = {cv::FONT_HERSHEY_SIMPLEX, 0.5 * s, thick};
  f.tick_font = {cv::FONT_HERSHEY_SIMPLEX, 0.5 * s, thick};
  f.label_font = {cv::FONT_HERSHEY_SIMPLEX, 0.55 * s, thick};
  f.group_font = {cv::FONT_HERSHEY_SIMPLEX, 0.5 * s, thick};
  f.note_font = {cv::FONT_HERSHEY_SIMPLEX, 0.4 * s, thick};
  f.pad = std::max(4, int(std::lround(12 * s)));
  f.tick_len = std::max(3, int(std::lround(5 * s)));
  f.swatch = std::max(6, int(std::lround(14 * s)));
  return f;
}

/// The title at the top, from row y (shrunk to fit, then cut). \return the row under it.
int layout_title(const FrameSpec& spec, Frame& f, int y) {
  if (spec.title.empty()) return y;
  auto [text, font] = fit(hershey_ascii(spec.title), f.title_font, 0.5 * f.s, spec.width - 2 * f.pad);
  f.title = text;
  f.title_font = font;
  const TextSize t = measure(text, font);
  f.title_baseline = y + t.ascent;
  return y + t.height() + gap_at(f.s);
}

/// The legend (more than one series) from row y: greedy rows of entries, each row centred.
/// \return the row under it.
int layout_legend(const FrameSpec& spec, Frame& f, int y) {
  if (spec.series.size() <= 1) return y;
  const int W = spec.width, gap = gap_at(f.s);
  const TextSize probe = measure("Ag", f.legend_font);
  const int row_h = std::max(f.swatch, probe.height());
  const int entry_gap = 3 * gap, inner = gap;
  std::vector<std::vector<std::pair<LegendEntry, int>>> rows(1);  // (entry, width)
  std::vector<int> row_w(1, 0);
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    LegendEntry e;
    e.text = cut_to(hershey_ascii(spec.series[i]), f.legend_font, W - 2 * f.pad - f.swatch - inner);
    e.colour = spec.colours[i];
    const int w = f.swatch + inner + measure(e.text, f.legend_font).width;
    if (!rows.back().empty() && row_w.back() + entry_gap + w > W - 2 * f.pad) {
      rows.emplace_back();
      row_w.push_back(0);
    }
    row_w.back() += (rows.back().empty() ? 0 : entry_gap) + w;
    rows.back().emplace_back(e, w);
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    int x = (W - row_w[r]) / 2;
    for (auto& [e, w] : rows[r]) {
      e.x = x;
      e.baseline = y + (row_h + probe.ascent - probe.descent) / 2;
      x += w + entry_gap;
      f.legend.push_back(e);
    }
    y += row_h + gap;
  }
  return y;
}

/// Left of the plot: the y label (turned), the tick labels and the tick marks. \return the plot's
/// left column.
int layout_y_side(const FrameSpec& spec, Frame& f) {
  const int gap = gap_at(f.s);
  int x = f.pad;
  f.y_label = hershey_ascii(spec.y_label);
  if (!f.y_label.empty()) x += measure(f.y_label, f.label_font).height() + gap;
  int tick_w = 0;
  for (double t : f.axis.ticks) tick_w = std::max(tick_w, measure(tick_label(t, f.axis.decimals), f.tick_font).width);
  return x + tick_w + gap / 2 + f.tick_len;
}

/// Group names: one common font, the largest that fits every name in its slot on at most three
/// lines (wrapping at spaces), else the smallest with lines cut. \return the most lines a name has.
std::size_t layout_group_names(const FrameSpec& spec, Frame& f, int plot_left, int plot_right) {
  const std::size_t n_groups = spec.groups.size();
  const double slot = double(plot_right - plot_left) / std::max<std::size_t>(1, n_groups);
  const int max_w = std::max(8, int(slot * 0.94));
  std::vector<std::string> names;
  for (const std::string& g : spec.groups) names.push_back(hershey_ascii_lines(g));
  Font gf = f.group_font;
  const double min_scale = 0.35 * f.s;
  for (;;) {
    bool fits = true;
    f.group_lines.clear();
    for (const std::string& n : names) {
      std::vector<std::string> lines = wrap(n, gf, max_w);
      for (const std::string& l : lines) fits = fits && measure(l, gf).width <= max_w;
      fits = fits && lines.size() <= 3;
      f.group_lines.push_back(std::move(lines));
    }
    if (fits || gf.scale * 0.92 < min_scale) break;
    gf.scale *= 0.92;
  }
  for (auto& lines : f.group_lines) {
    if (lines.size() > 3) {
      lines.resize(3);
      lines[2] += "..";
    }
    for (std::string& l : lines) l = cut_to(l, gf, max_w);
  }
  f.group_font = gf;
  std::size_t max_lines = 0;
  for (const auto& lines : f.group_lines) max_lines = std::max(max_lines, lines.size());
  const TextSize gprobe = measure("Ag", gf);
  f.group_line_height = gprobe.height() + std::max(1, gap_at(f.s) / 3);
  return max_lines;
}

/// Bottom, upward: x label, group names (`max_lines` lines), notes, gap under the axis.
/// \return the plot's bottom row.
int layout_bottom(const FrameSpec& spec, Frame& f, int plot_left, int plot_right, std::size_t max_lines) {
  const int gap = gap_at(f.s);
  int yb = spec.height - f.pad;
  f.x_label = hershey_ascii(spec.x_label);
  if (!f.x_label.empty()) {
    auto [text, font] = fit(f.x_label, f.label_font, 0.4 * f.s, plot_right - plot_left);
    f.x_label = text;
    f.x_label_font = font;
    const TextSize t = measure(text, font);
    f.x_label_baseline = yb - t.descent;
    yb -= t.height() + gap;
  }
  yb -= int(max_lines) * f.group_line_height;
  f.group_top = yb;
  if (spec.notes) {
    const TextSize t = measure("n=0", f.note_font);
    f.note_baseline = yb - gap / 2 - t.descent;
    yb -= t.height() + gap / 2;
  }
  return yb - gap;
}

/// Lays the frame out from the text sizes, top (title, legend) and left (y axis) first, then the
/// group names in the slots that leaves, then the bottom band.
Frame layout(const FrameSpec& spec) {
  check_size(spec.what, spec.width, spec.height);
  Frame f = scaled_frame(spec);
  const double s = f.s;
  const int gap = gap_at(s);
  const int W = spec.width, H = spec.height;
  const int y = layout_legend(spec, f, layout_title(spec, f, f.pad));
  const TextSize tick_probe = measure("0", f.tick_font);
  int plot_top = y + gap + tick_probe.ascent / 2;  // room for the top tick label
  if (spec.top_labels) {
    f.label_band = measure("0/0", f.note_font).height() + std::max(2, int(std::lround(4 * s)));
    plot_top = std::max(plot_top, y + f.label_band);
  }

  // Ticks first, from an estimate of the plot's height (the exact height depends on the group
  // names, which depend on the slot width, which depends on the tick labels' width).
  const int target = std::clamp(int(std::lround(0.62 * H / (55.0 * s))), 3, 10);
  f.axis = make_axis(spec.data_lo, spec.data_hi, spec.y_min, spec.y_max, target, spec.what);
  const int plot_left = layout_y_side(spec, f);
  const int plot_right = W - 1 - std::max(f.pad, int(std::lround(20 * s)));
  if (plot_right - plot_left < 40)
    throw std::invalid_argument(std::string(spec.what) + ": " + std::to_string(W) + " px is too narrow for the labels");
  const std::size_t max_lines = layout_group_names(spec, f, plot_left, plot_right);
  const int plot_bottom = layout_bottom(spec, f, plot_left, plot_right, max_lines);
  if (plot_bottom - plot_top < 40)
    throw std::invalid_argument(std::string(spec.what) + ": " + std::to_string(H) + " px is too low for the labels");
  f.plot = cv::Rect(plot_left, plot_top, plot_right - plot_left + 1, plot_bottom - plot_top + 1);
  return f;
}

/// Grid lines behind the data.
void draw_grid(cv::Mat& m, const Frame& f) {
  for (double t : f.axis.ticks) {
    const int r = f.row(t);
    if (r < f.bottom()) hline(m, f.left() + 1, f.right(), r, 1, kGrid);
  }
}

/// Everything in front of the data: axes, ticks, labels, title, legend, group names.
void draw_frame(cv::Mat& m, const Frame& f, Swatch swatch) {
  const int thick = std::max(1, int(std::lround(f.s)));
  vline(m, f.left(), f.top(), f.bottom(), thick, kInk);
  hline(m, f.left(), f.right(), f.bottom(), thick, kInk);
  if (f.axis.lo < 0.0 && f.axis.hi > 0.0) hline(m, f.left(), f.right(), f.row(0.0), 1, kMuted);
  const TextSize tp = measure("0", f.tick_font);
  for (double t : f.axis.ticks) {
    const int r = f.row(t);
    hline(m, f.left() - f.tick_len, f.left() - 1, r, 1, kInk);
    put_right(m, tick_label(t, f.axis.decimals), f.left() - f.tick_len - std::max(2, f.tick_len / 2),
              r + tp.ascent / 2, f.tick_font, kInk);
  }
  if (!f.y_label.empty())
    put_rotated(m, f.y_label, f.pad + measure(f.y_label, f.label_font).height() / 2, f.top() + f.plot.height / 2,
                f.label_font, kInk);
  if (!f.title.empty()) put_centred(m, f.title, m.cols / 2, f.title_baseline, f.title_font, kInk);
  for (std::size_t i = 0; i < f.legend.size(); ++i) {
    const LegendEntry& e = f.legend[i];
    const TextSize t = measure("Ag", f.legend_font);
    const int sy = e.baseline - (t.ascent + f.swatch) / 2;
    if (swatch == Swatch::kFilled) {
      fill(m, e.x, sy, e.x + f.swatch - 1, sy + f.swatch - 1, e.colour);
    } else {
      fill(m, e.x, sy, e.x + f.swatch - 1, sy + f.swatch - 1, mix(e.colour, kWhite, 0.6));
      cv::rectangle(m, cv::Rect(e.x, sy, f.swatch, f.swatch), scalar(e.colour), thick, cv::LINE_8);
    }
    put(m, e.text, e.x + f.swatch + std::max(2, int(std::lround(6 * f.s))), e.baseline, f.legend_font, kInk);
  }
  const TextSize gp = measure("Ag", f.group_font);
  for (std::size_t g = 0; g < f.group_lines.size(); ++g) {
    const int cx = int(std::lround(f.slot_x0(g) + f.slot_width() / 2));
    for (std::size_t l = 0; l < f.group_lines[g].size(); ++l)
      put_centred(m, f.group_lines[g][l], cx, f.group_top + int(l) * f.group_line_height + gp.ascent, f.group_font, kInk);
  }
  if (!f.x_label.empty()) put_centred(m, f.x_label, f.left() + f.plot.width / 2, f.x_label_baseline, f.x_label_font, kInk);
}

void draw_references(cv::Mat& m, const Frame& f, const std::vector<ReferenceLine>& refs) {
  const int thick = std::max(1, int(std::lround(1.5 * f.s)));
  const int on = std::max(3, int(std::lround(9 * f.s))), off = std::max(2, int(std::lround(5 * f.s)));
  for (const ReferenceLine& ref : refs) {
    if (!std::isfinite(ref.value) || ref.value < f.axis.lo || ref.value > f.axis.hi) continue;
    const int r = f.row(ref.value);
    for (int x = f.left() + 1; x <= f.right(); x += on + off) hline(m, x, std::min(x + on - 1, f.right()), r, thick, ref.colour);
    const std::string label = hershey_ascii(ref.label);
    if (label.empty()) continue;
    const TextSize t = measure(label, f.note_font);
    // Above the line, or under it where the plot's top is too close.
    const int baseline = r - thick - 3 >= f.top() + t.ascent ? r - thick - 3 : r + thick + 3 + t.ascent;
    put_right(m, label, f.right() - std::max(2, int(std::lround(4 * f.s))), baseline, f.note_font, ref.colour);
  }
}

std::vector<Rgb> series_colours(const std::vector<Rgb>& given, std::size_t n) {
  const std::vector<Rgb>& from = given.empty() ? chart_palette() : given;
  std::vector<Rgb> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(from[i % from.size()]);
  return out;
}

/// Columns [x0, x1] (inclusive) of series i's bar in group g: the group's bars fill the middle
/// 80 % of its slot, with a small gap between neighbours where bars are wide enough for one.
std::pair<int, int> bar_columns(const Frame& f, std::size_t g, std::size_t i, std::size_t n_series) {
  const double block = 0.8 * f.slot_width();
  const double bw = block / double(std::max<std::size_t>(1, n_series));
  const double x0 = f.slot_x0(g) + 0.1 * f.slot_width() + bw * double(i);
  const int gap = bw >= 8.0 ? std::max(1, int(std::lround(bw * 0.06))) : 0;
  int c0 = int(std::lround(x0)) + gap, c1 = int(std::lround(x0 + bw)) - 1 - gap;
  if (c1 < c0) c1 = c0;
  return {c0, c1};
}

/// A per-bar note under the axis ("n/a", "n=12"), shortened to `fallback` if wider than the bar.
void draw_note(cv::Mat& m, const Frame& f, const std::string& note, const std::string& fallback,
               std::pair<int, int> cols) {
  const int w = cols.second - cols.first + 1;
  const int slack = std::max(4, int(std::lround(6 * f.s)));
  const std::string text = measure(note, f.note_font).width <= w + slack ? note : fallback;
  put_centred(m, text, (cols.first + cols.second) / 2, f.note_baseline, f.note_font, kMuted);
}

void update_range(double& lo, double& hi, double v) {
  if (!std::isfinite(v)) return;
  lo = std::isfinite(lo) ? std::min(lo, v) : v;
  hi = std::isfinite(hi) ? std::max(hi, v) : v;
}

/// \throws std::invalid_argument when the chart's values, intervals or labels are not one row per
/// series of one entry per group.
void check_bar_chart(const BarChart& chart) {
  const std::size_t ns = chart.series.size(), ng = chart.groups.size();
  auto bad = [](const std::string& msg) { return std::invalid_argument("bar_chart: " + msg); };
  if (chart.values.size() != ns)
    throw bad("values has " + std::to_string(chart.values.size()) + " series, series names " + std::to_string(ns));
  for (std::size_t i = 0; i < ns; ++i)
    if (chart.values[i].size() != ng)
      throw bad("values[" + std::to_string(i) + "] has " + std::to_string(chart.values[i].size()) +
                " entries for " + std::to_string(ng) + " groups");
  if (!chart.intervals.empty()) {
    if (chart.intervals.size() != ns) throw bad("intervals must be empty or one row per series");
    for (const auto& row : chart.intervals)
      if (row.size() != ng) throw bad("intervals must have one entry per group");
  }
  if (!chart.labels.empty()) {
    if (chart.labels.size() != ns) throw bad("labels must be empty or one row per series");
    for (const auto& row : chart.labels)
      if (row.size() != ng) throw bad("labels must have one entry per group");
  }
}

/// The bar chart's frame: its texts, the data range (bars from 0, interval ends, references),
/// notes where a value is missing and a band for bar labels where there are any.
FrameSpec bar_frame_spec(const BarChart& chart) {
  const std::size_t ns = chart.series.size(), ng = chart.groups.size();
  FrameSpec spec;
  spec.what = "bar_chart";
  spec.title = chart.title;
  spec.y_label = chart.y_label;
  spec.x_label = chart.x_label;
  spec.groups = chart.groups;
  spec.series = chart.series;
  spec.colours = series_colours(chart.colours, ns);
  spec.y_min = chart.y_min;
  spec.y_max = chart.y_max;
  spec.width = chart.width;
  spec.height = chart.height;
  bool any_label = false;
  for (std::size_t i = 0; i < ns; ++i)
    for (std::size_t g = 0; g < ng; ++g) {
      const double v = chart.values[i][g];
      if (!std::isfinite(v)) {
        spec.notes = true;
        continue;
      }
      update_range(spec.data_lo, spec.data_hi, v);
      update_range(spec.data_lo, spec.data_hi, 0.0);  // bars start at 0
      if (!chart.intervals.empty() && chart.intervals[i][g].valid()) {
        update_range(spec.data_lo, spec.data_hi, chart.intervals[i][g].lo);
        update_range(spec.data_lo, spec.data_hi, chart.intervals[i][g].hi);
      }
      any_label = any_label || (!chart.labels.empty() && !chart.labels[i][g].empty());
    }
  for (const ReferenceLine& r : chart.references) update_range(spec.data_lo, spec.data_hi, r.value);
  spec.top_labels = any_label;
  return spec;
}

/// The bars, from the value-0 row to each finite value's row (the axis row itself stays the
/// axis's).
void draw_bars(cv::Mat& m, const Frame& f, const BarChart& chart, const std::vector<Rgb>& colours) {
  const std::size_t ns = chart.series.size(), ng = chart.groups.size();
  const int base = f.row(0.0);
  for (std::size_t i = 0; i < ns; ++i)
    for (std::size_t g = 0; g < ng; ++g) {
      const double v = chart.values[i][g];
      const auto cols = bar_columns(f, g, i, ns);
      if (!std::isfinite(v)) continue;
      const int r = f.row(v);
      // Rows [top, base) for a positive bar: its height in pixels is base − row(v), proportional
      // to the value on the axis.
      if (r < base) fill(m, cols.first, r, cols.second, base - 1, colours[i]);
      else if (r > base) fill(m, cols.first, base + 1, cols.second, r, colours[i]);
    }
}

/// Over the bars: "n/a" notes for missing values, error bars with caps, and the labels above the
/// bars (or their error bars), kept inside the label band.
void draw_bar_marks(cv::Mat& m, const Frame& f, const BarChart& chart) {
  const std::size_t ns = chart.series.size(), ng = chart.groups.size();
  const int base = f.row(0.0);
  const int thick = std::max(1, int(std::lround(f.s)));
  for (std::size_t i = 0; i < ns; ++i)
    for (std::size_t g = 0; g < ng; ++g) {
      const double v = chart.values[i][g];
      const auto cols = bar_columns(f, g, i, ns);
      const int cx = (cols.first + cols.second) / 2;
      if (!std::isfinite(v)) {
        draw_note(m, f, "n/a", "-", cols);
        continue;
      }
      int top = f.row(v);
      if (v < 0.0) top = base;
      if (!chart.intervals.empty() && chart.intervals[i][g].valid()) {
        const Interval& in = chart.intervals[i][g];
        const int r_lo = f.row(std::min(in.lo, in.hi)), r_hi = f.row(std::max(in.lo, in.hi));
        const int half_cap = std::max(2, std::min((cols.second - cols.first) / 4, int(std::lround(7 * f.s))));
        vline(m, cx, r_hi, r_lo, thick, kWhisker);
        hline(m, cx - half_cap, cx + half_cap, r_hi, thick, kWhisker);
        hline(m, cx - half_cap, cx + half_cap, r_lo, thick, kWhisker);
        top = std::min(top, r_hi);
      }
      if (!chart.labels.empty() && !chart.labels[i][g].empty()) {
        const std::string text = hershey_ascii(chart.labels[i][g]);
        const TextSize t = measure(text, f.note_font);
        const int baseline = std::max(top - std::max(2, int(std::lround(4 * f.s))) - t.descent,
                                      f.top() - f.label_band + t.ascent);
        put_centred(m, text, cx, baseline, f.note_font, kInk);
      }
    }
}

/// Linear interpolation between order statistics of sorted `x` (Hyndman–Fan type 7).
double percentile(const std::vector<double>& x, double p) {
  const double h = (double(x.size()) - 1.0) * p;
  const std::size_t lo = std::size_t(std::floor(h));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  return x[lo] + (h - double(lo)) * (x[hi] - x[lo]);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string hershey_ascii(const std::string& utf8) {
  std::string out;
  for (std::size_t i = 0; i < utf8.size();) {
    const auto b = static_cast<unsigned char>(utf8[i]);
    // Decode one code point; malformed sequences count as one unknown byte.
    std::uint32_t cp = 0;
    std::size_t len = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    if (len == 0 || i + len > utf8.size()) {
      out += '?';
      ++i;
      continue;
    }
    cp = len == 1 ? b : len == 2 ? (b & 0x1Fu) : len == 3 ? (b & 0x0Fu) : (b & 0x07u);
    bool ok = true;
    for (std::size_t k = 1; k < len; ++k) {
      const auto c = static_cast<unsigned char>(utf8[i + k]);
      if ((c >> 6) != 0x2) ok = false;
      cp = (cp << 6) | (c & 0x3Fu);
    }
    if (!ok) {
      out += '?';
      ++i;
      continue;
    }
    i += len;
    if (cp >= 32 && cp < 127) { out += char(cp); continue; }
    switch (cp) {
      case '\t': case '\n': case '\r': case 0xA0: case 0x2009: case 0x202F: out += ' '; break;
      case 0x2010: case 0x2011: case 0x2013: case 0x2014: case 0x2212: out += '-'; break;
      case 0xD7: out += 'x'; break;
      case 0xB0: out += "deg"; break;
      case 0xB1: out += "+/-"; break;
      case 0xB5: case 0x3BC: out += 'u'; break;
      case 0xB2: out += "^2"; break;
      case 0xB3: out += "^3"; break;
      case 0xB7: case 0x22C5: out += '*'; break;
      case 0x2264: out += "<="; break;
      case 0x2265: out += ">="; break;
      case 0x2248: out += '~'; break;
      case 0x2026: out += "..."; break;
      case 0x2018: case 0x2019: case 0x2032: out += '\''; break;
      case 0x201C: case 0x201D: out += '"'; break;
      case 0x2192: out += "->"; break;
      case 0x2190: out += "<-"; break;
      case 0x3B1: out += "alpha"; break;
      case 0x3B2: out += "beta"; break;
      case 0x3B3: out += "gamma"; break;
      case 0x394: out += "Delta"; break;
      case 0x3B8: out += "theta"; break;
      case 0x3C0: out += "pi"; break;
      case 0x3C3: out += "sigma"; break;
      case 0x3C6: out += "phi"; break;
      case 0x3C8: out += "psi"; break;
      default: out += '?'; break;
    }
  }
  return out;
}

const std::vector<Rgb>& chart_palette() {
  static const std::vector<Rgb> palette{{0, 114, 178},  {230, 159, 0},  {0, 158, 115},   {213, 94, 0},
                                        {86, 180, 233}, {204, 121, 167}, {240, 228, 66}, {120, 120, 120}};
  return palette;
}

Image<Rgb> bar_chart(const BarChart& chart) {
  check_bar_chart(chart);
  const FrameSpec spec = bar_frame_spec(chart);
  const Frame f = layout(spec);
  Image<Rgb> image(chart.width, chart.height, kWhite);
  cv::Mat m(image.height, image.width, CV_8UC3, image.pixels.data());
  draw_grid(m, f);
  draw_bars(m, f, chart, spec.colours);
  draw_references(m, f, chart.references);
  draw_bar_marks(m, f, chart);
  draw_frame(m, f, Swatch::kFilled);
  return image;
}

BoxStats box_stats(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
               values.end());
  BoxStats s;
  s.n = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.min = values.front();
  s.max = values.back();
  s.p5 = percentile(values, 0.05);
  s.q1 = percentile(values, 0.25);
  s.median = percentile(values, 0.5);
  s.q3 = percentile(values, 0.75);
  s.p95 = percentile(values, 0.95);
  return s;
}

Image<Rgb> box_plot(const BoxPlot& plot) {
  const std::size_t ns = plot.series.size(), ng = plot.groups.size();
  if (plot.values.size() != ns)
    throw std::invalid_argument("box_plot: values has " + std::to_string(plot.values.size()) +
                                " series, series names " + std::to_string(ns));
  for (std::size_t i = 0; i < ns; ++i)
    if (plot.values[i].size() != ng)
      throw std::invalid_argument("box_plot: values[" + std::to_string(i) + "] has " +
                                  std::to_string(plot.values[i].size()) + " samples for " +
                                  std::to_string(ng) + " groups");
  FrameSpec spec;
  spec.what = "box_plot";
  spec.title = plot.title;
  spec.y_label = plot.y_label;
  spec.x_label = plot.x_label;
  spec.groups = plot.groups;
  spec.series = plot.series;
  spec.colours = series_colours(plot.colours, ns);
  spec.swatch = Swatch::kTintedBox;
  spec.y_min = plot.y_min;
  spec.y_max = plot.y_max;
  spec.width = plot.width;
  spec.height = plot.height;
  spec.notes = plot.show_counts;
  std::vector<std::vector<BoxStats>> stats(ns);
  for (std::size_t i = 0; i < ns; ++i)
    for (std::size_t g = 0; g < ng; ++g) {
      const BoxStats b = box_stats(plot.values[i][g]);
      stats[i].push_back(b);
      if (b.n == 0) {
        spec.notes = true;
        continue;
      }
      update_range(spec.data_lo, spec.data_hi, plot.show_outliers ? b.min : b.p5);
      update_range(spec.data_lo, spec.data_hi, plot.show_outliers ? b.max : b.p95);
    }
  for (const ReferenceLine& r : plot.references) update_range(spec.data_lo, spec.data_hi, r.value);
  if (std::isfinite(spec.data_lo) && spec.data_lo >= 0.0) spec.data_lo = 0.0;  // errors: from 0
  const Frame f = layout(spec);

  Image<Rgb> image(plot.width, plot.height, kWhite);
  cv::Mat m(image.height, image.width, CV_8UC3, image.pixels.data());
  draw_grid(m, f);
  const int thick = std::max(1, int(std::lround(1.5 * f.s)));
  const int median_thick = std::max(2, int(std::lround(3 * f.s)));
  const int radius = std::max(2, int(std::lround(2.5 * f.s)));
  for (std::size_t i = 0; i < ns; ++i)
    for (std::size_t g = 0; g < ng; ++g) {
      const BoxStats& b = stats[i][g];
      auto cols = bar_columns(f, g, i, ns);
      // A box narrower than its slot share reads better; at most 70 px at the default size.
      const int full = cols.second - cols.first + 1;
      const int w = std::max(3, std::min(int(full * 0.75), int(std::lround(70 * f.s))));
      const int cx = (cols.first + cols.second) / 2;
      cols = {cx - w / 2, cx - w / 2 + w - 1};
      if (b.n == 0) {
        draw_note(m, f, "n/a", "-", cols);
        continue;
      }
      const Rgb c = spec.colours[i];
      const int r_p5 = f.row(b.p5), r_q1 = f.row(b.q1), r_med = f.row(b.median), r_q3 = f.row(b.q3),
                r_p95 = f.row(b.p95);
      const int half_cap = std::max(2, w / 4);
      vline(m, cx, r_p95, r_q3, thick, kWhisker);
      vline(m, cx, r_q1, r_p5, thick, kWhisker);
      hline(m, cx - half_cap, cx + half_cap, r_p95, thick, kWhisker);
      hline(m, cx - half_cap, cx + half_cap, r_p5, thick, kWhisker);
      fill(m, cols.first, r_q3, cols.second, r_q1, mix(c, kWhite, 0.6));
      cv::rectangle(m, cv::Point(cols.first, r_q3), cv::Point(cols.second, r_q1), scalar(c), thick, cv::LINE_8);
      hline(m, cols.first, cols.second, r_med, median_thick, mix(c, Rgb{0, 0, 0}, 0.45));
      if (plot.show_outliers)
        for (double v : plot.values[i][g])
          if (std::isfinite(v) && (v < b.p5 || v > b.p95) && v >= f.axis.lo && v <= f.axis.hi)
            cv::circle(m, cv::Point(cx, int(std::lround(f.y_of(v)))), radius, scalar(c), 1, cv::LINE_AA);
      if (plot.show_counts) draw_note(m, f, "n=" + std::to_string(b.n), std::to_string(b.n), cols);
    }
  draw_references(m, f, plot.references);  // over the boxes, like the bar chart's
  draw_frame(m, f, Swatch::kTintedBox);
  return image;
}

}  // namespace symgrasp::report

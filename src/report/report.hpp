// symgrasp report: offscreen figures without a display. An OpenGL 3.3 core-profile renderer on
// OSMesa (Mesa's software rasteriser, llvmpipe), PNG output through OpenCV, and small image
// helpers for multi-panel figures.
//
// Units and frames: every geometry argument is in metres in the world frame (docs/CONVENTIONS.md
// §2: +x away from the robot, +y to its left, +z up, table top z = 0); widths and sizes on screen
// are in pixels. Cameras follow the OpenCV convention (x right, y down, z forward) and the
// project's pixel convention: pixel (u, v) (column, row) is centred at image coordinates (u, v),
// so a world point lands exactly on the pixel `Intrinsics::project` gives.
//
// Ownership: a Renderer owns one OSMesa context and its GL objects; geometry passed to draw calls
// is copied (uploaded) at once, so callers may free it on return. Images are plain values.
//
// docs/BUILDING.md, pitfall 4: OSMesa renders black, silently, when the system libGL is linked before
// it. This module links libOSMesa only (never OpenGL::GL, GLEW or VTK), resolves every GL entry
// point through OSMesaGetProcAddress (so a libGL pulled into the process by something else cannot
// intercept the calls) and checks glGetString(GL_VERSION) at start-up.
//
// Besides rendering: charts drawn with OpenCV (charts.cpp), figure files with thumbnails for the
// page (figures.cpp) and the run's offline HTML page (html.cpp), which together make a run's
// `figures/` and `index.html` (docs/CONVENTIONS.md §9). tests/report/check_page.py loads such a
// page in headless Chromium and fails on console errors, broken images or a page without tables.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/core.hpp"

namespace symgrasp::report {

/// 8-bit RGB pixel, in this order (not OpenCV's BGR).
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Rgb& o) const { return !(*this == o); }
};

/// Colour with components in 0..1. Written to 8 bits as round(255·c) with no gamma encoding:
/// Colour{0.2f, 0.4f, 0.8f} reads back as Rgb{51, 102, 204}. `a` < 1 blends over what was drawn
/// before (source-over).
struct Colour {
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;
};

/// Pinhole camera for figures, OpenCV convention like the simulated Kinect (sim's sensor).
struct RenderCamera {
  /// Camera pose (maps camera coordinates to world). Default: the Kinect's view of cell C3
  /// (`default_world_T_camera()`).
  Pose world_T_camera = look_at(Vec3(-0.15, 0, 0.75), Vec3(0.35, 0, 0));
  /// Pixels; pixel (u, v) centred at image coordinates (u, v). Default: Kinect v1, 640 × 480,
  /// f = 525 px. When the renderer's size differs, the intrinsics are scaled to it (see
  /// `Renderer::set_camera`).
  Intrinsics intrinsics;
  double near = 0.05;  ///< near clipping distance along the optical axis, m
  double far = 10.0;   ///< far clipping distance along the optical axis, m

  /// \brief A camera at `eye` looking at `target` (image up as close to world +z as possible).
  /// \param eye, target world points, metres; must differ.
  /// \param width, height image size, pixels (>= 1).
  /// \param vertical_fov_deg full vertical field of view, degrees in (0, 180); square pixels.
  /// The principal point is the image centre ((width − 1)/2, (height − 1)/2) under the
  /// pixel-centre convention, so `target` projects to the middle of the image; fy is set so that
  /// the image's top and bottom edges (v = −0.5 and v = height − 0.5) lie at ±fov/2.
  /// Throws std::invalid_argument for a bad size, field of view or eye == target.
  static RenderCamera looking_at(const Vec3& eye, const Vec3& target, int width, int height,
                                 double vertical_fov_deg);
};

/// \brief The 4 × 4 matrix taking homogeneous world points to OpenGL clip coordinates for a
/// `width` × `height` viewport, built from the intrinsics exactly (no field-of-view
/// approximation). After the divide, window x = u + 0.5 and window y = height − (v + 0.5) for the
/// pixel (u, v) that `Intrinsics::project` gives (GL's pixel centres sit at half-integers and its
/// rows go bottom-up; Renderer::read flips them). Depth maps [near, far] to NDC [−1, 1].
/// `camera.intrinsics` is scaled to `width` × `height` first (as in Renderer::set_camera).
Eigen::Matrix4d clip_T_world(const RenderCamera& camera, int width, int height);

/// \brief Intrinsics rescaled from their own size to `width` × `height` pixels, keeping the
/// pixel-centre convention: u' + 0.5 = (u + 0.5)·width/intrinsics.width (same for v). Identity
/// when the sizes agree.
Intrinsics scaled_intrinsics(const Intrinsics& intrinsics, int width, int height);

/// Offscreen renderer: one OSMesa OpenGL 3.3 core-profile context drawing into its own
/// framebuffer object. Not thread-safe; use one per thread (each call makes its context current
/// on the calling thread, so several Renderers may be interleaved on one thread).
///
/// Draw order: depth testing is on; opaque geometry may be drawn in any order. Geometry with
/// alpha < 1 is blended without writing depth, so draw it after the opaque geometry it should
/// show; overlapping translucent surfaces blend in submission order.
class Renderer {
 public:
  /// \brief Creates the context and compiles the shaders.
  /// \param width, height image size, pixels, 1..8192.
  /// \param samples multisample anti-aliasing samples per pixel; 1 (default) = none, so silhouette
  /// pixels are exactly the pixels whose centres the geometry covers; 4 gives smoother figures.
  /// The camera starts as RenderCamera{} (scaled to this size); the image starts cleared to white.
  /// Throws std::runtime_error naming the problem (bad size, no OSMesa 3.3 core context, GL entry
  /// point missing, glGetString(GL_VERSION) null, shader or framebuffer failure).
  Renderer(int width, int height, int samples = 1);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const;
  int height() const;
  int samples() const;
  /// The camera as set (intrinsics as given, not scaled).
  const RenderCamera& camera() const;

  /// \brief Sets the view. The projection comes from `camera.intrinsics` exactly (clip_T_world);
  /// intrinsics of another size than the renderer's are scaled to it (scaled_intrinsics), so a
  /// 640 × 480 Kinect camera renders the same view at 1280 × 960.
  /// Throws std::invalid_argument when near/far are not 0 < near < far or fx, fy are not > 0.
  void set_camera(const RenderCamera& camera);

  /// \brief Clears colour and depth. \param background default opaque white.
  void clear(const Colour& background = {1.0f, 1.0f, 1.0f, 1.0f});

  /// \brief Draws a triangle mesh (world frame, metres) flat-shaded with per-face normals:
  /// ambient 0.35 + Lambert 0.65 from a light near the camera (a headlight tilted up and to the
  /// left). Lit from either side (open meshes show their inside). `c.a` < 1 blends.
  void draw_mesh(const Mesh& world_mesh, const Colour& c);

  /// \brief Draws points as round dots of `size_px` pixels (default 3; squares below 3 px),
  /// unlit, in one colour. Points are nudged 0.2 % of their distance toward the camera along their
  /// viewing rays, so a cloud sampled on a drawn surface shows on it without moving on screen.
  void draw_points(const std::vector<Vec3>& world_points, const Colour& c, float size_px = 3.0f);

  /// \brief Draws a cloud's points with one colour per point (`per_point.size() == cloud.size()`)
  /// or one colour for all (`per_point.size() == 1`). With normals (`cloud.has_normals()`) the
  /// dots are lit like surfaces (two-sided); without, they are flat.
  /// Throws std::invalid_argument for any other number of colours.
  void draw_points(const Cloud& cloud, const std::vector<Colour>& per_point, float size_px = 3.0f);

  /// \brief Draws line segments (world frame) as screen-aligned quads `width_px` pixels wide with
  /// square caps, built by a geometry shader (core profile forbids relying on wide GL lines), so
  /// any width works. Segments are clipped at the near plane; nudged toward the camera like
  /// points so that lines on drawn surfaces stay visible.
  void draw_lines(const std::vector<std::pair<Vec3, Vec3>>& segments, const Colour& c,
                  float width_px = 2.0f);

  /// \brief Draws a solid oriented box (gripper finger and palm glyphs, obstacles), shaded like a
  /// mesh. \param world_T_box box centre and axes; \param half_extents half sizes along the box's
  /// x, y, z, metres (> 0).
  void draw_box(const Pose& world_T_box, const Vec3& half_extents, const Colour& c);

  /// \brief Draws the table as a slab 2 cm thick whose top is z = 0, over x ∈ [x0, x1],
  /// y ∈ [y0, y1] (metres, world). Throws std::invalid_argument unless x0 < x1 and y0 < y1.
  void draw_table(double x0, double x1, double y0, double y1, const Colour& c);

  /// \brief The image so far, rows top-down (OpenCV order), multisamples resolved. Waits for the
  /// rendering to finish.
  Image<Rgb> read() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// \brief Writes `image` as an 8-bit RGB PNG through a temporary file and a rename (a killed run
/// never leaves half a file). Creates missing parent folders. Throws std::runtime_error naming the
/// path when the image is empty, cannot be encoded or the file cannot be written.
void write_png(const Image<Rgb>& image, const std::filesystem::path& path);

/// \brief Places `panels` left to right with `gap_px` pixels (default 8) of `background`
/// (default white) between them, for paper-like multi-panel figures. Panels of different heights
/// are centred vertically and padded with `background`. An empty list gives an empty image.
Image<Rgb> side_by_side(const std::vector<Image<Rgb>>& panels, int gap_px = 8,
                        Rgb background = {255, 255, 255});

/// \brief Shrinks `image` to `max_width` pixels wide keeping its aspect ratio (cv::resize with
/// INTER_AREA, which averages rather than aliases); an image already that narrow is returned
/// unchanged. Throws std::invalid_argument when max_width < 1.
Image<Rgb> thumbnail(const Image<Rgb>& image, int max_width);

// ---------------------------------------------------------------------------------------------
// Charts (charts.cpp): bar charts and box plots drawn with OpenCV into an Image<Rgb> for
// write_png: anti-aliased Hershey text and circles; bars, boxes, grid, axes and error bars as
// exact pixel rectangles (crisp, and measurable in tests). Sizes are pixels; values are in the
// unit the axis label names (reports use docs/CONVENTIONS.md §1 units: "error (mm)",
// "time (ms)", "success (%)"). Text and strokes scale with the image by
// s = max(0.7, min(width / 1024, height / 576)); tick labels are Hershey Simplex at 0.5·s (digits
// about 11 px tall at the default size). The output depends on the arguments only (no clock, no
// randomness, no system fonts).

/// \brief `utf8` as the printable ASCII Hershey fonts can draw: common report characters are
/// transliterated ("–", "—" and "−" → "-", "×" → "x", "°" → "deg", "±" → "+/-", "µ" → "u",
/// "²" → "^2", "³" → "^3", "·" → "*", "≤" → "<=", "≥" → ">=", "…" → "...", curly quotes → straight,
/// Greek α β γ Δ θ π σ φ ψ → their names); tabs and newlines become spaces and anything else
/// outside ASCII 32..126 becomes "?".
std::string hershey_ascii(const std::string& utf8);

/// An error bar [lo, hi] in the axis unit (e.g. a 95 % Wilson interval of a success rate).
/// Either end not finite (NaN) = no error bar.
struct Interval {
  double lo = std::numeric_limits<double>::quiet_NaN();
  double hi = std::numeric_limits<double>::quiet_NaN();
  bool valid() const { return std::isfinite(lo) && std::isfinite(hi); }
};

/// A horizontal dashed line across the plot at `value` (axis unit), e.g. the paper's 2 mm, with
/// `label` right-aligned just above it. Included in an automatic axis range.
struct ReferenceLine {
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string label;
  Rgb colour{200, 30, 30};
};

/// Default series colours: the Okabe–Ito colour-blind-safe palette (blue, orange, bluish green,
/// vermillion, sky blue, reddish purple, yellow, grey), repeated when there are more series.
const std::vector<Rgb>& chart_palette();

/// A grouped bar chart: `groups` along x (objects, object × location, ...), one bar per series in
/// each group ("ours symmetry", "ours plain", "paper symmetry").
struct BarChart {
  std::string title;    ///< centred on top
  std::string y_label;  ///< with its unit: "success rate (%)"
  std::string x_label;  ///< optional, under the group names
  /// Group names under the x axis. '\n' breaks a name; names too wide for their slot wrap at
  /// spaces and after '/' (up to three lines), then all shrink together (down to 0.35·s), then
  /// are cut with "..".
  std::vector<std::string> groups;
  /// Series names, shown in a legend under the title when there is more than one series.
  std::vector<std::string> series;
  /// values[series][group] in the axis unit; NaN (or ±Inf) = missing: no bar, and "n/a" (or "-"
  /// where that is too wide) under the axis at its place. Bars start at 0 (or at the axis end
  /// nearer 0).
  std::vector<std::vector<double>> values;
  /// Empty, or intervals[series][group]: error bars with caps (invalid ones are not drawn).
  std::vector<std::vector<Interval>> intervals;
  /// Empty, or labels[series][group]: small text above each bar (a grasp count, "12/20"); "" = none.
  std::vector<std::vector<std::string>> labels;
  std::vector<ReferenceLine> references;
  /// Axis range in the axis unit. NaN ends are automatic: y_min = 0, or a round number below the
  /// smallest value, interval end or reference when one is negative; y_max = a round number at or
  /// above the largest. Explicit ends are used exactly (ticks fall on round numbers inside them);
  /// bars beyond them are cut at the plot's edge. Bar labels get a band above the plot, so a
  /// label over a bar at y_max stays readable.
  double y_min = std::numeric_limits<double>::quiet_NaN();
  double y_max = std::numeric_limits<double>::quiet_NaN();
  std::vector<Rgb> colours;  ///< per series; empty = chart_palette()
  int width = 1024, height = 576;  ///< pixels, 320..8192 × 180..8192
};

/// \brief Draws `chart` on white: title, legend (> 1 series), light horizontal grid lines at the
/// y ticks, bars, reference lines, error bars, bar labels, axes with tick labels rounded to the
/// tick step (0, 0.5, 1.0, ... or 0, 20, 40, ...), group names and axis labels.
/// Throws std::invalid_argument when the sizes disagree (values is not series × groups, intervals
/// or labels neither empty nor series × groups), the image size is out of range, y_min >= y_max,
/// or the labels leave no room for the plot.
Image<Rgb> bar_chart(const BarChart& chart);

/// The statistics a box plot draws, of the finite values given. Percentiles interpolate linearly
/// between order statistics (Hyndman–Fan type 7, numpy's default). All NaN when n = 0.
struct BoxStats {
  std::size_t n = 0;  ///< finite values used
  double min = std::numeric_limits<double>::quiet_NaN();
  double p5 = std::numeric_limits<double>::quiet_NaN();
  double q1 = std::numeric_limits<double>::quiet_NaN();
  double median = std::numeric_limits<double>::quiet_NaN();
  double q3 = std::numeric_limits<double>::quiet_NaN();
  double p95 = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};

/// \brief BoxStats of the finite entries of `values` (NaN and ±Inf are skipped).
BoxStats box_stats(std::vector<double> values);

/// Box plots: per group (object) and series (method) a distribution, e.g. error in mm per object.
struct BoxPlot {
  std::string title, y_label, x_label;  ///< as in BarChart; y_label with its unit: "error (mm)"
  std::vector<std::string> groups;      ///< as in BarChart
  std::vector<std::string> series;      ///< legend when > 1; one series may be unnamed ("")
  /// values[series][group]: the samples of one box (non-finite entries are skipped); an empty
  /// (or all non-finite) sample is missing and shows "n/a" under the axis.
  std::vector<std::vector<std::vector<double>>> values;
  std::vector<ReferenceLine> references;  ///< e.g. {2.0, "paper: 2 mm"}
  /// Axis range; NaN ends automatic as in BarChart (0 unless a value is negative; the top covers
  /// the largest drawn point: whisker end, or outlier when shown).
  double y_min = std::numeric_limits<double>::quiet_NaN();
  double y_max = std::numeric_limits<double>::quiet_NaN();
  bool show_counts = true;    ///< "n=12" under each box
  bool show_outliers = true;  ///< values outside the 5th..95th percentile whiskers as small circles
  std::vector<Rgb> colours;   ///< per series; empty = chart_palette()
  int width = 1024, height = 576;  ///< pixels, 320..8192 × 180..8192
};

/// \brief Draws `plot` on white: per box the interquartile range (q1..q3) filled with a light
/// tint of the series colour and outlined in it, the median as a thick dark line, whiskers with
/// caps at the 5th and 95th percentiles, outliers, reference lines, legend, axes and labels as in
/// bar_chart. Throws std::invalid_argument as bar_chart does.
Image<Rgb> box_plot(const BoxPlot& plot);

// ---------------------------------------------------------------------------------------------
// Figure files for the page (figures.cpp). A figure is a full-size PNG and a thumbnail, both at
// paths relative to the page's folder (the run's results/<name>/): "figures/x.png" and its
// thumbnail "figures/thumbs/x.png". Paths must pass is_page_relative (std::invalid_argument
// otherwise), so a page and its figures can be moved or archived as one folder.

/// \brief Whether `path` is a page-relative path a Figure may use: not empty, components
/// separated by '/', none of them empty, "." or ".."; not absolute; no backslash, ':' (a URL
/// scheme or drive letter) or control character.
bool is_page_relative(const std::string& path);

/// Thumbnail width used by default, pixels: two figures side by side on a 1000 px wide page.
constexpr int kThumbnailWidth = 480;

/// A figure on the page. Paths are relative to the page (URL paths; html_page percent-encodes
/// them); the thumbnail's size is its PNG's, so the page can lay out before images load.
struct Figure {
  std::string image;      ///< full-size PNG: "figures/x.png"
  std::string thumbnail;  ///< its thumbnail: "figures/thumbs/x.png" (thumbnail_path)
  int thumb_width = 0, thumb_height = 0;  ///< pixels of the thumbnail PNG, > 0
  std::string caption;    ///< under the thumbnail
  std::string alt;        ///< alternative text; "" = the caption
};

/// \brief Where a figure's thumbnail goes: a "thumbs" folder beside the image, same file name.
/// "figures/x.png" → "figures/thumbs/x.png"; "figures/t2/a.png" → "figures/t2/thumbs/a.png".
std::string thumbnail_path(const std::string& relative_image);

/// \brief Writes `image` to page_dir/relative_path (write_png) and its thumbnail (thumbnail(),
/// at most `thumb_width` px wide; an image that narrow is copied as is) to
/// page_dir/thumbnail_path(relative_path), and returns the Figure for a Section.
/// Throws std::invalid_argument for a bad relative path or thumb_width < 1, std::runtime_error
/// (from write_png) when a file cannot be written.
Figure write_figure(const Image<Rgb>& image, const std::filesystem::path& page_dir,
                    const std::string& relative_path, const std::string& caption,
                    int thumb_width = kThumbnailWidth);

/// A PNG already written under the page's folder, and its caption.
struct FigureFile {
  std::string image;  ///< relative to the page folder: "figures/x.png"
  std::string caption;
};

/// \brief For PNGs already written (by another tool, or an earlier run): reads each
/// page_dir/file.image, writes its thumbnail as write_figure does and returns the Figures in the
/// same order. Throws std::runtime_error naming the file when it cannot be read as an image.
std::vector<Figure> write_thumbnails(const std::filesystem::path& page_dir,
                                     const std::vector<FigureFile>& files,
                                     int thumb_width = kThumbnailWidth);

// ---------------------------------------------------------------------------------------------
// The run's page (html.cpp): one self-contained HTML5 file (inline stylesheet; no scripts, no
// external CSS, JS or fonts), so index.html opens offline from the run's folder. Every text is
// escaped (& < > " '); C0 control characters become spaces. In the intro, paragraphs and the
// attribution, http:// and https:// URLs become links (the only references outside the folder;
// the page loads nothing from them).

/// A table given as data: the header and rows that results::markdown_table gets, cell by cell
/// (plain text, not Markdown). As in the Markdown tables, the first column is left-aligned and
/// the others right-aligned; rows shorter than the header are padded with empty cells.
struct Table {
  std::string caption;  ///< "" = none; shown above the table
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// One section: heading, then its paragraphs, tables and figures in that order.
struct Section {
  std::string heading;
  /// Anchor for the contents list and links ("#table-ii"); "" = derived from the heading
  /// (lower-case ASCII letters, digits and '-'). Repeated ids get "-2", "-3", ...
  std::string id;
  std::vector<std::string> paragraphs;
  std::vector<Table> tables;
  std::vector<Figure> figures;  ///< thumbnails that link to the full-size images
};

struct Page {
  std::string title;  ///< <title> and <h1>
  std::string intro;  ///< one paragraph under the title; "" = none
  /// The run's metadata as (name, value) rows of a small table under the intro, in this order:
  /// by convention "config", "experiment", "seed", "threads", "revision", "date" (the caller
  /// supplies the date; html_page reads no clock). Empty = no table.
  std::vector<std::pair<std::string, std::string>> metadata;
  std::vector<Section> sections;  ///< with more than one, a contents list links to each
  /// Attribution paragraphs (e.g. the YCB CC BY 4.0 notice), shown in a block at the end only
  /// when not empty.
  std::vector<std::string> attribution;
};

/// \brief The page as an HTML5 document (UTF-8, "<!DOCTYPE html>", lang="en"). Figures become
/// `<figure style="width: Wpx"><a href="IMAGE"><img src="THUMBNAIL" width=W height=H alt="ALT"></a>
/// <figcaption>CAPTION</figcaption></figure>`. Deterministic: the same Page gives the same bytes.
/// Throws std::invalid_argument for a figure with a bad relative path or without a thumbnail
/// size, and for a table row with more cells than its header.
std::string html_page(const Page& page);

/// \brief html_page(page) written atomically to `path` (usually results/<name>/index.html).
void write_html_page(const Page& page, const std::filesystem::path& path);

}  // namespace symgrasp::report

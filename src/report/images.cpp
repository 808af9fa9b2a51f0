// Figure images: PNG output through OpenCV (encoded in memory, then written atomically), panels
// side by side, and thumbnails.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "report/report.hpp"

namespace symgrasp::report {
namespace {

// Rgb is three bytes with no padding, so an Image<Rgb> is a packed 8UC3 buffer (in RGB order).
static_assert(sizeof(Rgb) == 3, "Rgb must be packed for the cv::Mat views below");

cv::Mat view_of(const Image<Rgb>& image) {
  return cv::Mat(image.height, image.width, CV_8UC3,
                 const_cast<Rgb*>(image.pixels.data()));  // read-only use below
}

}  // namespace

void write_png(const Image<Rgb>& image, const std::filesystem::path& path) {
  if (image.empty() || image.width < 1 || image.height < 1)
    throw std::runtime_error("write_png: empty image for " + path.string());
  cv::Mat bgr;
  cv::cvtColor(view_of(image), bgr, cv::COLOR_RGB2BGR);  // OpenCV writes BGR
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", bgr, bytes)) throw std::runtime_error("write_png: cannot encode PNG for " + path.string());
  write_file_atomic(path.string(), std::string(bytes.begin(), bytes.end()));
}

Image<Rgb> side_by_side(const std::vector<Image<Rgb>>& panels, int gap_px, Rgb background) {
  if (gap_px < 0) throw std::invalid_argument("side_by_side: gap_px must be >= 0");
  if (panels.empty()) return {};
  int width = gap_px * int(panels.size() - 1), height = 0;
  for (const Image<Rgb>& p : panels) {
    width += p.width;
    height = std::max(height, p.height);
  }
  Image<Rgb> out(width, height, background);
  int x = 0;
  for (const Image<Rgb>& p : panels) {
    const int y = (height - p.height) / 2;  // centred vertically
    for (int v = 0; v < p.height; ++v)
      std::copy_n(&p.at(0, v), p.width, &out.at(x, y + v));
    x += p.width + gap_px;
  }
  return out;
}

Image<Rgb> thumbnail(const Image<Rgb>& image, int max_width) {
  if (max_width < 1) throw std::invalid_argument("thumbnail: max_width must be >= 1");
  if (image.width <= max_width) return image;
  const int height = std::max(1, int(std::lround(double(image.height) * max_width / image.width)));
  Image<Rgb> out(max_width, height);
  cv::Mat dst(height, max_width, CV_8UC3, out.pixels.data());
  cv::resize(view_of(image), dst, dst.size(), 0, 0, cv::INTER_AREA);  // writes into out's pixels
  return out;
}

}  // namespace symgrasp::report

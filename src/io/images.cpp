// Depth images to PNG with OpenCV: 16-bit millimetres for data, a turbo colour map for eyes.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "io/io.hpp"

namespace symgrasp::io {
namespace {

void write_png(const cv::Mat& image, const fs::path& path) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes)) throw std::runtime_error("cannot encode PNG for " + path.string());
  write_file_atomic(path.string(), std::string(bytes.begin(), bytes.end()));
}

}  // namespace

void write_depth_png(const Image<float>& depth, const fs::path& path) {
  cv::Mat mm(depth.height, depth.width, CV_16UC1);
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);
      mm.at<std::uint16_t>(v, u) = z > 0 && std::isfinite(z) ? std::uint16_t(std::min(65535.0, std::round(z * 1000.0))) : 0;
    }
  write_png(mm, path);
}

void write_depth_colormap_png(const Image<float>& depth, const fs::path& path, double near, double far) {
  if (!(near < far)) {
    near = std::numeric_limits<double>::infinity();
    far = 0;
    for (float z : depth.pixels)
      if (z > 0 && std::isfinite(z)) near = std::min(near, double(z)), far = std::max(far, double(z));
    if (!(near < far)) near = 0, far = 1;
  }
  cv::Mat gray(depth.height, depth.width, CV_8UC1, cv::Scalar(0));
  cv::Mat invalid(depth.height, depth.width, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);
      if (!(z > 0) || !std::isfinite(z)) { invalid.at<uchar>(v, u) = 255; continue; }
      gray.at<uchar>(v, u) = uchar(std::clamp(255.0 * (far - z) / (far - near), 0.0, 255.0));  // near = hot
    }
  cv::Mat colour;
  cv::applyColorMap(gray, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), invalid);
  write_png(colour, path);
}

void write_density_png(const Image<float>& density, const fs::path& path, int cell_px) {
  float peak = 0;
  for (float v : density.pixels) peak = std::max(peak, v);
  cv::Mat img(density.height * cell_px, density.width * cell_px, CV_8UC1);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const float d = density.at(u / cell_px, v / cell_px);
      img.at<uchar>(v, u) = uchar(std::lround(255.0 * (1.0 - (peak > 0 ? d / peak : 0.0))));
    }
  write_png(img, path);
}

}  // namespace symgrasp::io

// Depth images to PNG with OpenCV: 16-bit millimetres for data, a turbo colour map for eyes.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>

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

void write_depth_tiff(const Image<float>& depth, const fs::path& path) {
  const cv::Mat m(depth.height, depth.width, CV_32FC1, const_cast<float*>(depth.pixels.data()));
  std::vector<uchar> bytes;
  if (!cv::imencode(".tiff", m, bytes)) throw std::runtime_error("cannot encode TIFF for " + path.string());
  write_file_atomic(path.string(), std::string(bytes.begin(), bytes.end()));
}

Image<float> read_depth_image(const fs::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(name + ": depth image not found");
  if (!fs::is_regular_file(path, ec)) throw InputError(name + ": not a regular file (a depth image was expected)");
  const auto size = fs::file_size(path, ec);
  // A float image at the size limit, with room for TIFF's headers.
  const std::uintmax_t max_bytes = std::uintmax_t(kMaxDepthImageSide) * kMaxDepthImageSide * 4 + (1u << 20);
  if (ec || size > max_bytes)
    throw InputError(fmt::format("{}: {} bytes is larger than a {} x {} float depth image (at most {} bytes)", name,
                                 size, kMaxDepthImageSide, kMaxDepthImageSide, max_bytes));
  std::string ext = path.extension().string();
  for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  if (ext != ".png" && ext != ".tif" && ext != ".tiff")
    throw InputError(name + ": unsupported depth image '" + ext +
                     "' (expected a 16-bit .png in millimetres or a 32-bit float .tif/.tiff in metres)");
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw InputError(name + ": cannot read the depth image");
  if (ext == ".png") {
    // The PNG header's size, before any decoding (a small file may declare a huge image).
    if (bytes.size() < 24 || bytes.compare(1, 3, "PNG") != 0 || bytes.compare(12, 4, "IHDR") != 0)
      throw InputError(name + ": not a PNG file");
    auto be32 = [&](std::size_t at) {
      return (std::uint32_t(std::uint8_t(bytes[at])) << 24) | (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
             (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) | std::uint32_t(std::uint8_t(bytes[at + 3]));
    };
    const std::uint32_t w = be32(16), h = be32(20);
    if (w == 0 || h == 0 || w > std::uint32_t(kMaxDepthImageSide) || h > std::uint32_t(kMaxDepthImageSide))
      throw InputError(fmt::format("{}: a {} x {} image (expected 1 to {} pixels a side)", name, w, h, kMaxDepthImageSide));
  }
  const cv::Mat raw(1, int(bytes.size()), CV_8UC1, bytes.data());
  const cv::Mat m = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw InputError(name + ": cannot decode the depth image");
  if (m.cols > kMaxDepthImageSide || m.rows > kMaxDepthImageSide)
    throw InputError(fmt::format("{}: a {} x {} image (expected at most {} pixels a side)", name, m.cols, m.rows, kMaxDepthImageSide));
  Image<float> depth(m.cols, m.rows, 0.0f);
  if (m.type() == CV_16UC1) {
    for (int v = 0; v < m.rows; ++v)
      for (int u = 0; u < m.cols; ++u) depth.at(u, v) = float(m.at<std::uint16_t>(v, u)) * 1e-3f;
  } else if (m.type() == CV_32FC1) {
    for (int v = 0; v < m.rows; ++v)
      for (int u = 0; u < m.cols; ++u) {
        const float z = m.at<float>(v, u);
        depth.at(u, v) = std::isfinite(z) && z > 0 ? z : 0.0f;
      }
  } else {
    throw InputError(fmt::format("{}: a {}-channel image of depth {} (expected one channel: 16-bit millimetres or "
                                 "32-bit float metres)", name, m.channels(), m.depth()));
  }
  return depth;
}

}  // namespace symgrasp::io

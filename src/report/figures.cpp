// Figure files for the run's page: the full-size PNG, its thumbnail in a "thumbs" folder beside
// it, and the Figure that html_page links them with. Paths are relative to the page's folder so
// that results/<name>/ can be moved or archived as a whole.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>
#include <string>

#include "report/report.hpp"

namespace symgrasp::report {
namespace {

void require_relative(const std::string& path, const char* what) {
  if (!is_page_relative(path))
    throw std::invalid_argument(std::string(what) + ": '" + path +
                                "' is not a relative path under the page's folder ('/'-separated, no '..')");
}

Figure write_thumbnail_for(const Image<Rgb>& image, const std::filesystem::path& page_dir,
                           const std::string& relative_path, const std::string& caption, int thumb_width) {
  Figure fig;
  fig.image = relative_path;
  fig.thumbnail = thumbnail_path(relative_path);
  fig.caption = caption;
  const Image<Rgb> thumb = thumbnail(image, thumb_width);
  write_png(thumb, page_dir / fig.thumbnail);
  fig.thumb_width = thumb.width;
  fig.thumb_height = thumb.height;
  return fig;
}

}  // namespace

bool is_page_relative(const std::string& path) {
  if (path.empty() || path.front() == '/') return false;
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = path.find('/', start);
    const std::string part = path.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (part.empty() || part == "." || part == "..") return false;
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  for (char c : path)
    if (c == '\\' || c == ':' || static_cast<unsigned char>(c) < 0x20 || c == 0x7F) return false;
  return true;
}

std::string thumbnail_path(const std::string& relative_image) {
  require_relative(relative_image, "thumbnail_path");
  const std::size_t slash = relative_image.rfind('/');
  if (slash == std::string::npos) return "thumbs/" + relative_image;
  return relative_image.substr(0, slash) + "/thumbs/" + relative_image.substr(slash + 1);
}

Figure write_figure(const Image<Rgb>& image, const std::filesystem::path& page_dir,
                    const std::string& relative_path, const std::string& caption, int thumb_width) {
  require_relative(relative_path, "write_figure");
  if (thumb_width < 1) throw std::invalid_argument("write_figure: thumb_width must be >= 1");
  write_png(image, page_dir / relative_path);
  return write_thumbnail_for(image, page_dir, relative_path, caption, thumb_width);
}

std::vector<Figure> write_thumbnails(const std::filesystem::path& page_dir, const std::vector<FigureFile>& files,
                                     int thumb_width) {
  if (thumb_width < 1) throw std::invalid_argument("write_thumbnails: thumb_width must be >= 1");
  std::vector<Figure> out;
  for (const FigureFile& file : files) {
    require_relative(file.image, "write_thumbnails");
    const std::filesystem::path path = page_dir / file.image;
    // Checked first: imread also logs its own warning for a missing file.
    if (!std::filesystem::is_regular_file(path))
      throw std::runtime_error("write_thumbnails: no image file " + path.string());
    const cv::Mat bgr = cv::imread(path.string(), cv::IMREAD_COLOR);
    if (bgr.empty()) throw std::runtime_error("write_thumbnails: cannot read an image from " + path.string());
    Image<Rgb> image(bgr.cols, bgr.rows);
    cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3, image.pixels.data());
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);  // writes into image's pixels (same size and type)
    out.push_back(write_thumbnail_for(image, page_dir, file.image, file.caption, thumb_width));
  }
  return out;
}

}  // namespace symgrasp::report

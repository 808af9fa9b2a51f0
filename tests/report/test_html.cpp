// Tests of the run's page and its figure files: escaping, figures as thumbnails linking to the
// full-size images, tables from data, the metadata table, the attribution block only when set,
// anchors, path checks, and the thumbnails written beside the figures.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <string>

#include "report/report.hpp"

using namespace symgrasp;
using namespace symgrasp::report;
namespace fs = std::filesystem;

namespace {

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

Figure figure(const std::string& name, const std::string& caption) {
  Figure f;
  f.image = "figures/" + name;
  f.thumbnail = thumbnail_path(f.image);
  f.thumb_width = 480;
  f.thumb_height = 270;
  f.caption = caption;
  return f;
}

Page sample_page() {
  Page p;
  p.title = "Table II: grasping";
  p.intro = "Simulated executions; see https://example.org/paper.";
  p.metadata = {{"config", "benchmarks/table2.yaml"}, {"seed", "1"}, {"revision", "abc123"}, {"date", "2015-05-26"}};
  Section a;
  a.heading = "Success rates";
  a.paragraphs = {"Ours against the paper's."};
  Table t;
  t.caption = "Table II";
  t.header = {"object", "ours (%)", "paper (%)"};
  t.rows = {{"soda_can", "95.0", "90.0"}, {"mug", "–"}};
  a.tables = {t};
  a.figures = {figure("success.png", "Success per object"), figure("grasps.png", "Grasps on the mug")};
  Section b;
  b.heading = "Errors";
  b.figures = {figure("errors.png", "Error per object")};
  p.sections = {a, b};
  return p;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("symgrasp_test_html_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Html, IsAnHtml5DocumentWithAnInlineStylesheetOnly) {
  const std::string html = html_page(sample_page());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>\n<html lang=\"en\">", 0), 0u);
  EXPECT_NE(html.find("<meta charset=\"utf-8\">"), std::string::npos);
  EXPECT_NE(html.find("<title>Table II: grasping</title>"), std::string::npos);
  EXPECT_EQ(occurrences(html, "<style>"), 1u);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  EXPECT_EQ(html, html_page(sample_page()));  // deterministic
}

TEST(Html, EscapesEveryText) {
  Page p;
  p.title = "A & B <c> \"d\" 'e'";
  p.intro = "<b>bold?</b>";
  p.metadata = {{"config", "x<y>.yaml"}};
  Section s;
  s.heading = "<h2>";
  s.paragraphs = {"1 < 2 & 3 > 2"};
  s.tables = {Table{"cap & <tion>", {"<th>"}, {{"<script>alert(1)</script>"}}}};
  Figure f = figure("x.png", "caption \"quoted\" <i>");
  f.alt = "alt ' \" <>";
  s.figures = {f};
  p.sections = {s};
  p.attribution = {"<attribution> & more"};
  const std::string html = html_page(p);
  EXPECT_NE(html.find("<title>A &amp; B &lt;c&gt; &quot;d&quot; &#39;e&#39;</title>"), std::string::npos);
  EXPECT_NE(html.find("&lt;b&gt;bold?&lt;/b&gt;"), std::string::npos);
  EXPECT_NE(html.find("x&lt;y&gt;.yaml"), std::string::npos);
  EXPECT_NE(html.find("<h2>&lt;h2&gt;</h2>"), std::string::npos);
  EXPECT_NE(html.find("1 &lt; 2 &amp; 3 &gt; 2"), std::string::npos);
  EXPECT_NE(html.find("<caption>cap &amp; &lt;tion&gt;</caption>"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(html.find("alt=\"alt &#39; &quot; &lt;&gt;\""), std::string::npos);
  EXPECT_NE(html.find("<figcaption>caption &quot;quoted&quot; &lt;i&gt;</figcaption>"), std::string::npos);
  EXPECT_NE(html.find("&lt;attribution&gt; &amp; more"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  EXPECT_EQ(html.find("<i>"), std::string::npos);
  // Control characters are not allowed in HTML text.
  p.title = std::string("bell\x07") + "x";
  EXPECT_NE(html_page(p).find("<title>bell x</title>"), std::string::npos);
}

TEST(Html, EveryFigureIsAThumbnailLinkingToTheFullImage) {
  const Page page = sample_page();
  const std::string html = html_page(page);
  std::size_t figures = 0;
  for (const Section& s : page.sections)
    for (const Figure& f : s.figures) {
      ++figures;
      const std::string expect = "<a href=\"" + f.image + "\"><img src=\"" + f.thumbnail + "\" width=\"480\" height=\"270\" alt=\"" +
                                 f.caption + "\"></a><figcaption>" + f.caption + "</figcaption>";
      EXPECT_NE(html.find(expect), std::string::npos) << expect;
    }
  EXPECT_EQ(occurrences(html, "<figure style=\"width: 480px\">"), figures);
  EXPECT_EQ(occurrences(html, "<img "), figures);
  EXPECT_NE(html.find("src=\"figures/thumbs/success.png\""), std::string::npos);
}

TEST(Html, PathsArePercentEncoded) {
  Page p;
  Section s;
  Figure f = figure("a b#1%.png", "odd name");
  s.figures = {f};
  p.sections = {s};
  const std::string html = html_page(p);
  EXPECT_NE(html.find("href=\"figures/a%20b%231%25.png\""), std::string::npos);
  EXPECT_NE(html.find("src=\"figures/thumbs/a%20b%231%25.png\""), std::string::npos);
}

TEST(Html, TablesComeFromData) {
  const std::string html = html_page(sample_page());
  EXPECT_EQ(occurrences(html, "<table"), 2u);  // the metadata and Table II
  EXPECT_NE(html.find("<thead><tr><th scope=\"col\">object</th><th scope=\"col\">ours (%)</th>"
                      "<th scope=\"col\">paper (%)</th></tr></thead>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr><td>soda_can</td><td>95.0</td><td>90.0</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>mug</td><td>–</td><td></td></tr>"), std::string::npos);  // padded
  // The run's metadata as a small table of its own.
  EXPECT_NE(html.find("<table class=\"meta\">"), std::string::npos);
  EXPECT_NE(html.find("<tr><th scope=\"row\">seed</th><td>1</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("<tr><th scope=\"row\">date</th><td>2015-05-26</td></tr>"), std::string::npos);

  Page bad = sample_page();
  bad.sections[0].tables[0].rows.push_back({"a", "b", "c", "d"});
  EXPECT_THROW(html_page(bad), std::invalid_argument);
}

TEST(Html, AttributionOnlyWhenSet) {
  Page p = sample_page();
  EXPECT_EQ(html_page(p).find("<footer"), std::string::npos);
  p.attribution = {"YCB object meshes: Calli et al., licensed CC BY 4.0 "
                   "(https://creativecommons.org/licenses/by/4.0/)."};
  const std::string html = html_page(p);
  EXPECT_NE(html.find("<footer class=\"attribution\">"), std::string::npos);
  EXPECT_NE(html.find("licensed CC BY 4.0 (<a href=\"https://creativecommons.org/licenses/by/4.0/\">"
                      "https://creativecommons.org/licenses/by/4.0/</a>)."),
            std::string::npos);
}

TEST(Html, UrlsInTextBecomeLinksWithoutTrailingPunctuation) {
  const std::string html = html_page(sample_page());
  EXPECT_NE(html.find("see <a href=\"https://example.org/paper\">https://example.org/paper</a>.</p>"),
            std::string::npos);
}

TEST(Html, SectionsGetUniqueAnchorsAndAContentsList) {
  Page p = sample_page();
  p.sections.push_back(p.sections[1]);  // "Errors" twice
  p.sections.push_back(Section{});      // no heading
  const std::string html = html_page(p);
  EXPECT_NE(html.find("<section id=\"success-rates\">"), std::string::npos);
  EXPECT_NE(html.find("<section id=\"errors\">"), std::string::npos);
  EXPECT_NE(html.find("<section id=\"errors-2\">"), std::string::npos);
  EXPECT_NE(html.find("<section id=\"section-4\">"), std::string::npos);
  EXPECT_NE(html.find("<li><a href=\"#errors-2\">Errors</a></li>"), std::string::npos);
  Page one;
  one.sections = {Section{"Only", "", {"text"}, {}, {}}};
  EXPECT_EQ(html_page(one).find("<nav"), std::string::npos);
}

TEST(Html, BadFiguresThrow) {
  for (const char* path : {"", "/abs.png", "../up.png", "figures/../x.png", "a//b.png", "C:/x.png",
                                  "figures\\x.png", "./x.png"}) {
    EXPECT_FALSE(is_page_relative(path)) << path;
    Page p;
    Section s;
    Figure f = figure("x.png", "x");
    f.image = path;
    s.figures = {f};
    p.sections = {s};
    EXPECT_THROW(html_page(p), std::invalid_argument) << path;
  }
  Page p;
  Section s;
  Figure f = figure("x.png", "x");
  f.thumb_width = 0;
  s.figures = {f};
  p.sections = {s};
  EXPECT_THROW(html_page(p), std::invalid_argument);
  EXPECT_TRUE(is_page_relative("figures/t2/a b.png"));
}

TEST(Figures, ThumbnailPathsSitInAThumbsFolderBesideTheImage) {
  EXPECT_EQ(thumbnail_path("figures/x.png"), "figures/thumbs/x.png");
  EXPECT_EQ(thumbnail_path("figures/t2/a.png"), "figures/t2/thumbs/a.png");
  EXPECT_EQ(thumbnail_path("x.png"), "thumbs/x.png");
  EXPECT_THROW(thumbnail_path("../x.png"), std::invalid_argument);
}

TEST(Figures, WriteFigureWritesTheImageAndItsThumbnail) {
  const fs::path dir = fresh_dir("figures");
  const Image<Rgb> image(1024, 576, Rgb{10, 200, 30});
  const Figure f = write_figure(image, dir, "figures/chart.png", "a chart");
  EXPECT_EQ(f.image, "figures/chart.png");
  EXPECT_EQ(f.thumbnail, "figures/thumbs/chart.png");
  EXPECT_EQ(f.caption, "a chart");
  EXPECT_EQ(f.thumb_width, kThumbnailWidth);
  EXPECT_EQ(f.thumb_height, 270);  // 576 · 480 / 1024
  const cv::Mat full = cv::imread((dir / f.image).string(), cv::IMREAD_COLOR);
  const cv::Mat thumb = cv::imread((dir / f.thumbnail).string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(full.empty());
  ASSERT_FALSE(thumb.empty());
  EXPECT_EQ(full.cols, 1024);
  EXPECT_EQ(thumb.cols, f.thumb_width);
  EXPECT_EQ(thumb.rows, f.thumb_height);
  // Small images are their own thumbnails (copied, so every figure has both files).
  const Figure small = write_figure(Image<Rgb>(200, 100), dir, "figures/small.png", "small");
  EXPECT_EQ(small.thumb_width, 200);
  EXPECT_TRUE(fs::exists(dir / "figures/thumbs/small.png"));
  EXPECT_THROW(write_figure(image, dir, "../chart.png", "x"), std::invalid_argument);
  EXPECT_THROW(write_figure(image, dir, "figures/c.png", "x", 0), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Figures, WriteThumbnailsForExistingPngs) {
  const fs::path dir = fresh_dir("thumbs");
  write_png(Image<Rgb>(960, 720, Rgb{1, 2, 3}), dir / "figures/depth.png");
  const std::vector<Figure> figs = write_thumbnails(dir, {{"figures/depth.png", "depth image"}}, 320);
  ASSERT_EQ(figs.size(), 1u);
  EXPECT_EQ(figs[0].thumb_width, 320);
  EXPECT_EQ(figs[0].thumb_height, 240);
  EXPECT_EQ(figs[0].caption, "depth image");
  const cv::Mat thumb = cv::imread((dir / "figures/thumbs/depth.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(thumb.empty());
  EXPECT_EQ(thumb.at<cv::Vec3b>(10, 10), cv::Vec3b(3, 2, 1));  // BGR on disk; RGB kept through
  EXPECT_THROW(write_thumbnails(dir, {{"figures/missing.png", "x"}}), std::runtime_error);
  fs::remove_all(dir);
}

TEST(Html, WriteHtmlPageWritesTheFile) {
  const fs::path dir = fresh_dir("page");
  write_html_page(sample_page(), dir / "index.html");
  EXPECT_GT(fs::file_size(dir / "index.html"), 1000u);
  fs::remove_all(dir);
}

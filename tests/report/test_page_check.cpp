// The run's page as a browser sees it: builds a page with real figures (a cube rendered through
// OSMesa, a bar chart with error bars, a box plot with a reference line), writes index.html and
// the thumbnails into a temporary folder and runs tests/report/check_page.py, which loads it in
// headless Chromium (no console errors, every image loaded at its declared size, a table
// present). A second run with a thumbnail deleted must fail, so the check is known to bite.
// Skipped, saying why, where Chromium or python3 is missing. About 5 s (two browser starts).
// Set SYMGRASP_KEEP_PAGE=1 to keep the folder for a look (its path is printed).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>

#include <unistd.h>

#include "report/report.hpp"

using namespace symgrasp;
using namespace symgrasp::report;
namespace fs = std::filesystem;

namespace {

struct Outcome {
  int rc = -1;
  std::string output;
};

/// Runs a shell command, capturing stdout and stderr together.
Outcome run(const std::string& command) {
  Outcome o;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return o;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) o.output.append(buf, n);
  const int status = pclose(pipe);
  o.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

bool have(const std::string& program) { return run("command -v " + program).rc == 0; }

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }  // temp paths hold no quotes

Image<Rgb> rendered_cube() {
  Renderer r(320, 240, 4);
  r.set_camera(RenderCamera::looking_at(Vec3(-0.25, 0.3, 0.45), Vec3(0.35, 0.0, 0.05), 320, 240, 40.0));
  r.clear();
  r.draw_table(0.0, 0.6, -0.35, 0.35, Colour{0.85f, 0.8f, 0.72f});
  Pose T = Pose::Identity();
  T.translation() = Vec3(0.35, 0.0, 0.05);
  r.draw_box(T, Vec3::Constant(0.05), Colour{0.2f, 0.4f, 0.8f});
  return r.read();
}

Image<Rgb> success_chart() {
  BarChart c;
  c.title = "Grasp success per object";
  c.y_label = "success rate (%)";
  c.groups = {"soda_can", "mug", "cereal box", "bowl"};
  c.series = {"ours symmetry", "ours plain", "paper symmetry"};
  c.values = {{95, 80, 70, 60}, {85, 60, 65, std::numeric_limits<double>::quiet_NaN()}, {90, 75, 80, 55}};
  c.intervals = {{{85, 99}, {65, 90}, {55, 82}, {45, 73}}, {{74, 92}, {45, 73}, {50, 78}, {}}, {{}, {}, {}, {}}};
  c.labels = {{"19/20", "16/20", "14/20", "12/20"}, {"17/20", "12/20", "13/20", ""}, {"", "", "", ""}};
  c.y_min = 0;
  c.y_max = 100;
  return bar_chart(c);
}

Image<Rgb> error_plot() {
  BoxPlot b;
  b.title = "Completion error per object";
  b.y_label = "error (mm)";
  b.groups = {"soda_can", "mug", "bowl"};
  b.series = {"ours"};
  b.values = {{{0.8, 1.1, 1.3, 1.2, 2.9, 1.0}, {1.5, 2.2, 1.9, 2.5, 4.0}, {}}};
  b.references = {{2.0, "paper: 2 mm"}};
  return box_plot(b);
}

}  // namespace

TEST(PageCheck, ARealPagePassesTheHeadlessChromiumCheck) {
  if (!have("chromium") && !have("chromium-browser") && !have("google-chrome"))
    GTEST_SKIP() << "no Chromium on PATH (Debian: apt-get install chromium); the page check needs a browser";
  if (!have("python3")) GTEST_SKIP() << "no python3 on PATH: tests/report/check_page.py needs it";
  const fs::path script = fs::path(SYMGRASP_SOURCE_DIR) / "tests/report/check_page.py";
  ASSERT_TRUE(fs::exists(script)) << script;

  const fs::path dir = fs::temp_directory_path() / ("symgrasp_page_check_" + std::to_string(getpid()));
  fs::remove_all(dir);
  Page page;
  page.title = "Report check <& \"quotes\">";
  page.intro = "A page built from real figures: an OSMesa render, a bar chart and a box plot.";
  page.metadata = {{"config", "benchmarks/ci-report.yaml"}, {"seed", "1"}, {"revision", "test"}, {"date", "2015-05-26"}};
  Section figures;
  figures.heading = "Figures";
  figures.figures = {write_figure(rendered_cube(), dir, "figures/cube.png", "A cube at C3 rendered offscreen"),
                     write_figure(success_chart(), dir, "figures/success.png", "Success with 95 % Wilson intervals"),
                     write_figure(error_plot(), dir, "figures/errors.png", "Error per object")};
  Section table;
  table.heading = "Table II";
  table.tables = {Table{"Success (%)", {"object", "ours", "paper"}, {{"soda_can", "95.0", "90.0"}, {"mug", "80.0", "75.0"}}}};
  page.sections = {figures, table};
  page.attribution = {"YCB meshes: CC BY 4.0, https://creativecommons.org/licenses/by/4.0/"};
  write_html_page(page, dir / "index.html");

  const std::string check = "python3 " + quoted(script) + " --timeout 30 " + quoted(dir / "index.html");
  const Outcome ok = run(check);
  if (ok.rc == 77) GTEST_SKIP() << ok.output;
  std::cout << ok.output;
  EXPECT_EQ(ok.rc, 0) << ok.output;

  // With a thumbnail gone the browser reports it (and the static check names the file).
  fs::remove(dir / "figures/thumbs/errors.png");
  const Outcome broken = run(check);
  EXPECT_EQ(broken.rc, 1) << broken.output;
  EXPECT_NE(broken.output.find("figures/thumbs/errors.png"), std::string::npos) << broken.output;
  EXPECT_NE(broken.output.find("did not load"), std::string::npos) << broken.output;
  EXPECT_NE(broken.output.find("ERR_FILE_NOT_FOUND"), std::string::npos) << broken.output;

  if (std::getenv("SYMGRASP_KEEP_PAGE")) {
    write_figure(error_plot(), dir, "figures/errors.png", "Error per object");  // restore it
    std::cout << "[ page ] kept " << dir << "\n";
  } else {
    fs::remove_all(dir);
  }
}

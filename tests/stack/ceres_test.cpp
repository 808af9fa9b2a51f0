// Ceres 2.1: the curve-fitting example of Ceres' tutorial, y = exp(m x + c), with automatic
// differentiation, single-threaded. docs/BUILDING.md, pitfall 7: Ceres logs through glog. Measured here: after
// InitGoogleLogging without logtostderr, the first message (e.g. Ceres' LOG(ERROR) on invalid
// options) creates log files in $TMPDIR or /tmp; Solver::Options::logging_type = SILENT does not
// change that (it only silences the per-iteration progress), and without InitGoogleLogging glog
// writes to stderr only. So: FLAGS_logtostderr = true, then InitGoogleLogging, once.
#include <ceres/ceres.h>
#include <glog/logging.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>

namespace {

constexpr const char* kGlogProgram = "symgrasp_test_stack";

void init_glog_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    FLAGS_logtostderr = true;  // before InitGoogleLogging: no file sink is ever opened
    google::InitGoogleLogging(kGlogProgram);
  });
}

/// Files in glog's log folders whose name starts with the program name given to glog.
std::set<std::string> glog_files() {
  std::set<std::string> found;
  for (const std::string& dir : google::GetLoggingDirectories()) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(kGlogProgram, 0) == 0) found.insert(entry.path().string());
    }
  }
  return found;
}

struct ExponentialResidual {
  ExponentialResidual(double x, double y) : x_(x), y_(y) {}
  template <typename T>
  bool operator()(const T* const m, const T* const c, T* residual) const {
    residual[0] = y_ - exp(m[0] * x_ + c[0]);
    return true;
  }

 private:
  const double x_, y_;
};

TEST(Ceres, RecoversExponentialCurveSingleThreaded) {
  init_glog_once();
  const std::set<std::string> files_before = glog_files();

  constexpr double kM = 0.3, kC = 0.1;
  double m = 0.0, c = 0.0;
  ceres::Problem problem;
  for (int i = 0; i < 100; ++i) {
    const double x = 5.0 * i / 99.0;  // x in [0, 5]
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ExponentialResidual, 1, 1, 1>(
            new ExponentialResidual(x, std::exp(kM * x + kC))),
        nullptr, &m, &c);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  EXPECT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  EXPECT_NEAR(m, kM, 1e-6) << summary.BriefReport();
  EXPECT_NEAR(c, kC, 1e-6) << summary.BriefReport();
  EXPECT_LT(summary.final_cost, 1e-16);
  EXPECT_EQ(summary.num_threads_used, 1);
  EXPECT_EQ(glog_files(), files_before) << "glog wrote log files (docs/BUILDING.md, pitfall 7)";
}

TEST(Ceres, GlogWritesNoLogFiles) {
  init_glog_once();
  const std::set<std::string> files_before = glog_files();
  // Any message would open the file sinks if logtostderr were off (docs/BUILDING.md, pitfall 7).
  LOG(INFO) << "test_stack: glog writes to stderr only";
  google::FlushLogFiles(google::GLOG_INFO);
  EXPECT_EQ(glog_files(), files_before) << "glog wrote log files (docs/BUILDING.md, pitfall 7)";
}

}  // namespace

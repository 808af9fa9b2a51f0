// fit_superquadric: bounded Levenberg–Marquardt (Ceres 2.1, autodiff, one thread) of the
// Solina–Bajcsy residual √(abc)·(F^ε1 − 1), coarse-to-fine over voxel scales (Duncan et al. 2013),
// from several PCA-based initial frames. The module's only Ceres translation unit.
#include "completion/superquadric/superquadric.hpp"

#include "completion/superquadric/superquadric_internal.hpp"

#include <ceres/ceres.h>
#include <ceres/manifold.h>
#include <ceres/rotation.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace symgrasp::completion {
namespace {

constexpr std::size_t kMinPoints = 11;        // parameters of a superquadric
constexpr std::size_t kMinScalePoints = 22;   // 2 × parameters: fewer and a scale is skipped
constexpr double kSkipShare = 0.8;            // voxel scale keeping more than this share: skipped
constexpr double kPi = 3.14159265358979323846;

// Scalar part of a double or a (nested) Jet: for branch decisions only.
inline double value_of(double x) { return x; }
template <typename T, int N>
double value_of(const ceres::Jet<T, N>& x) {
  return value_of(x.a);
}

// log|t| smoothed as ½·log(t² + 10⁻²⁴): finite (and with finite derivatives) at t = 0.
template <typename T>
T log_abs_smooth(const T& t) {
  using std::log;
  return T(0.5) * log(t * t + T(1e-24));
}

// log(exp(p) + exp(q)), the larger term factored out so that nothing overflows.
template <typename T>
T log_sum_exp(const T& p, const T& q) {
  using std::exp;
  using std::log;
  if (value_of(p) >= value_of(q)) return p + log(T(1.0) + exp(q - p));
  return q + log(T(1.0) + exp(p - q));
}

// Rotation SQ -> world from the Ceres quaternion (w, x, y, z), normalised (QuaternionToRotation).
template <typename T>
void rotation_of(const T* q, T R[9]) {
  ceres::QuaternionToRotation(q, R);  // row-major
}

/// All points of one scale in one residual block: residual i = √(abc)·(F^ε1(x_i) − 1).
struct PointsResidual {
  explicit PointsResidual(const std::vector<Vec3>* points) : points_(points) {}

  template <typename T>
  bool operator()(const T* size, const T* eps, const T* centre, const T* quat, T* residual) const {
    using std::exp;
    using std::log;
    using std::sqrt;
    T R[9];
    rotation_of(quat, R);
    const T scale = sqrt(size[0] * size[1] * size[2]);
    const T log_a = log(size[0]), log_b = log(size[1]), log_c = log(size[2]);
    const T two_over_e2 = T(2.0) / eps[1];
    const T two_over_e1 = T(2.0) / eps[0];
    const T e2_over_e1 = eps[1] / eps[0];
    const std::vector<Vec3>& pts = *points_;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const T d[3] = {T(pts[i].x()) - centre[0], T(pts[i].y()) - centre[1],
                      T(pts[i].z()) - centre[2]};
      // x = Rᵀ·d (row-major R: column j of R is the SQ's axis j in the world).
      const T x = R[0] * d[0] + R[3] * d[1] + R[6] * d[2];
      const T y = R[1] * d[0] + R[4] * d[1] + R[7] * d[2];
      const T z = R[2] * d[0] + R[5] * d[1] + R[8] * d[2];
      const T lx = two_over_e2 * (log_abs_smooth(x) - log_a);
      const T ly = two_over_e2 * (log_abs_smooth(y) - log_b);
      const T lz = two_over_e1 * (log_abs_smooth(z) - log_c);
      const T log_f = log_sum_exp(e2_over_e1 * log_sum_exp(lx, ly), lz);
      residual[i] = scale * (exp(eps[0] * log_f) - T(1.0));
    }
    return true;
  }

 private:
  const std::vector<Vec3>* points_;
};

/// "Rests on the table" prior: one-sided, 0 when the SQ's lowest point along the table normal n is
/// on or above the plane, else w·√N·√(abc)·2·p/h with p the depth below the plane; two-sided
/// (table_contact) the same with p the signed height of the lowest point. h is the SQ's
/// support (half-extent) along n: h(u) = ‖(‖(a·u_x, b·u_y)‖_q2, c·u_z)‖_q1, u = Rᵀn, the dual of
/// the nested norm F^(ε1/2) (q = 2/(2 − ε)), evaluated in the log domain.
struct TableResidual {
  TableResidual(const Plane& table, double weight_sqrt_n, bool two_sided)
      : table_(table), w_(weight_sqrt_n), two_sided_(two_sided) {}

  template <typename T>
  bool operator()(const T* size, const T* eps, const T* centre, const T* quat, T* residual) const {
    using std::exp;
    using std::log;
    using std::sqrt;
    T R[9];
    rotation_of(quat, R);
    const Vec3& n = table_.normal;
    const T u[3] = {R[0] * n.x() + R[3] * n.y() + R[6] * n.z(),
                    R[1] * n.x() + R[4] * n.y() + R[7] * n.z(),
                    R[2] * n.x() + R[5] * n.y() + R[8] * n.z()};
    const T q1 = T(2.0) / (T(2.0) - eps[0]);
    const T q2 = T(2.0) / (T(2.0) - eps[1]);
    const T la = log(size[0]) + log_abs_smooth(u[0]);
    const T lb = log(size[1]) + log_abs_smooth(u[1]);
    const T lc = log(size[2]) + log_abs_smooth(u[2]);
    const T log_inner = log_sum_exp(q2 * la, q2 * lb) / q2;
    const T h = exp(log_sum_exp(q1 * log_inner, q1 * lc) / q1);
    const T bottom = centre[0] * n.x() + centre[1] * n.y() + centre[2] * n.z() +
                     T(table_.offset) - h;
    if (value_of(bottom) >= 0.0 && !two_sided_) {
      residual[0] = T(0.0);
    } else {
      residual[0] = T(w_) * sqrt(size[0] * size[1] * size[2]) * T(2.0) * bottom / h;
    }
    return true;
  }

 private:
  Plane table_;
  double w_;
  bool two_sided_;
};

/// Parameters of one initialisation as Ceres sees them.
struct Params {
  double size[3];
  double eps[2];
  double centre[3];
  double quat[4];  // w, x, y, z (Ceres order), SQ -> world
  double cost = std::numeric_limits<double>::infinity();
  int iterations = 0;
  bool converged = false;
  std::string report;
};

double clamp_inside(double v, double lo, double hi) {
  // Strictly inside the bounds: Ceres needs a feasible start and the bounds are closed.
  const double margin = 1e-9 * (hi - lo);
  return std::min(std::max(v, lo + margin), hi - margin);
}

void solve(const std::vector<Vec3>& pts, const SuperquadricOptions& o, bool final_scale, Params& p) {
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  auto* cost = new ceres::AutoDiffCostFunction<PointsResidual, ceres::DYNAMIC, 3, 2, 3, 4>(
      new PointsResidual(&pts), static_cast<int>(pts.size()));
  problem.AddResidualBlock(cost, nullptr, p.size, p.eps, p.centre, p.quat);
  if (o.rest_on_table) {
    const double w = o.table_weight * std::sqrt(static_cast<double>(pts.size()));
    auto* table = new ceres::AutoDiffCostFunction<TableResidual, 1, 3, 2, 3, 4>(
        new TableResidual(o.table, w, o.table_contact));
    problem.AddResidualBlock(table, nullptr, p.size, p.eps, p.centre, p.quat);
  }
  problem.SetManifold(p.quat, new ceres::QuaternionManifold());
  for (int i = 0; i < 3; ++i) {
    problem.SetParameterLowerBound(p.size, i, o.size_min);
    problem.SetParameterUpperBound(p.size, i, o.size_max);
    p.size[i] = clamp_inside(p.size[i], o.size_min, o.size_max);
  }
  for (int i = 0; i < 2; ++i) {
    problem.SetParameterLowerBound(p.eps, i, o.eps_min);
    problem.SetParameterUpperBound(p.eps, i, o.eps_max);
    p.eps[i] = clamp_inside(p.eps[i], o.eps_min, o.eps_max);
  }

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = o.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  // Coarse scales only need to bring the next one into its basin; the last one converges tightly.
  so.function_tolerance = final_scale ? 1e-10 : 1e-6;
  so.parameter_tolerance = final_scale ? 1e-10 : 1e-6;
  so.gradient_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  const double qn = std::sqrt(p.quat[0] * p.quat[0] + p.quat[1] * p.quat[1] +
                              p.quat[2] * p.quat[2] + p.quat[3] * p.quat[3]);
  for (double& q : p.quat) q /= qn;
  p.cost = summary.final_cost;
  p.iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
  p.converged = summary.termination_type == ceres::CONVERGENCE;
  p.report = summary.BriefReport();
  if (!summary.IsSolutionUsable() || !std::isfinite(p.cost)) {
    p.cost = std::numeric_limits<double>::infinity();
  }
}

/// Initial parameters for the frame with axes (x, y, z) = columns of R: the centre at the middle
/// of the points' extent along each axis, half-axes half those extents.
Params initial_params(const std::vector<Vec3>& pts, const Vec3& centroid, const Eigen::Matrix3d& R,
                      const SuperquadricOptions& o) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& p : pts) {
    const Vec3 x = R.transpose() * (p - centroid);
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const Vec3 centre = centroid + R * (0.5 * (lo + hi));
  const Vec3 half = 0.5 * (hi - lo);
  Params p;
  for (int i = 0; i < 3; ++i) {
    p.size[i] = clamp_inside(half[i], o.size_min, o.size_max);
    p.centre[i] = centre[i];
  }
  p.eps[0] = clamp_inside(1.0, o.eps_min, o.eps_max);
  p.eps[1] = clamp_inside(1.0, o.eps_min, o.eps_max);
  const Eigen::Quaterniond q(R);
  p.quat[0] = q.w();
  p.quat[1] = q.x();
  p.quat[2] = q.y();
  p.quat[3] = q.z();
  return p;
}

/// Proper rotation with columns (x, y = z × x, z) from unit z and x ⟂ z.
Eigen::Matrix3d frame(const Vec3& x, const Vec3& z) {
  Eigen::Matrix3d R;
  const Vec3 zn = z.normalized();
  const Vec3 xn = (x - x.dot(zn) * zn).normalized();
  R.col(0) = xn;
  R.col(1) = zn.cross(xn);
  R.col(2) = zn;
  return R;
}

/// Two frames give the same superquadric family when their z axes agree (up to sign) and their
/// x-y axes agree up to sign and a swap (swapping x and y only swaps a and b).
bool same_frame(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  const double c = std::cos(5.0 * kPi / 180.0);
  if (std::abs(A.col(2).dot(B.col(2))) < c) return false;
  return std::max(std::abs(A.col(0).dot(B.col(0))), std::abs(A.col(0).dot(B.col(1)))) >= c;
}

void validate(const std::vector<Vec3>& points, const SuperquadricOptions& o) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("fit_superquadric: " + what);
  };
  if (points.size() < kMinPoints) {
    fail("needs at least 11 points, got " + std::to_string(points.size()));
  }
  for (const Vec3& p : points) {
    if (!p.allFinite()) fail("a point is not finite");
  }
  if (!(std::isfinite(o.size_min) && o.size_min > 0.0)) fail("size_min must be > 0");
  if (!(std::isfinite(o.size_max) && o.size_max > o.size_min)) {
    fail("size_max (m) must be set and > size_min; pass 1.5 x the largest extent of the "
         "observed (unmirrored) cloud");
  }
  if (!(std::isfinite(o.eps_min) && std::isfinite(o.eps_max) && o.eps_min > 0.0 &&
        o.eps_max > o.eps_min)) {
    fail("needs 0 < eps_min < eps_max");
  }
  if (o.rest_on_table && !(o.eps_max < 2.0)) fail("rest_on_table needs eps_max < 2");
  if (o.max_iterations < 1) fail("max_iterations must be >= 1");
  for (double s : o.voxel_scales) {
    if (!(std::isfinite(s) && s >= 0.0)) fail("voxel_scales must be finite and >= 0");
  }
  if (o.rest_on_table) {
    if (!(std::isfinite(o.table_weight) && o.table_weight >= 0.0)) fail("table_weight must be >= 0");
    if (!(o.table.normal.allFinite() && o.table.normal.norm() > 0.0 &&
          std::isfinite(o.table.offset))) {
      fail("table must have a finite, non-zero normal");
    }
  }
  if (o.up && !(o.up->allFinite() && o.up->norm() > 0.0)) fail("up must be finite and non-zero");
}

}  // namespace

SuperquadricFit fit_superquadric(const std::vector<Vec3>& points, const SuperquadricOptions& options) {
  validate(points, options);
  SuperquadricOptions o = options;
  if (o.rest_on_table) {
    const double norm = o.table.normal.norm();
    o.table.normal /= norm;
    o.table.offset /= norm;
  }
  std::vector<double> scales = o.voxel_scales;
  if (scales.empty()) scales.push_back(0.0);

  // PCA frame of the whole cloud.
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) cov += (p - centroid) * (p - centroid).transpose();
  cov /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(cov);
  const Eigen::Matrix3d V = pca.eigenvectors();  // columns by ascending variance

  std::vector<Eigen::Matrix3d> frames;
  const auto add_frame = [&](const Eigen::Matrix3d& R) {
    for (const auto& F : frames) {
      if (same_frame(F, R)) return;
    }
    frames.push_back(R);
  };
  if (o.up) {
    const Vec3 up = o.up->normalized();
    // PCA of the points projected onto the plane ⟂ up.
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - up * up.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> hpca(P * cov * P);
    // Eigenvalue 0 belongs to `up`; the two largest span the horizontal plane.
    const Vec3 h1 = hpca.eigenvectors().col(2), h2 = hpca.eigenvectors().col(1);
    add_frame(frame(h1, up));
    if (o.try_permutations) {
      add_frame(frame(up, h1));
      add_frame(frame(up, h2));
    }
  }
  if (o.try_permutations || !o.up) add_frame(frame(V.col(1), V.col(2)));
  if (o.try_permutations) {
    add_frame(frame(V.col(2), V.col(1)));
    add_frame(frame(V.col(2), V.col(0)));
  }

  std::vector<Params> alive;
  for (const auto& R : frames) alive.push_back(initial_params(points, centroid, R, o));

  std::ostringstream log;
  log << frames.size() << " initialisation(s);";
  int iterations = 0;
  bool selected = false;
  for (std::size_t s = 0; s < scales.size(); ++s) {
    const bool last = s + 1 == scales.size();
    std::vector<Vec3> pts = detail::voxel_downsample(points, scales[s]);
    log << " scale " << scales[s] << " m: " << pts.size() << " pts";
    if (!last && (pts.size() < kMinScalePoints ||
                  (scales[s] > 0.0 && pts.size() > kSkipShare * points.size()))) {
      log << " (skipped);";
      continue;
    }
    if (pts.size() < kMinPoints) {
      pts = points;
      log << " (too few: full cloud instead)";
    }
    for (Params& p : alive) {
      const int before = p.iterations;
      solve(pts, o, last, p);
      iterations += p.iterations - before;
      log << " [" << p.iterations - before << " it]";
    }
    const bool select_now =
        alive.size() > 1 && !selected && o.selection_points > 0 && pts.size() >= o.selection_points;
    if (select_now || last) {
      std::size_t best = 0;
      for (std::size_t i = 1; i < alive.size(); ++i) {
        if (alive[i].cost < alive[best].cost) best = i;
      }
      if (alive.size() > 1) log << " initialisation " << best << " of " << alive.size() << " kept;";
      alive = {alive[best]};
      selected = true;
    } else {
      log << ";";
    }
  }

  const Params& p = alive.front();
  SuperquadricFit fit;
  fit.shape.size = Vec3(p.size[0], p.size[1], p.size[2]);
  fit.shape.e1 = p.eps[0];
  fit.shape.e2 = p.eps[1];
  fit.shape.world_T_sq = Pose::Identity();
  fit.shape.world_T_sq.linear() =
      Eigen::Quaterniond(p.quat[0], p.quat[1], p.quat[2], p.quat[3]).normalized().toRotationMatrix();
  fit.shape.world_T_sq.translation() = Vec3(p.centre[0], p.centre[1], p.centre[2]);
  fit.cost = p.cost;
  fit.iterations = iterations;
  fit.converged = p.converged && std::isfinite(p.cost);
  log << " Ceres: " << p.report;
  fit.message = log.str();
  return fit;
}

}  // namespace symgrasp::completion

// fit_superquadric: bounded Levenberg–Marquardt (Ceres 2.1, analytic Jacobian, one thread) of the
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
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace symgrasp::completion {
namespace {

constexpr std::size_t kMinPoints = 11;        // parameters of a superquadric
constexpr std::size_t kMinScalePoints = 22;   // 2 × parameters: fewer and a scale is skipped
constexpr double kSkipShare = 0.8;            // voxel scale keeping more than this share: skipped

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

constexpr double kSmooth = 1e-24;  // |t| ≈ √(t² + kSmooth): finite at t = 0

}  // namespace

namespace detail {

/// One superquadric's parameters as every point's residual uses them: computed once per evaluation.
struct ResidualFrame {
  double R[9];           // row-major, SQ -> world, from the normalised quaternion
  double q[4];           // the normalised quaternion q̂
  double inv_norm;       // 1 / |q|
  double log_size2[3];   // 2·log a, 2·log b, 2·log c
  double size[3], e1, e2, S;  // S = √(abc)
  double centre[3];
};

ResidualFrame residual_frame(const double* size, const double* eps, const double* centre, const double* quat) {
  ResidualFrame f;
  f.inv_norm = 1.0 / std::sqrt(quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3]);
  const double w = quat[0] * f.inv_norm, x = quat[1] * f.inv_norm, y = quat[2] * f.inv_norm, z = quat[3] * f.inv_norm;
  const double R[9] = {w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y),
                       2 * (w * z + x * y), w * w - x * x + y * y - z * z, 2 * (y * z - w * x),
                       2 * (x * z - w * y), 2 * (w * x + y * z), w * w - x * x - y * y + z * z};
  std::copy(R, R + 9, f.R);
  f.q[0] = w, f.q[1] = x, f.q[2] = y, f.q[3] = z;
  for (int i = 0; i < 3; ++i) {
    f.size[i] = size[i];
    f.log_size2[i] = 2.0 * std::log(size[i]);
    f.centre[i] = centre[i];
  }
  f.e1 = eps[0];
  f.e2 = eps[1];
  f.S = std::sqrt(size[0] * size[1] * size[2]);
  return f;
}

/// Eq. 2's residuals of `n` points and their gradients (analytic; paper eq. 2, Solina & Bajcsy
/// 1990): r = √(abc)·(F^ε1(x) − 1), x = Rᵀ(p − centre), F^ε1 = exp(ε1·L) with
/// L = LSE((ε2/ε1)·LSE(lx, ly), lz), lx = (2/ε2)(log|x| − log a), ly likewise,
/// lz = (2/ε1)(log|z| − log c), |t| smoothed as √(t² + 10⁻²⁴). The softmax weights of the two
/// log-sum-exps carry every derivative. The eight transcendental functions a point needs run on
/// whole arrays (Eigen's vectorised log and exp: they were 60 % of the fit's time one at a time).
/// The quaternion derivative is that of the scaled rotation at q̂ = q/|q|, taken through the
/// normalisation. `gradients` (n × 12, row by row: size 3, eps 2, centre 3, quat 4) may be null.
void residuals_of(const ResidualFrame& f, const Vec3* points, std::size_t n, double* residuals, double* gradients) {
  using Eigen::ArrayXd;
  const double* R = f.R;
  const double e1 = f.e1, e2 = f.e2;
  ArrayXd x(n), y(n), z(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d0 = points[i].x() - f.centre[0], d1 = points[i].y() - f.centre[1], d2 = points[i].z() - f.centre[2];
    x[i] = R[0] * d0 + R[3] * d1 + R[6] * d2;
    y[i] = R[1] * d0 + R[4] * d1 + R[7] * d2;
    z[i] = R[2] * d0 + R[5] * d1 + R[8] * d2;
  }
  const ArrayXd x2 = x.square() + kSmooth, y2 = y.square() + kSmooth, z2 = z.square() + kSmooth;
  const ArrayXd lx = (x2.log() - f.log_size2[0]) / e2;
  const ArrayXd ly = (y2.log() - f.log_size2[1]) / e2;
  const ArrayXd lz = (z2.log() - f.log_size2[2]) / e1;
  // A = LSE(lx, ly) with weights vx, 1 − vx; L = LSE(u, lz), u = (ε2/ε1)·A, with weights wu, 1 − wu:
  // one exp and one log each, the larger term factored out.
  const ArrayXd dA = lx - ly;
  const ArrayXd t1 = (-dA.abs()).exp();
  const ArrayXd A = lx.max(ly) + (1.0 + t1).log();
  const ArrayXd vx = (dA >= 0.0).select(1.0 / (1.0 + t1), t1 / (1.0 + t1));
  const ArrayXd u = (e2 / e1) * A;
  const ArrayXd dL = u - lz;
  const ArrayXd t2 = (-dL.abs()).exp();
  const ArrayXd L = u.max(lz) + (1.0 + t2).log();
  const ArrayXd wu = (dL >= 0.0).select(1.0 / (1.0 + t2), t2 / (1.0 + t2));
  const ArrayXd G = (e1 * L).exp();
  const double S = f.S;
  for (std::size_t i = 0; i < n; ++i) residuals[i] = S * (G[i] - 1.0);
  if (!gradients) return;
  const double w = f.q[0], qx = f.q[1], qy = f.q[2], qz = f.q[3];
  // ∂R/∂q̂_k of the scaled rotation (row-major, ÷ 2).
  const double dR[4][9] = {{w, -qz, qy, qz, w, -qx, -qy, qx, w},
                           {qx, qy, qz, qy, -qx, -w, qz, w, -qx},
                           {-qy, qx, w, qx, qy, qz, -w, qz, -qy},
                           {-qz, -w, qx, w, -qz, qy, qx, qy, qz}};
  for (std::size_t i = 0; i < n; ++i) {
    double* gradient = gradients + 12 * i;
    const double r = residuals[i], SG = S * G[i];
    const double wv = wu[i] * vx[i], wuy = wu[i] * (1.0 - vx[i]), wz = 1.0 - wu[i];
    // Size: √(abc) and L both depend on it.
    gradient[0] = (0.5 * r - 2.0 * SG * wv) / f.size[0];
    gradient[1] = (0.5 * r - 2.0 * SG * wuy) / f.size[1];
    gradient[2] = (0.5 * r - 2.0 * SG * wz) / f.size[2];
    // ε1: the exponent and L (through u and lz); ε2: L through u (its factor and lx, ly).
    const double dL_de1 = -(wu[i] * u[i] + wz * lz[i]) / e1;
    const double dL_de2 = wu[i] * (A[i] - (vx[i] * lx[i] + (1.0 - vx[i]) * ly[i])) / e1;
    gradient[3] = SG * (L[i] + e1 * dL_de1);
    gradient[4] = SG * e1 * dL_de2;
    // ∂r/∂x_local; the centre: x_local = Rᵀ(p − c), so ∂r/∂c = −R g.
    const double g[3] = {2.0 * SG * wv * x[i] / x2[i], 2.0 * SG * wuy * y[i] / y2[i], 2.0 * SG * wz * z[i] / z2[i]};
    for (int k = 0; k < 3; ++k) gradient[5 + k] = -(R[3 * k] * g[0] + R[3 * k + 1] * g[1] + R[3 * k + 2] * g[2]);
    // Quaternion: ∂r/∂q̂_k = 2 dᵀ (∂R/∂q̂_k ÷ 2) g, then (I − q̂q̂ᵀ)/|q| for the normalisation.
    const double d[3] = {points[i].x() - f.centre[0], points[i].y() - f.centre[1], points[i].z() - f.centre[2]};
    double ds[4], radial = 0.0;
    for (int k = 0; k < 4; ++k) {
      double sum = 0.0;
      for (int j = 0; j < 3; ++j) sum += d[j] * (dR[k][3 * j] * g[0] + dR[k][3 * j + 1] * g[1] + dR[k][3 * j + 2] * g[2]);
      ds[k] = 2.0 * sum;
      radial += f.q[k] * ds[k];
    }
    for (int k = 0; k < 4; ++k) gradient[8 + k] = (ds[k] - f.q[k] * radial) * f.inv_norm;
  }
}

double superquadric_residual(const double* size, const double* eps, const double* centre, const double* quat,
                             const Vec3& p, double* gradient) {
  double r = 0.0;
  residuals_of(residual_frame(size, eps, centre, quat), &p, 1, &r, gradient);
  return r;
}

}  // namespace detail

namespace {

/// All points of one scale in one residual block: residual i = √(abc)·(F^ε1(x_i) − 1) (eq. 2),
/// with the analytic Jacobian of detail::superquadric_residual (autodiff's Jets cost 5x as much).
class PointsResidual final : public ceres::CostFunction {
 public:
  explicit PointsResidual(const std::vector<Vec3>* points) : points_(points) {
    set_num_residuals(static_cast<int>(points->size()));
    *mutable_parameter_block_sizes() = {3, 2, 3, 4};
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::vector<Vec3>& pts = *points_;
    const bool want = jacobians && (jacobians[0] || jacobians[1] || jacobians[2] || jacobians[3]);
    const detail::ResidualFrame frame = detail::residual_frame(parameters[0], parameters[1], parameters[2], parameters[3]);
    if (want) gradients_.resize(12 * pts.size());
    detail::residuals_of(frame, pts.data(), pts.size(), residuals, want ? gradients_.data() : nullptr);
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (!std::isfinite(residuals[i])) return false;
    if (!want) return true;
    static constexpr int kOffset[4] = {0, 3, 5, 8}, kSize[4] = {3, 2, 3, 4};
    for (int block = 0; block < 4; ++block) {
      if (!jacobians[block]) continue;
      for (std::size_t i = 0; i < pts.size(); ++i)
        for (int k = 0; k < kSize[block]; ++k) jacobians[block][i * kSize[block] + k] = gradients_[12 * i + kOffset[block] + k];
    }
    return true;
  }

 private:
  const std::vector<Vec3>* points_;
  mutable std::vector<double> gradients_;  // scratch: one solve evaluates on one thread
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
  problem.AddResidualBlock(new PointsResidual(&pts), nullptr, p.size, p.eps, p.centre, p.quat);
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
  // Coarse scales only need to bring the next one into its basin; the last one converges tightly
  // (superquadric.hpp says what was measured).
  so.function_tolerance = final_scale ? 1e-10 : 1e-4;
  so.parameter_tolerance = final_scale ? 1e-10 : 1e-4;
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

/// Keeps only the start with the lowest cost so far.
void keep_best(std::vector<Params>& alive, std::ostringstream& log) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < alive.size(); ++i) {
    if (alive[i].cost < alive[best].cost) best = i;
  }
  log << " initialisation " << best << " of " << alive.size() << " kept;";
  alive = {alive[best]};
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

namespace {

/// The options as the fit uses them: the table plane with a unit normal.
SuperquadricOptions normalised_options(const SuperquadricOptions& options) {
  SuperquadricOptions o = options;
  if (o.rest_on_table) {
    const double norm = o.table.normal.norm();
    o.table.normal /= norm;
    o.table.offset /= norm;
  }
  return o;
}

/// Steps 2 and 3 over every scale: each start solved at each scale kept, coarse to fine, only the
/// best start going on before the first scale larger than selection_points and after the last.
/// \return the Ceres iterations of all solves.
int solve_coarse_to_fine(const std::vector<Vec3>& points, const std::vector<double>& scales,
                         const SuperquadricOptions& o, std::vector<Params>& alive, std::ostringstream& log) {
  int iterations = 0;
  bool solved_any = false;
  for (std::size_t s = 0; s < scales.size(); ++s) {
    const bool last = s + 1 == scales.size();
    const std::optional<std::vector<Vec3>> pts = detail::scale_points(points, scales[s], last, o, log);
    if (!pts) continue;
    if (alive.size() > 1 && solved_any && o.selection_points > 0 && pts->size() > o.selection_points) {
      keep_best(alive, log);
    }
    for (Params& p : alive) {
      const int before = p.iterations;
      solve(*pts, o, last, p);
      iterations += p.iterations - before;
      log << " [" << p.iterations - before << " it]";
    }
    solved_any = true;
    if (last && alive.size() > 1) keep_best(alive, log);
    log << ";";
  }
  return iterations;
}

/// The fit of the one start left, its pose from the normalised quaternion.
SuperquadricFit fit_of(const Params& p, int iterations, std::ostringstream& log) {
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

}  // namespace

namespace detail {

std::vector<Eigen::Matrix3d> initial_frames(const std::vector<Vec3>& points, const Vec3& centroid,
                                            const SuperquadricOptions& o) {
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
  return frames;
}

std::optional<std::vector<Vec3>> scale_points(const std::vector<Vec3>& points, double scale, bool last,
                                              const SuperquadricOptions& o, std::ostream& log) {
  std::vector<Vec3> pts = voxel_downsample(points, scale);
  log << " scale " << scale << " m: " << pts.size() << " pts";
  if (!last && (pts.size() < kMinScalePoints || (scale > 0.0 && pts.size() > kSkipShare * points.size()))) {
    log << " (skipped);";
    return std::nullopt;
  }
  if (pts.size() < kMinPoints) {
    pts = points;
    log << " (too few: full cloud instead)";
  }
  if (o.max_points > 0 && pts.size() > o.max_points) {
    pts = evenly_spaced(pts, o.max_points);
    log << " (" << pts.size() << " kept)";
  }
  return pts;
}

}  // namespace detail

SuperquadricFit fit_superquadric(const std::vector<Vec3>& points, const SuperquadricOptions& options) {
  validate(points, options);
  const SuperquadricOptions o = normalised_options(options);
  std::vector<double> scales = o.voxel_scales;
  if (scales.empty()) scales.push_back(0.0);

  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  const std::vector<Eigen::Matrix3d> frames = detail::initial_frames(points, centroid, o);
  std::vector<Params> alive;
  for (const auto& R : frames) alive.push_back(initial_params(points, centroid, R, o));

  std::ostringstream log;
  log << frames.size() << " initialisation(s);";
  const int iterations = solve_coarse_to_fine(points, scales, o, alive, log);
  return fit_of(alive.front(), iterations, log);
}

}  // namespace symgrasp::completion

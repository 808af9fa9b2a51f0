// Rotational extrusion (paper §III-B, Fig. 3, eq. 3): axis hypotheses from intersected normal
// lines, RANSAC + least-squares initial axis, dynamic-hill-climbing refinement on eq. 3, profile
// curve and revolved cloud. The steps are declared in rotational_steps.hpp; `fit_rotational`
// sequences them.
#include "completion/extrusion/extrusion.hpp"

#include "completion/extrusion/rotational_steps.hpp"

#include <Eigen/Eigenvalues>
#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace symgrasp::completion {
namespace {

/// Foot of `p` on the line through `a` along unit `d`.
Vec3 foot(const Vec3& a, const Vec3& d, const Vec3& p) { return a + (p - a).dot(d) * d; }

/// Every k-th point so that at most `max_points` remain (all of them for max_points <= 0).
std::vector<Vec3> strided(const std::vector<Vec3>& pts, int max_points) {
  if (max_points <= 0 || static_cast<int>(pts.size()) <= max_points) return pts;
  const std::size_t stride = (pts.size() + max_points - 1) / static_cast<std::size_t>(max_points);
  std::vector<Vec3> out;
  out.reserve(pts.size() / stride + 1);
  for (std::size_t i = 0; i < pts.size(); i += stride) out.push_back(pts[i]);
  return out;
}

/// Mean of `pts` (summed in order, then divided).
Vec3 centroid_of(const std::vector<Vec3>& pts) {
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : pts) centroid += p;
  centroid /= static_cast<double>(pts.size());
  return centroid;
}

/// Whether `q` lies within sqrt(thr2) of the line through `a` along unit `d`.
bool near_line(const Vec3& q, const Vec3& a, const Vec3& d, double thr2) {
  const Vec3 v = q - a;
  const double h = v.dot(d);
  return v.squaredNorm() - h * h <= thr2;
}

/// Bilinear (soft) binning of mass `w` at continuous cell coordinate (gr, gh) of the padded
/// W × H grid `buf` (cell i's centre at i + 0.5); mass on the padding ring is cleared later (it
/// left the grid), mass beyond it dropped here.
inline void splat(double gr, double gh, double w, int W, int H, double* buf) {
  const double fr = std::floor(gr), fh = std::floor(gh);
  if (!(fr >= 0.0 && fh >= 0.0 && fr < W - 1 && fh < H - 1)) return;
  const int i = static_cast<int>(fr), j = static_cast<int>(fh);
  const double tr = gr - fr, th = gh - fh;
  double* row0 = buf + static_cast<std::size_t>(j) * W + i;
  double* row1 = row0 + W;
  row0[0] += w * (1 - tr) * (1 - th);
  row0[1] += w * tr * (1 - th);
  row1[0] += w * (1 - tr) * th;
  row1[1] += w * tr * th;
}

/// Σ over the grid's inner cells of |v − each of its four neighbours| (eq. 3's contrast).
double contrast(double* buf, int W, int H) {
  // Clear the ring: mass there left the grid.
  for (int x = 0; x < W; ++x) buf[x] = buf[static_cast<std::size_t>(H - 1) * W + x] = 0.0;
  for (int y = 0; y < H; ++y) buf[static_cast<std::size_t>(y) * W] = buf[static_cast<std::size_t>(y) * W + W - 1] = 0.0;
  double sum = 0.0;
  for (int y = 1; y < H - 1; ++y) {
    const double* c = buf + static_cast<std::size_t>(y) * W;
    for (int x = 1; x < W - 1; ++x) {
      const double v = c[x];
      sum += std::abs(v - c[x - 1]) + std::abs(v - c[x + 1]) + std::abs(v - c[x - W]) + std::abs(v - c[x + W]);
    }
  }
  return sum;
}

/// The contrasts of the two staggered grids (cell centres shifted by 0 and ½ cell), binned in one
/// pass over the points' cell coordinates (`cell_coordinates`).
std::pair<double, double> grid_contrasts(const std::vector<Vec2>& cell, const EnergyGrid& g, std::vector<double>& buf) {
  const int W = g.r_cells + 2, H = g.h_cells + 2;  // padded
  const std::size_t cells = static_cast<std::size_t>(W) * H;
  buf.assign(2 * cells, 0.0);
  const double w = 1.0 / static_cast<double>(cell.size());
  double* phase0 = buf.data();
  double* phase1 = phase0 + cells;
  for (const Vec2& c : cell) {
    // +1 for the padding ring; the shifted grid adds ½.
    splat(c.x() + 1.0, c.y() + 1.0, w, W, H, phase0);
    splat(c.x() + 0.5 + 1.0, c.y() + 0.5 + 1.0, w, W, H, phase1);
  }
  return {contrast(phase0, W, H), contrast(phase1, W, H)};
}

void to_rh(const std::vector<Vec3>& points, const Line& axis, std::vector<Vec2>& rh) {
  rh.resize(points.size());
  const Vec3 d = axis.direction.normalized();
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vec3 v = points[k] - axis.point;
    const double h = v.dot(d);
    rh[k] = Vec2(std::sqrt(std::max(0.0, v.squaredNorm() - h * h)), h);
  }
}

/// Each point's continuous (r, h) cell coordinate in `g` about `axis` (cell i's centre at
/// i + 0.5): to_rh and the division by the cell size in one pass, two points at a time in SSE2
/// lanes. Each lane does to_rh's operations in to_rh's order (Eigen sums a 3-vector's dot product
/// and squared norm left to right; MAXPD(q, 0) is std::max(0, q)), so the energy is the same to
/// the last bit as the plain loop's (tested).
void cell_coordinates(const std::vector<Vec3>& points, const Line& axis, const EnergyGrid& g, std::vector<Vec2>& cell) {
  const std::size_t n = points.size();
  cell.resize(n);
  const Vec3 d = axis.direction.normalized();
  static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Vec2) == 2 * sizeof(double));
  const double* p = points.data()->data();
  double* out = cell.data()->data();
  const __m128d ax = _mm_set1_pd(axis.point.x()), ay = _mm_set1_pd(axis.point.y()), az = _mm_set1_pd(axis.point.z());
  const __m128d dx = _mm_set1_pd(d.x()), dy = _mm_set1_pd(d.y()), dz = _mm_set1_pd(d.z());
  const __m128d r_cell = _mm_set1_pd(g.r_cell), h_cell = _mm_set1_pd(g.h_cell), h_min = _mm_set1_pd(g.h_min);
  const __m128d half = _mm_set1_pd(0.5), zero = _mm_setzero_pd();
  std::size_t k = 0;
  for (; k + 2 <= n; k += 2) {
    // (x0 y0) (z0 x1) (y1 z1) -> (x0 x1) (y0 y1) (z0 z1)
    const __m128d a = _mm_loadu_pd(p + 3 * k), b = _mm_loadu_pd(p + 3 * k + 2), c = _mm_loadu_pd(p + 3 * k + 4);
    const __m128d vx = _mm_sub_pd(_mm_shuffle_pd(a, b, 0b10), ax);
    const __m128d vy = _mm_sub_pd(_mm_shuffle_pd(a, c, 0b01), ay);
    const __m128d vz = _mm_sub_pd(_mm_shuffle_pd(b, c, 0b10), az);
    const __m128d h = _mm_add_pd(_mm_add_pd(_mm_mul_pd(vx, dx), _mm_mul_pd(vy, dy)), _mm_mul_pd(vz, dz));
    const __m128d sq = _mm_add_pd(_mm_add_pd(_mm_mul_pd(vx, vx), _mm_mul_pd(vy, vy)), _mm_mul_pd(vz, vz));
    const __m128d r = _mm_sqrt_pd(_mm_max_pd(_mm_sub_pd(sq, _mm_mul_pd(h, h)), zero));
    const __m128d cr = _mm_sub_pd(_mm_div_pd(r, r_cell), half);
    const __m128d ch = _mm_sub_pd(_mm_div_pd(_mm_sub_pd(h, h_min), h_cell), half);
    _mm_storeu_pd(out + 2 * k, _mm_unpacklo_pd(cr, ch));
    _mm_storeu_pd(out + 2 * k + 2, _mm_unpackhi_pd(cr, ch));
  }
  for (; k < n; ++k) {
    const Vec3 v = points[k] - axis.point;
    const double h = v.dot(d);
    const double r = std::sqrt(std::max(0.0, v.squaredNorm() - h * h));
    out[2 * k] = r / g.r_cell - 0.5;
    out[2 * k + 1] = (h - g.h_min) / g.h_cell - 0.5;
  }
}

/// The axis of refinement parameters x = (tilt1, tilt2 [rad], offset1, offset2 [m]).
Line axis_of(const Eigen::VectorXd& x, const Vec3& c0, const Vec3& d0, const Vec3& e1, const Vec3& e2) {
  Line l;
  l.direction = (d0 + std::tan(x(0)) * e1 + std::tan(x(1)) * e2).normalized();
  l.point = c0 + x(2) * e1 + x(3) * e2;
  return l;
}

/// The option checks of `fit_rotational` (see its \throws).
void check_options(const RotationalOptions& opt) {
  if (opt.energy != RotationalEnergy::kGrid && opt.energy != RotationalEnergy::kKde)
    throw std::invalid_argument("fit_rotational: energy must be kGrid or kKde, got " + std::to_string(int(opt.energy)));
  if (opt.grid_cells < 1 || opt.revolve_segments < 1 || !(opt.profile_bin > 0))
    throw std::invalid_argument("fit_rotational: grid_cells, revolve_segments and profile_bin must be positive");
}

}  // namespace

std::optional<Vec3> axis_point_for_direction(const Cloud& cloud, const Vec3& direction) {
  if (!cloud.has_normals() || cloud.size() < 3) return std::nullopt;
  const Vec3 d = direction.normalized();
  const auto [e1, e2] = perpendicular_basis(d);
  // In the plane perpendicular to d each normal line is a 2-D line p + t·n; the axis point c
  // minimizes the squared distances to them, each weighted by the squared length of its
  // projected normal (normals along d, on caps, say nothing about c). Iteratively reweighted:
  // lines farther than 3 median distances from the estimate (another wall's mixed normals, a
  // handle) are dropped.
  struct L2 { Eigen::Vector2d m; double rhs, w; };
  std::vector<L2> lines;
  lines.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector2d n(cloud.normals[i].dot(e1), cloud.normals[i].dot(e2));
    const double len = n.norm();
    if (len < 0.3) continue;
    const Eigen::Vector2d m(-n.y() / len, n.x() / len);
    const Eigen::Vector2d p(cloud.points[i].dot(e1), cloud.points[i].dot(e2));
    lines.push_back({m, m.dot(p), len * len});
  }
  if (lines.size() < 3) return std::nullopt;
  std::vector<char> keep(lines.size(), 1);
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int iteration = 0; iteration < 4; ++iteration) {
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < lines.size(); ++k) {
      if (!keep[k]) continue;
      A += lines[k].w * lines[k].m * lines[k].m.transpose();
      b += lines[k].w * lines[k].m * lines[k].rhs;
    }
    // Normals in one direction only (a flat face) leave c undetermined along it.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(A);
    if (!(es.eigenvalues()(0) > 1e-3 * es.eigenvalues()(1))) return std::nullopt;
    c = A.ldlt().solve(b);
    std::vector<double> res(lines.size());
    for (std::size_t k = 0; k < lines.size(); ++k) res[k] = std::abs(lines[k].m.dot(c) - lines[k].rhs);
    const double limit = 3.0 * std::max(median_of(res), 1e-4);
    for (std::size_t k = 0; k < lines.size(); ++k) keep[k] = res[k] <= limit;
  }
  return Vec3(c.x() * e1 + c.y() * e2);
}

std::string RotationalEnergyToString(RotationalEnergy energy) {
  switch (energy) {
    case RotationalEnergy::kGrid: return "grid";
    case RotationalEnergy::kKde: return "kde";
  }
  return "unknown";
}

bool StringToRotationalEnergy(const std::string& name, RotationalEnergy* energy) {
  for (const RotationalEnergy e : {RotationalEnergy::kGrid, RotationalEnergy::kKde})
    if (name == RotationalEnergyToString(e)) {
      *energy = e;
      return true;
    }
  return false;
}

EnergyGrid make_energy_grid(const std::vector<Vec3>& points, const Line& axis, int cells) {
  if (points.empty()) throw std::invalid_argument("make_energy_grid: no points");
  if (cells < 1) throw std::invalid_argument("make_energy_grid: cells must be >= 1");
  std::vector<Vec2> rh;
  to_rh(points, axis, rh);
  double r_max = 0, h_lo = std::numeric_limits<double>::infinity(), h_hi = -h_lo;
  for (const Vec2& q : rh) {
    r_max = std::max(r_max, q.x());
    h_lo = std::min(h_lo, q.y());
    h_hi = std::max(h_hi, q.y());
  }
  const double ext = std::max(h_hi - h_lo, 1e-3);
  const double r_ext = std::max(1.1 * r_max, 1e-3);
  EnergyGrid g;
  // Square cells: `cells` across the r range; the h range gets as many cells of the same size as
  // it needs (at least `cells`, at most 4·cells). The h resolution is what detects a tilt (caps,
  // shoulders and necks are sharp in h), so it must not be coarser than r's.
  g.r_cells = cells;
  g.r_cell = r_ext / cells;
  g.h_cells = std::clamp(static_cast<int>(std::ceil(1.1 * ext / g.r_cell)), cells, 4 * cells);
  g.h_cell = 1.1 * ext / g.h_cells;
  g.h_min = h_lo - 0.05 * ext;
  return g;
}

double rotational_energy(const std::vector<Vec3>& points, const Line& axis, const EnergyGrid& grid) {
  if (points.empty()) return 0.0;
  thread_local std::vector<Vec2> cell;  // each point's continuous cell coordinate (unshifted grid)
  thread_local std::vector<double> buf;
  cell_coordinates(points, axis, grid, cell);
  // Two grids staggered by half a cell in r and h, averaged: with bilinear binning the contrast
  // of one isolated point depends on where it falls in its cell (2·max(t, 1 − t) per direction),
  // which would pull the profile onto cell centres; the average over the two phases is exactly
  // constant, so only the points' concentration counts.
  const auto [c0, c1] = grid_contrasts(cell, grid, buf);
  const double sum = 0.5 * (c0 + c1);
  const double M = static_cast<double>(grid.r_cells) * grid.h_cells, N = 4.0;
  // Minimize −E: the true axis maximizes the contrast (see the header).
  return -sum / (M * N);
}

Image<float> rotational_density(const std::vector<Vec3>& points, const Line& axis, const EnergyGrid& grid) {
  std::vector<Vec2> rh;
  to_rh(points, axis, rh);
  Image<float> img(grid.r_cells, grid.h_cells, 0.0f);
  for (const Vec2& q : rh) {
    const double fr = q.x() / grid.r_cell - 0.5, fh = (q.y() - grid.h_min) / grid.h_cell - 0.5;
    const int r0 = int(std::floor(fr)), h0 = int(std::floor(fh));
    const double tr = fr - r0, th = fh - h0;
    for (int dr = 0; dr <= 1; ++dr)
      for (int dh = 0; dh <= 1; ++dh) {
        const int r = r0 + dr, h = h0 + dh;
        if (r < 0 || h < 0 || r >= grid.r_cells || h >= grid.h_cells) continue;
        const double w = (dr ? tr : 1 - tr) * (dh ? th : 1 - th);
        img.at(r, grid.h_cells - 1 - h) += float(w);  // row 0 at the top: h grows upward
      }
  }
  return img;
}

double rotational_kde_energy(const std::vector<Vec3>& points, const Line& axis, double bandwidth) {
  if (points.empty()) return 0.0;
  std::vector<Vec2> rh;
  to_rh(points, axis, rh);
  const double inv = 1.0 / (2.0 * bandwidth * bandwidth);
  double s = 0.0;
  for (std::size_t i = 0; i < rh.size(); ++i) {
    s += 1.0;  // j = i
    for (std::size_t j = i + 1; j < rh.size(); ++j) s += 2.0 * std::exp(-(rh[i] - rh[j]).squaredNorm() * inv);
  }
  const double n = static_cast<double>(rh.size());
  return -s / (n * n);
}
namespace detail {

// ---- 1. Hypotheses -----------------------------------------------------------------------------

std::optional<Vec3> normal_line_intersection(const Vec3& p1, const Vec3& n1, const Vec3& p2, const Vec3& n2,
                                             double cos_min, double cos_max, double reach, double max_segment) {
  const double b = n1.dot(n2);  // cosine of the angle between the normals
  if (b > cos_min || b < cos_max) return std::nullopt;  // near-parallel (or anti-parallel) lines
  const Vec3 w0 = p1 - p2;
  const double dd = n1.dot(w0), e = n2.dot(w0), den = 1.0 - b * b;
  const double t = (b * e - dd) / den, s = (e - b * dd) / den;
  if (std::abs(t) > reach || std::abs(s) > reach) return std::nullopt;  // meets far outside the object
  const Vec3 q1 = p1 + t * n1, q2 = p2 + s * n2;
  if ((q1 - q2).norm() > max_segment) return std::nullopt;
  return Vec3(0.5 * (q1 + q2));
}

std::vector<Vec3> axis_hypotheses(const Cloud& cloud, const RotationalOptions& opt, RandomStream& rng) {
  const std::size_t n = cloud.size();
  const Box3 box = bounding_box(cloud.points);
  const double diag = std::max(box.extents().norm(), 1e-3);
  const double cos_min = std::cos(radians(opt.min_pair_angle_deg));
  const double cos_max = std::cos(radians(opt.max_pair_angle_deg));
  std::vector<Vec3> hyp;
  hyp.reserve(static_cast<std::size_t>(std::max(0, opt.pairs)));
  const long attempts = 4L * std::max(0, opt.pairs);
  for (long a = 0; a < attempts && static_cast<int>(hyp.size()) < opt.pairs; ++a) {
    const std::size_t i = rng.uniform_int(n), j = rng.uniform_int(n);
    if (i == j) continue;
    const Vec3 n1 = cloud.normals[i].normalized(), n2 = cloud.normals[j].normalized();
    if (const std::optional<Vec3> q =
            normal_line_intersection(cloud.points[i], n1, cloud.points[j], n2, cos_min, cos_max, diag, opt.max_segment))
      hyp.push_back(*q);
  }
  return hyp;
}

// ---- 2. Initial axis ---------------------------------------------------------------------------

Vec3 oriented(Vec3 d) {
  d.normalize();
  const double eps = 1e-12;
  if (d.z() < -eps || (std::abs(d.z()) <= eps && (d.x() < -eps || (std::abs(d.x()) <= eps && d.y() < 0))))
    d = -d;
  return d;
}

Line pca_line(const std::vector<Vec3>& pts) {
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Line l;
  l.point = mean;
  l.direction = oriented(es.eigenvectors().col(2));
  return l;
}

std::vector<Vec3> line_inliers(const std::vector<Vec3>& points, const Line& line, double threshold) {
  const double thr2 = threshold * threshold;
  std::vector<Vec3> out;
  for (const Vec3& q : points)
    if (near_line(q, line.point, line.direction, thr2)) out.push_back(q);
  return out;
}

Line ransac_line(const std::vector<Vec3>& points, int iterations, double threshold, RandomStream& rng) {
  const double thr2 = threshold * threshold;
  int best_count = -1;
  Vec3 best_a = points[0], best_d = Vec3::UnitZ();
  for (int it = 0; it < iterations; ++it) {
    const std::size_t i = rng.uniform_int(points.size()), j = rng.uniform_int(points.size());
    const Vec3 dv = points[j] - points[i];
    if (dv.norm() < 2.0 * threshold) continue;  // direction ill-defined
    const Vec3 d = dv.normalized();
    int c = 0;
    for (const Vec3& q : points) c += near_line(q, points[i], d, thr2);
    if (c > best_count) { best_count = c; best_a = points[i]; best_d = d; }
  }
  if (best_count < 0) {  // every draw was too short: the points form one blob (a sphere)
    best_a = points[0];
    best_d = pca_line(points).direction;
  }
  return Line{best_a, best_d};
}

InitialAxis initial_axis(const std::vector<Vec3>& hypotheses, const RotationalOptions& opt, std::size_t min_support,
                         const Vec3& centroid, RandomStream& rng) {
  InitialAxis out;
  const Line ransac = ransac_line(hypotheses, opt.ransac_iterations, opt.ransac_threshold, rng);
  std::vector<Vec3> in = line_inliers(hypotheses, ransac, opt.ransac_threshold);
  out.inliers = in.size();
  if (in.size() < min_support) return out;
  Line init = pca_line(in);
  // One more least-squares pass on the PCA line's own inliers.
  std::vector<Vec3> in2 = line_inliers(hypotheses, init, opt.ransac_threshold);
  if (in2.size() >= min_support) { init = pca_line(in2); in = std::move(in2); }
  init.point = foot(init.point, init.direction, centroid);
  out.found = true;
  out.axis = init;
  out.inliers = in.size();
  return out;
}

// ---- 3. Refinement -----------------------------------------------------------------------------

RefinedAxis refine_by_hill_climbing(const std::vector<Vec3>& epts, const Line& start, const RotationalOptions& opt,
                                    RandomStream& stream) {
  const bool kde = opt.energy == RotationalEnergy::kKde;
  RefinedAxis out;
  out.start = start;
  const Vec3 d0 = start.direction, c0 = start.point;
  const auto [e1, e2] = perpendicular_basis(d0);
  // The grid's cells are fixed from this start (make_energy_grid), so the energies of two
  // refinements are not comparable; refine_from_starts' arbiter is grid-free.
  const EnergyGrid grid = make_energy_grid(epts, start, opt.grid_cells);
  auto energy_at = [&](const Line& l) {
    return kde ? rotational_kde_energy(epts, l, opt.kde_bandwidth) : rotational_energy(epts, l, grid);
  };
  double best_seen = std::numeric_limits<double>::infinity();
  Line best_axis = start;
  auto objective = [&](const Eigen::VectorXd& x) {
    const Line l = axis_of(x, c0, d0, e1, e2);
    const double e = energy_at(l);
    if (opt.record_trace) {
      if (e < best_seen) best_seen = e, best_axis = l;
      out.trace.push_back(best_axis);
    }
    return e;
  };
  const double tilt = radians(opt.max_tilt_deg);
  Eigen::VectorXd lo(4), hi(4);
  lo << -tilt, -tilt, -opt.max_offset, -opt.max_offset;
  hi = -lo;
  // max_evaluations = 0 keeps the start (the ablation's "without hill climbing").
  HillClimbingResult hc;
  if (opt.hill_climbing.max_evaluations > 0) {
    hc = dynamic_hill_climbing(objective, lo, hi, Eigen::VectorXd::Zero(4), opt.hill_climbing, stream);
  } else {
    hc.x = Eigen::VectorXd::Zero(4);
    hc.f = energy_at(start);
  }
  out.start_energy = energy_at(start);
  out.axis = axis_of(hc.x, c0, d0, e1, e2);
  out.energy = hc.f;
  if (out.start_energy <= hc.f) {  // never return worse than the start
    out.axis = start;
    out.energy = out.start_energy;
  }
  out.evaluations = hc.evaluations;
  return out;
}

std::optional<Line> table_normal_start(const Cloud& cloud, const Vec3& up, const Vec3& centroid) {
  const std::optional<Vec3> c = axis_point_for_direction(cloud, up);
  if (!c) return std::nullopt;
  return Line{foot(*c, up, centroid), up};
}

StartVerdict arbitrate_starts(const Cloud& cloud, const Line& ransac_axis, const Line& table_axis,
                              const RotationalOptions& opt) {
  StartVerdict v;
  v.ransac_explained = rotational_explained(cloud, ransac_axis, opt.table_start_tolerance_deg, 30.0);
  v.table_explained = rotational_explained(cloud, table_axis, opt.table_start_tolerance_deg, 30.0);
  v.table_wins = v.table_explained >= v.ransac_explained - opt.table_start_margin;
  return v;
}

RefinedAxis refine_from_starts(const Cloud& cloud, const Line& initial, const Vec3& centroid,
                               const RotationalOptions& opt, RandomStream& rng, RotationalFit& fit) {
  const bool kde = opt.energy == RotationalEnergy::kKde;
  const std::vector<Vec3> epts = strided(cloud.points, kde ? opt.kde_max_points : opt.energy_max_points);
  RefinedAxis chosen = refine_by_hill_climbing(epts, initial, opt, rng);
  // Second start: the supporting plane's normal through the point that its normal lines pass
  // closest to. Household objects of revolution mostly stand upright, and where the normals
  // leave the direction ill-determined (a near-sphere: every axis through its centre explains
  // it; a wide shallow bowl) the RANSAC line wanders. The share of normals each refined axis
  // explains decides (not the energy: each refinement's grid is its own, and the density prefers
  // the axis through a sphere's patch, which revolves the patch onto a short arc); the upright
  // one wins within `table_start_margin`, as only it revolves a side view into a whole sphere.
  // Skipped when the refined RANSAC axis is already upright within 1°: it would repeat the search.
  const bool upright_already = opt.table && std::abs(chosen.axis.direction.normalized().dot(
                                                opt.table->normal.normalized())) >= std::cos(radians(1.0));
  if (opt.table && opt.table_start && !upright_already) {
    const Vec3 up = opt.table->normal.normalized();
    if (const std::optional<Line> start = table_normal_start(cloud, up, centroid)) {
      RandomStream table_rng = rng.substream(0x7AB1E);
      RefinedAxis upright = refine_by_hill_climbing(epts, *start, opt, table_rng);
      const StartVerdict verdict = arbitrate_starts(cloud, chosen.axis, upright.axis, opt);
      fit.ransac_start_explained = verdict.ransac_explained;
      fit.table_start_explained = verdict.table_explained;
      fit.ransac_axis = Line{chosen.axis.point, oriented(chosen.axis.direction)};
      if (verdict.table_wins) {
        chosen = std::move(upright);
        fit.start = "table";
      }
    }
  }
  fit.initial_axis = chosen.start;
  fit.initial_energy = chosen.start_energy;
  fit.energy = chosen.energy;
  fit.evaluations = chosen.evaluations;
  fit.trace = std::move(chosen.trace);
  return chosen;
}

Line reported_axis(const Line& refined, const std::optional<Plane>& table, const Vec3& centroid) {
  Line axis = refined;
  axis.direction = oriented(axis.direction);
  // With a table, h grows away from it (in a camera frame "up" is not +z): the bins' bottom end is
  // the table's.
  if (table && axis.direction.dot(table->normal) < 0.0) axis.direction = -axis.direction;
  axis.point = foot(axis.point, axis.direction, centroid);
  return axis;
}

// ---- 4. Profile curve --------------------------------------------------------------------------

std::vector<RhSample> rh_samples(const Cloud& cloud, const Line& axis) {
  const Vec3 d = axis.direction;
  std::vector<RhSample> obs(cloud.size());
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    const Vec3 v = cloud.points[k] - axis.point;
    const double h = v.dot(d);
    const Vec3 radial = v - h * d;
    const double r = radial.norm();
    const Vec3 nn = cloud.normals[k].normalized();
    const double nr = r > 1e-12 ? nn.dot(radial) / r : 0.0;
    obs[k] = {r, h, nr, nn.dot(d)};
  }
  return obs;
}

double bin_centre(double h0, double bin, int b) { return h0 + (b + 0.5) * bin; }

int hole_tolerance_bins(double bin) { return std::max(1, static_cast<int>(std::ceil(0.004 / bin - 1e-9))); }

double table_height(const RotationalOptions& opt, const Line& axis, double h_lo) {
  double h_table = std::numeric_limits<double>::quiet_NaN();
  if (opt.table) {
    const Plane& t = *opt.table;
    const Vec3& d = axis.direction;
    const double c = t.normal.normalized().dot(d);
    if (std::abs(c) >= std::cos(opt.table_axis_max_deg * kPi / 180.0)) {
      const double ht = -t.signed_distance(axis.point) / c;  // axis ∩ table, along d
      if (c > 0 && ht < h_lo - opt.profile_bin) h_table = ht;
    }
  }
  return h_table;
}

ProfileWalls wall_radii(const std::vector<RhSample>& obs, double h0, double h_hi, double bin) {
  ProfileWalls w;
  w.h0 = h0;
  w.bin = bin;
  const int nb = std::max(1, static_cast<int>(std::ceil((h_hi - h0) / bin + 1e-9)));
  std::vector<std::vector<double>> outer(nb), inner(nb), cap(nb);
  for (const RhSample& o : obs) {
    const int b = std::min(nb - 1, std::max(0, static_cast<int>((o.h - h0) / bin)));
    if (o.nr > 0.3) outer[b].push_back(o.r);
    else if (o.nr < -0.3) inner[b].push_back(o.r);
    else cap[b].push_back(o.r);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  w.r_out.assign(nb, nan);
  w.r_in.assign(nb, nan);
  for (int b = 0; b < nb; ++b) {
    if (!outer[b].empty()) w.r_out[b] = median_of(outer[b]);
    else if (!cap[b].empty() && inner[b].empty()) w.r_out[b] = nearest_rank_quantile(cap[b], 0.95);
    if (inner[b].size() >= 2) {
      const double ri = median_of(inner[b]);
      if (std::isnan(w.r_out[b]) || ri < w.r_out[b] - 0.5 * bin) {
        w.r_in[b] = ri;
        ++w.inner_bins;
        w.inner_points += static_cast<int>(inner[b].size());
      }
    }
    if (!std::isnan(w.r_out[b])) ++w.outer_bins;
  }
  // Seen only from inside (a bowl from above: no outward-facing wall point at any height), the
  // outside is taken at the inside seen: a solid of the thinnest wall the view allows.
  if (w.outer_bins == 0 && w.inner_bins > 0) {
    for (int b = 0; b < nb; ++b) std::swap(w.r_out[b], w.r_in[b]);
    w.outer_bins = w.inner_bins;
    w.inner_bins = w.inner_points = 0;
  }
  return w;
}

std::pair<int, int> fill_gaps(std::vector<double>& v) {
  const int nb = static_cast<int>(v.size());
  int first = -1, last = -1;
  for (int b = 0; b < nb; ++b)
    if (!std::isnan(v[b])) { if (first < 0) first = b; last = b; }
  if (first < 0) return std::pair<int, int>(-1, -1);
  int prev = first;
  for (int b = first + 1; b <= last; ++b) {
    if (std::isnan(v[b])) continue;
    for (int k = prev + 1; k < b; ++k) v[k] = v[prev] + (v[b] - v[prev]) * (k - prev) / double(b - prev);
    prev = b;
  }
  return std::pair<int, int>(first, last);
}

void close_gaps(ProfileWalls& w) {
  std::tie(w.o_first, w.o_last) = fill_gaps(w.r_out);
  w.hollow = w.inner_bins >= std::max(3, w.outer_bins / 10) && w.inner_points >= 10;
  if (w.hollow) std::tie(w.i_first, w.i_last) = fill_gaps(w.r_in);
}

std::vector<RhSample> continue_to_table(ProfileWalls& w, double cell) {
  std::vector<RhSample> continued;
  if (w.o_first <= 0) return continued;
  const int tol = hole_tolerance_bins(w.bin);
  const bool through = w.hollow && w.i_first >= 0 && w.i_first <= w.o_first + tol;
  const double r0 = w.r_out[w.o_first];
  const double ri = through ? w.r_in[w.i_first] : 0.0;
  for (int b = 0; b < w.o_first; ++b) {
    w.r_out[b] = r0;
    continued.push_back({r0, bin_centre(w.h0, w.bin, b), 1.0, 0.0});
  }
  // The inner wall continues from its own lowest bin, which may lie up to `tol` above the
  // outer wall's: every bin below it gets the inner radius (no gap is left undefined).
  if (through) {
    for (int b = 0; b < w.i_first; ++b) {
      w.r_in[b] = ri;
      continued.push_back({ri, bin_centre(w.h0, w.bin, b), -1.0, 0.0});
    }
    w.i_first = 0;
  }
  w.o_first = 0;
  for (double r = ri + 0.5 * cell; r < r0; r += cell) continued.push_back({r, w.h0, 0.0, -1.0});
  return continued;
}

ProfileCurve closed_profile(const ProfileWalls& w) {
  ProfileCurve out;
  if (w.o_first < 0) return out;
  const int o_first = w.o_first, o_last = w.o_last, i_first = w.i_first, i_last = w.i_last;
  auto hc_of = [&](int b) { return bin_centre(w.h0, w.bin, b); };
  std::vector<Vec2>& prof = out.polygon;
  const double hb = hc_of(o_first), ht = hc_of(o_last);
  auto outer_up = [&]() { for (int b = o_first; b <= o_last; ++b) prof.emplace_back(w.r_out[b], hc_of(b)); };
  if (!w.hollow) {
    prof.emplace_back(0.0, hb);
    outer_up();
    prof.emplace_back(0.0, ht);
    return out;
  }
  const int tol = hole_tolerance_bins(w.bin);
  const bool open_top = i_last >= o_last - tol, open_bottom = i_first <= o_first + tol;
  auto inner_down = [&](int from, int to) {
    for (int b = from; b >= to; --b) prof.emplace_back(std::min(w.r_in[b], w.r_out[std::clamp(b, o_first, o_last)]), hc_of(b));
  };
  if (open_top && open_bottom) {  // through hole (a roll)
    outer_up();
    inner_down(i_last, i_first);
  } else if (open_top || (!open_bottom && (o_last - i_last) <= (i_first - o_first))) {  // mug, bowl
    prof.emplace_back(0.0, hb);
    outer_up();
    inner_down(i_last, i_first);
    prof.emplace_back(0.0, hc_of(i_first));
  } else {  // opening at the bottom end of the axis
    outer_up();
    prof.emplace_back(0.0, ht);
    prof.emplace_back(0.0, hc_of(i_last));
    inner_down(i_last, i_first);
  }
  out.hollow = true;
  return out;
}

Profile profile_curve(const std::vector<RhSample>& samples, const Line& axis, const RotationalOptions& opt) {
  double h_lo = std::numeric_limits<double>::infinity(), h_hi = -h_lo;
  for (const RhSample& o : samples) {
    h_lo = std::min(h_lo, o.h);
    h_hi = std::max(h_hi, o.h);
  }
  // An object standing on the table ends there: the bins reach down to it (see RotationalOptions::table).
  const double h_table = table_height(opt, axis, h_lo);
  if (!std::isnan(h_table)) h_lo = h_table;
  ProfileWalls walls = wall_radii(samples, h_lo, h_hi, opt.profile_bin);
  close_gaps(walls);
  Profile out;
  if (!std::isnan(h_table))
    out.continued = continue_to_table(walls, opt.revolve_cell > 0 ? opt.revolve_cell : opt.profile_bin);
  out.curve = closed_profile(walls);
  return out;
}

// ---- 5. Revolve --------------------------------------------------------------------------------

std::vector<RhSample> merged_cells(const std::vector<RhSample>& obs, double cell) {
  if (!(cell > 0)) return obs;
  std::map<std::pair<long, long>, std::pair<RhSample, int>> cells;
  for (const RhSample& o : obs) {
    const std::pair<long, long> key{static_cast<long>(std::floor(o.r / cell)), static_cast<long>(std::floor(o.h / cell))};
    auto& [acc, cnt] = cells[key];
    if (cnt == 0) acc = {0, 0, 0, 0};
    acc.r += o.r; acc.h += o.h; acc.nr += o.nr; acc.nh += o.nh;
    ++cnt;
  }
  std::vector<RhSample> rev;
  rev.reserve(cells.size());
  for (const auto& [key, val] : cells) {
    const double c = val.second;
    rev.push_back({val.first.r / c, val.first.h / c, val.first.nr / c, val.first.nh / c});
  }
  return rev;
}

Cloud revolve(const std::vector<RhSample>& samples, const Line& axis, int segments) {
  const Vec3 d = axis.direction;
  const auto [u1, u2] = perpendicular_basis(d);
  const int S = segments;
  Cloud out;
  out.points.reserve(samples.size() * S);
  out.normals.reserve(samples.size() * S);
  for (int k = 0; k < S; ++k) {
    const double phi = 2.0 * kPi * k / S;
    const Vec3 radial = std::cos(phi) * u1 + std::sin(phi) * u2;
    for (const RhSample& o : samples) {
      out.points.push_back(axis.point + o.h * d + o.r * radial);
      Vec3 nn = o.nr * radial + o.nh * d;
      const double len = nn.norm();
      out.normals.push_back(len > 1e-12 ? Vec3(nn / len) : radial);
    }
  }
  return out;
}

}  // namespace detail

RotationalFit fit_rotational(const Cloud& cloud, const RotationalOptions& opt, RandomStream& rng) {
  check_options(opt);
  RotationalFit fit;
  const std::size_t n = cloud.size();
  const std::size_t min_support = static_cast<std::size_t>(std::max(2, opt.min_support));
  if (n < min_support) {
    fit.reason = "too few points: " + std::to_string(n) + " < " + std::to_string(min_support);
    return fit;
  }
  if (!cloud.has_normals()) {
    fit.reason = "the cloud has no normals";
    return fit;
  }

  Stopwatch sw;
  const std::vector<Vec3> hypotheses = detail::axis_hypotheses(cloud, opt, rng);
  fit.hypotheses = static_cast<int>(hypotheses.size());
  fit.hypotheses_ms = sw.elapsed_ms();
  if (hypotheses.size() < min_support) {
    fit.reason = "too few axis hypotheses: " + std::to_string(hypotheses.size());
    return fit;
  }

  sw.restart();
  const Vec3 centroid = centroid_of(cloud.points);
  const detail::InitialAxis init = detail::initial_axis(hypotheses, opt, min_support, centroid, rng);
  if (!init.found) {
    fit.reason = "too few RANSAC inliers: " + std::to_string(init.inliers);
    return fit;
  }
  fit.inliers = static_cast<int>(init.inliers);
  fit.initial_axis = init.axis;
  fit.axis_ms = sw.elapsed_ms();

  sw.restart();
  const detail::RefinedAxis refined = detail::refine_from_starts(cloud, init.axis, centroid, opt, rng, fit);
  fit.axis = detail::reported_axis(refined.axis, opt.table, centroid);
  fit.refine_ms = sw.elapsed_ms();

  sw.restart();
  const std::vector<detail::RhSample> samples = detail::rh_samples(cloud, fit.axis);
  fit.profile_rh.reserve(samples.size());
  for (const detail::RhSample& o : samples) fit.profile_rh.emplace_back(o.r, o.h);
  detail::Profile profile = detail::profile_curve(samples, fit.axis, opt);
  fit.profile = std::move(profile.curve.polygon);
  fit.hollow = profile.curve.hollow;
  // The completed cloud: observed (r, h) points merged per revolve_cell, and the walls continued
  // to a table, revolved about the axis with their normals.
  std::vector<detail::RhSample> revolved = detail::merged_cells(samples, opt.revolve_cell);
  revolved.insert(revolved.end(), profile.continued.begin(), profile.continued.end());
  fit.completed = detail::revolve(revolved, fit.axis, opt.revolve_segments);
  fit.revolve_ms = sw.elapsed_ms();
  fit.found = true;
  return fit;
}

}  // namespace symgrasp::completion

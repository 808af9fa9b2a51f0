// Linear extrusion (paper §III-B last paragraphs, Fig. 6): similar-normal pair votes clustered on
// the sphere, the extrusion axis perpendicular to the profile's normals, the profile projected
// along it and completed (convex hull, optionally mirrored), extruded over the observed extent and
// sampled. The steps are declared in linear_steps.hpp; `fit_linear` sequences them. See
// extrusion.hpp for the contract.
#include "completion/extrusion/extrusion.hpp"

#include "completion/extrusion/linear_steps.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

namespace symgrasp::completion {
namespace {

/// The points as OpenCV float points (the hull and Douglas–Peucker work in float).
std::vector<cv::Point2f> to_cv(const std::vector<Vec2>& p) {
  std::vector<cv::Point2f> out;
  out.reserve(p.size());
  for (const Vec2& q : p) out.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
  return out;
}

/// Convex hull of `pts`, counter-clockwise.
std::vector<Vec2> hull_of(const std::vector<Vec2>& pts) {
  std::vector<cv::Point2f> hull;
  cv::convexHull(to_cv(pts), hull, false, true);
  std::vector<Vec2> out;
  for (const cv::Point2f& q : hull) out.emplace_back(q.x, q.y);
  if (out.size() >= 3 && polygon_area(out) < 0) std::reverse(out.begin(), out.end());
  return out;
}

/// Points reflected about the line {x : m·x = c} (m unit).
Vec2 reflect(const Vec2& p, const Vec2& m, double c) { return p - 2.0 * (m.dot(p) - c) * m; }

/// The mirror line (normal m, offset c) whose reflection lands most points within `tol` of an
/// observed point; candidates m are the given directions, c every tol/2 over the extent.
bool best_mirror_line(const std::vector<Vec2>& pts, const std::vector<Vec2>& dirs, double tol,
                      Vec2& best_m, double& best_c) {
  // Occupancy hash of the points at cells of size tol; a query checks the 3×3 neighbourhood.
  auto key = [tol](const Vec2& p) {
    const long long i = static_cast<long long>(std::floor(p.x() / tol));
    const long long j = static_cast<long long>(std::floor(p.y() / tol));
    return std::make_pair(i, j);
  };
  struct H {
    std::size_t operator()(const std::pair<long long, long long>& k) const {
      return std::hash<long long>()(k.first * 73856093LL ^ k.second * 19349663LL);
    }
  };
  std::unordered_map<std::pair<long long, long long>, std::vector<int>, H> grid;
  // Subsample: one point per tol/2 cell at most.
  std::vector<Vec2> sub;
  {
    std::unordered_map<std::pair<long long, long long>, int, H> seen;
    for (const Vec2& p : pts) {
      const auto k = std::make_pair(static_cast<long long>(std::floor(p.x() / (0.5 * tol))),
                                    static_cast<long long>(std::floor(p.y() / (0.5 * tol))));
      if (seen.emplace(k, 1).second) sub.push_back(p);
    }
  }
  for (std::size_t i = 0; i < sub.size(); ++i) grid[key(sub[i])].push_back(static_cast<int>(i));
  auto near = [&](const Vec2& q) {
    const auto k = key(q);
    for (long long di = -1; di <= 1; ++di)
      for (long long dj = -1; dj <= 1; ++dj) {
        auto it = grid.find({k.first + di, k.second + dj});
        if (it == grid.end()) continue;
        for (int idx : it->second)
          if ((sub[idx] - q).squaredNorm() <= tol * tol) return true;
      }
    return false;
  };
  int best_score = -1;
  for (const Vec2& m0 : dirs) {
    const Vec2 m = m0.normalized();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec2& p : sub) { lo = std::min(lo, m.dot(p)); hi = std::max(hi, m.dot(p)); }
    for (double c = lo; c <= hi; c += 0.5 * tol) {
      int score = 0;
      for (const Vec2& p : sub) {
        const double d = m.dot(p) - c;
        if (std::abs(d) < tol) continue;  // points on the line match themselves trivially
        if (near(reflect(p, m, c))) ++score;
      }
      if (score > best_score) { best_score = score; best_m = m; best_c = c; }
    }
  }
  return best_score > 0;
}

/// Whether `p` lies inside polygon `poly` (even-odd crossing rule).
bool inside(const std::vector<Vec2>& poly, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

}  // namespace

namespace detail {

std::vector<Vec3> unit_normals(const Cloud& cloud) {
  std::vector<Vec3> normals(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double len = cloud.normals[i].norm();
    normals[i] = len > 0 ? Vec3(cloud.normals[i] / len) : Vec3::Zero();
  }
  return normals;
}

// ---- 1. Votes ----------------------------------------------------------------------------------

std::vector<Vec3> similar_normal_votes(const std::vector<Vec3>& normals, const std::vector<std::size_t>& remaining,
                                       int pairs, double agree, RandomStream& rng) {
  std::vector<Vec3> votes;
  votes.reserve(static_cast<std::size_t>(std::max(0, pairs)));
  const std::size_t m = remaining.size();
  for (int k = 0; k < pairs; ++k) {
    const std::size_t i = rng.uniform_int(m);
    std::size_t j = rng.uniform_int(m - 1);
    if (j >= i) ++j;
    const Vec3& a = normals[remaining[i]];
    const Vec3& b = normals[remaining[j]];
    if (a.dot(b) >= agree) {
      const Vec3 s = a + b;
      if (s.norm() > 1e-12) votes.push_back(s.normalized());
    }
  }
  return votes;
}

// ---- 2. Normal clusters ------------------------------------------------------------------------

void cluster_votes(const std::vector<Vec3>& votes, double angle, int min_votes, int max_clusters,
                   std::vector<Vec3>& centres, std::vector<int>& counts) {
  const double c = std::cos(angle);
  std::vector<char> taken(votes.size(), 0);
  while (static_cast<int>(centres.size()) < max_clusters) {
    int best = -1, best_count = 0;
    for (std::size_t i = 0; i < std::min<std::size_t>(votes.size(), 500); ++i) {
      if (taken[i]) continue;
      int k = 0;
      for (std::size_t j = 0; j < votes.size(); ++j)
        if (!taken[j] && std::abs(votes[i].dot(votes[j])) >= c) ++k;
      if (k > best_count) { best_count = k; best = static_cast<int>(i); }
    }
    if (best < 0 || best_count < min_votes) break;
    Vec3 centre = votes[best];
    for (int iter = 0; iter < 3; ++iter) {
      Vec3 sum = Vec3::Zero();
      for (std::size_t j = 0; j < votes.size(); ++j) {
        if (taken[j]) continue;
        const double d = centre.dot(votes[j]);
        if (std::abs(d) >= c) sum += d >= 0 ? votes[j] : Vec3(-votes[j]);
      }
      if (sum.norm() > 0) centre = sum.normalized();
    }
    int k = 0;
    for (std::size_t j = 0; j < votes.size(); ++j)
      if (!taken[j] && std::abs(centre.dot(votes[j])) >= c) { taken[j] = 1; ++k; }
    if (k < min_votes) break;
    centres.push_back(centre);
    counts.push_back(k);
  }
}

Vec3 mean_normal_direction(const std::vector<Vec3>& normals, const std::vector<std::size_t>& remaining, Vec3 c,
                           double agree) {
  for (int iter = 0; iter < 2; ++iter) {
    Vec3 sum = Vec3::Zero();
    int pos = 0, neg = 0;
    for (std::size_t idx : remaining) {
      const Vec3& nn = normals[idx];
      const double d = nn.dot(c);
      if (std::abs(d) >= agree) {
        sum += d >= 0 ? nn : Vec3(-nn);
        (d >= 0 ? pos : neg)++;
      }
    }
    if (sum.norm() > 0) c = sum.normalized();
    if (neg > pos) c = -c;
  }
  return c;
}

bool face_directions(const std::vector<Vec3>& normals, const LinearOptions& o, RandomStream& rng, LinearFit& fit) {
  // Votes grow with the square of a face's share, so one global vote threshold would drop small
  // faces; rounds keep them.
  const std::size_t n = normals.size();
  const double agree = std::cos(radians(o.normal_agreement_deg));
  const double cluster_cos = std::cos(radians(o.cluster_angle_deg));
  std::vector<std::size_t> remaining(n);
  for (std::size_t i = 0; i < n; ++i) remaining[i] = i;
  const std::size_t min_points = std::max<std::size_t>(
      static_cast<std::size_t>(o.min_support), static_cast<std::size_t>(std::ceil(o.min_cluster_share * n)));
  while (static_cast<int>(fit.face_normals.size()) < std::max(1, o.max_clusters) && remaining.size() >= min_points) {
    const std::vector<Vec3> votes = similar_normal_votes(normals, remaining, o.pairs, agree, rng);
    if (fit.face_normals.empty()) fit.votes = static_cast<int>(votes.size());
    if (static_cast<int>(votes.size()) < o.min_support) {
      if (fit.face_normals.empty()) return false;
      break;
    }
    std::vector<Vec3> centres;
    std::vector<int> counts;
    cluster_votes(votes, radians(o.cluster_angle_deg), 1, 1, centres, counts);
    if (centres.empty()) break;
    const Vec3 c = mean_normal_direction(normals, remaining, centres[0], agree);
    std::vector<std::size_t> rest;
    std::size_t members = 0;
    for (std::size_t idx : remaining) {
      if (std::abs(normals[idx].dot(c)) >= cluster_cos) ++members;
      else rest.push_back(idx);
    }
    if (members < min_points) break;
    bool duplicate = false;
    for (const Vec3& f : fit.face_normals)
      if (std::abs(f.dot(c)) >= cluster_cos) duplicate = true;
    if (!duplicate) {
      fit.face_normals.push_back(c);
      fit.cluster_votes.push_back(counts[0]);
      fit.cluster_points.push_back(static_cast<int>(members));
    }
    remaining.swap(rest);
  }
  return true;
}

// ---- 3. Extrusion direction --------------------------------------------------------------------

AxisScore score_axis(const std::vector<Vec3>& normals, const Vec3& a, double tol) {
  const double s = std::sin(tol), c = std::cos(tol);
  std::size_t perp = 0, par = 0;
  for (const Vec3& n : normals) {
    const double d = std::abs(n.dot(a));
    if (d <= s) ++perp;
    else if (d >= c) ++par;
  }
  const double n = static_cast<double>(normals.size());
  return {perp / n, par / n};
}

Vec3 refine_axis(const std::vector<Vec3>& normals, Vec3 a, double tol) {
  const double s = std::sin(tol), c = std::cos(tol);
  for (int iter = 0; iter < 3; ++iter) {
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (const Vec3& n : normals) {
      const double d = std::abs(n.dot(a));
      if (d <= s) M += n * n.transpose();
      else if (d >= c) M += Eigen::Matrix3d::Identity() - n * n.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M);
    const Eigen::Vector3d ev = es.eigenvalues();
    if (!(ev(1) > 4.0 * ev(0)) || ev(1) <= 0) break;  // ambiguous: keep the candidate
    Vec3 b = es.eigenvectors().col(0).normalized();
    if (b.dot(a) < 0) b = -b;
    a = b;
  }
  return a;
}

std::vector<Vec3> axis_candidates(const std::vector<Vec3>& face_normals) {
  std::vector<Vec3> candidates = face_normals;
  for (std::size_t a = 0; a < face_normals.size(); ++a)
    for (std::size_t b = a + 1; b < face_normals.size(); ++b) {
      const Vec3 x = face_normals[a].cross(face_normals[b]);
      if (x.norm() >= std::sin(radians(20.0))) candidates.push_back(x.normalized());
    }
  return candidates;
}

int choose_axis_candidate(const std::vector<Vec3>& candidates, const std::vector<Vec3>& normals,
                          const std::optional<Vec3>& up, double tol) {
  std::vector<AxisScore> scores;
  double best_explained = 0;
  for (const Vec3& c : candidates) {
    scores.push_back(score_axis(normals, c, tol));
    best_explained = std::max(best_explained, scores.back().explained());
  }
  int chosen = -1;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    if (scores[k].explained() < best_explained - 0.05 || scores[k].perpendicular <= 0) continue;
    if (chosen < 0) { chosen = static_cast<int>(k); continue; }
    const bool better = up ? std::abs(candidates[k].dot(*up)) > std::abs(candidates[chosen].dot(*up)) + 1e-9
                           : scores[k].perpendicular > scores[chosen].perpendicular + 1e-12;
    if (better) chosen = static_cast<int>(k);
  }
  return chosen;
}

Vec3 signed_axis(Vec3 axis, const std::optional<Vec3>& up) {
  if (up && std::abs(axis.dot(*up)) > 1e-6) {
    if (axis.dot(*up) < 0) axis = -axis;
  } else {
    int k;
    axis.cwiseAbs().maxCoeff(&k);
    if (axis(k) < 0) axis = -axis;
  }
  return axis;
}

std::optional<Vec3> up_direction(const LinearOptions& o) {
  std::optional<Vec3> up;
  if (o.table) up = o.table->normal.normalized();
  else if (o.up && o.up->norm() > 0) up = o.up->normalized();
  return up;
}

std::optional<Vec3> extrusion_direction(const std::vector<Vec3>& normals, const std::vector<Vec3>& face_normals,
                                        const std::optional<Vec3>& up, double tol) {
  const std::vector<Vec3> candidates = axis_candidates(face_normals);
  const int chosen = choose_axis_candidate(candidates, normals, up, tol);
  if (chosen < 0) return std::nullopt;
  return signed_axis(refine_axis(normals, candidates[chosen], tol), up);
}

// ---- 4. Profile frame and extent ---------------------------------------------------------------

ProfileFrame profile_frame(const std::vector<Vec3>& points, const Vec3& axis, const std::vector<Vec3>& face_normals,
                           const std::optional<Vec3>& up, const std::optional<Plane>& table, double tol) {
  Vec3 ydir = Vec3::Zero();
  if (up) {
    const Vec3 yp = *up - up->dot(axis) * axis;
    if (yp.norm() > std::sin(radians(30.0))) ydir = yp.normalized();
  }
  if (ydir.isZero()) {
    for (const Vec3& f : face_normals) {
      const Vec3 yp = f - f.dot(axis) * axis;
      if (yp.norm() > std::cos(radians(30.0))) { ydir = yp.normalized(); break; }
    }
  }
  if (ydir.isZero()) {
    const Vec3 t = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    ydir = (t - t.dot(axis) * axis).normalized();
  }
  const Vec3 xdir = ydir.cross(axis).normalized();
  ProfileFrame frame;
  frame.origin = Vec3::Zero();
  for (const Vec3& p : points) frame.origin += p;
  frame.origin /= static_cast<double>(points.size());
  frame.horizontal = up && std::abs(axis.dot(*up)) < std::sin(tol);
  frame.vertical = up && std::abs(axis.dot(*up)) > std::cos(tol);
  if (table && frame.horizontal) frame.origin -= table->signed_distance(frame.origin) / table->normal.norm() * up.value();
  frame.R.col(0) = xdir;
  frame.R.col(1) = ydir;
  frame.R.col(2) = axis;
  return frame;
}

void project_to_profile(const std::vector<Vec3>& points, const ProfileFrame& frame, std::vector<Vec2>& uv,
                        std::vector<double>& w) {
  const std::size_t n = points.size();
  uv.resize(n);
  w.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 q = frame.R.transpose() * (points[i] - frame.origin);
    uv[i] = Vec2(q.x(), q.y());
    w[i] = q.z();
  }
}

std::pair<double, double> trimmed_extent(const std::vector<double>& w, const LinearOptions& o,
                                         const ProfileFrame& frame) {
  double w_min = nearest_rank_quantile(w, o.trim_share);
  const double w_max = nearest_rank_quantile(w, 1.0 - o.trim_share);
  if (o.table && frame.vertical) {
    // Where the axis line through the origin meets the table.
    const Vec3 axis = frame.R.col(2);
    const double t = -o.table->signed_distance(frame.origin) / o.table->normal.dot(axis);
    w_min = std::min(w_min, t);
  }
  return {w_min, w_max};
}

// ---- 5. Cross-section polygon ------------------------------------------------------------------

std::vector<Vec2> trimmed_profile_points(const std::vector<Vec2>& uv, double trim_share) {
  const std::size_t n = uv.size();
  std::vector<char> keep(n, 1);
  if (trim_share > 0) {
    for (int k = 0; k < 36; ++k) {
      const Vec2 d(std::cos(k * kPi / 36), std::sin(k * kPi / 36));
      std::vector<double> proj(n);
      for (std::size_t i = 0; i < n; ++i) proj[i] = d.dot(uv[i]);
      const double lo = nearest_rank_quantile(proj, trim_share), hi = nearest_rank_quantile(proj, 1.0 - trim_share);
      for (std::size_t i = 0; i < n; ++i)
        if (proj[i] < lo || proj[i] > hi) keep[i] = 0;
    }
  }
  std::vector<Vec2> kept;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) kept.push_back(uv[i]);
  return kept;
}

std::vector<Vec2> cross_section(std::vector<Vec2> kept, const LinearOptions& o, const std::vector<Vec3>& face_normals,
                                const ProfileFrame& frame) {
  if (o.profile == "mirror") {
    const Vec3 xdir = frame.R.col(0), ydir = frame.R.col(1);
    std::vector<Vec2> dirs;
    for (const Vec3& f : face_normals) {
      const Vec2 d(f.dot(xdir), f.dot(ydir));
      if (d.norm() > 0.5) { dirs.push_back(d.normalized()); dirs.emplace_back(-d.y() / d.norm(), d.x() / d.norm()); }
    }
    dirs.emplace_back(1.0, 0.0);  // the x = 0 family: the line along up for a horizontal axis
    Vec2 m;
    double c;
    if (best_mirror_line(kept, dirs, o.mirror_tolerance, m, c)) {
      const std::size_t k0 = kept.size();
      for (std::size_t i = 0; i < k0; ++i) kept.push_back(reflect(kept[i], m, c));
    }
  }
  std::vector<Vec2> poly = hull_of(kept);
  if (o.table && frame.horizontal) {
    // The object rests on the table: its profile reaches down to v = 0 below every hull vertex.
    std::vector<Vec2> ext = poly;
    for (const Vec2& p : poly)
      if (p.y() > 0) ext.emplace_back(p.x(), 0.0);
    poly = hull_of(ext);
  }
  if (o.simplify > 0 && poly.size() > 3) {
    std::vector<cv::Point2f> simp;
    cv::approxPolyDP(to_cv(poly), simp, o.simplify, true);
    if (simp.size() >= 3) {
      std::vector<Vec2> s;
      for (const cv::Point2f& q : simp) s.emplace_back(q.x, q.y);
      if (polygon_area(s) < 0) std::reverse(s.begin(), s.end());
      poly = s;
    }
  }
  return poly;
}

// ---- 6. Extruded completion --------------------------------------------------------------------

Cloud sample_prism(const std::vector<Vec2>& poly, double w_min, double w_max, const Pose& world_T_profile,
                   double spacing) {
  const Eigen::Matrix3d R = world_T_profile.linear();
  const double s = spacing > 0 ? spacing : 0.003;
  const int nw = std::max(1, static_cast<int>(std::ceil((w_max - w_min) / s)));
  const double dw = (w_max - w_min) / nw;
  Cloud out;
  auto emit = [&](const Vec3& p_local, const Vec3& n_local) {
    out.points.push_back(world_T_profile * p_local);
    out.normals.push_back(R * n_local);
  };
  for (std::size_t i = 0; i < poly.size(); ++i) {  // walls: outward edge normals
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    const double len = (b - a).norm();
    if (len <= 0) continue;
    const Vec2 t = (b - a) / len;
    const Vec3 nrm(t.y(), -t.x(), 0.0);  // outward for a counter-clockwise polygon
    const int ne = std::max(1, static_cast<int>(std::ceil(len / s)));
    for (int e = 0; e < ne; ++e) {
      const Vec2 q = a + (e + 0.5) / ne * (b - a);
      for (int k = 0; k < nw; ++k) emit(Vec3(q.x(), q.y(), w_min + (k + 0.5) * dw), nrm);
    }
  }
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  for (const Vec2& p : poly) {
    umin = std::min(umin, p.x()); umax = std::max(umax, p.x());
    vmin = std::min(vmin, p.y()); vmax = std::max(vmax, p.y());
  }
  for (double u = umin + 0.5 * s; u < umax; u += s)  // caps: ±axis
    for (double v = vmin + 0.5 * s; v < vmax; v += s)
      if (inside(poly, Vec2(u, v))) {
        emit(Vec3(u, v, w_min), Vec3(0, 0, -1));
        emit(Vec3(u, v, w_max), Vec3(0, 0, 1));
      }
  return out;
}

}  // namespace detail

LinearFit fit_linear(const Cloud& cloud, const LinearOptions& o, RandomStream& rng) {
  if (o.profile != "hull" && o.profile != "mirror")
    throw std::invalid_argument("fit_linear: profile must be \"hull\" or \"mirror\", not \"" + o.profile + "\"");
  Stopwatch clock;
  LinearFit fit;
  auto fail = [&](const std::string& why) {
    fit.found = false;
    fit.reason = why;
    fit.analysis_ms = clock.elapsed_ms();
    return fit;
  };
  const std::size_t n = cloud.size();
  if (static_cast<int>(n) < o.min_support)
    return fail("too few points: " + std::to_string(n) + " < min_support " + std::to_string(o.min_support));
  if (!cloud.has_normals()) return fail("the cloud has no normals");
  const std::vector<Vec3> normals = detail::unit_normals(cloud);

  // 1–2. Votes and normal clusters: the face directions.
  if (!detail::face_directions(normals, o, rng, fit))
    return fail("too few similar-normal pairs: " + std::to_string(fit.votes) + " votes < min_support " +
                std::to_string(o.min_support));
  if (fit.face_normals.empty()) return fail("no normal cluster holds min_cluster_share of the points");

  // 3. The extrusion direction.
  const double tol = radians(o.perpendicular_tolerance_deg);
  const std::optional<Vec3> up = detail::up_direction(o);
  const std::optional<Vec3> axis = detail::extrusion_direction(normals, fit.face_normals, up, tol);
  if (!axis) return fail("no axis candidate is perpendicular to any point's normal");
  fit.axis = *axis;
  const detail::AxisScore final_score = detail::score_axis(normals, *axis, tol);
  fit.quality = final_score.perpendicular;
  fit.explained = final_score.explained();

  // 4. Profile frame and the trimmed extent along the axis.
  const detail::ProfileFrame frame = detail::profile_frame(cloud.points, *axis, fit.face_normals, up, o.table, tol);
  fit.world_T_profile = Pose::Identity();
  fit.world_T_profile.linear() = frame.R;
  fit.world_T_profile.translation() = frame.origin;
  std::vector<Vec2> uv;
  std::vector<double> w;
  detail::project_to_profile(cloud.points, frame, uv, w);
  std::tie(fit.w_min, fit.w_max) = detail::trimmed_extent(w, o, frame);

  // 5. The cross-section polygon.
  std::vector<Vec2> kept = detail::trimmed_profile_points(uv, o.trim_share);
  if (kept.size() < 3) return fail("too few profile points after trimming");
  std::vector<Vec2> poly = detail::cross_section(std::move(kept), o, fit.face_normals, frame);
  if (poly.size() < 3 || polygon_area(poly) <= 1e-8) return fail("degenerate profile (area below 0.01 cm²)");
  if (!(fit.w_max > fit.w_min)) return fail("no extent along the axis");
  fit.polygon = poly;

  // 6. The extruded completion.
  fit.completed = detail::sample_prism(fit.polygon, fit.w_min, fit.w_max, fit.world_T_profile, o.sample_spacing);
  fit.found = true;
  fit.analysis_ms = clock.elapsed_ms();
  return fit;
}

}  // namespace symgrasp::completion

// The verdict rules of a completion (from the cloud, the table and the completion, never the
// truth) and a completion's parameters.json.
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <functional>
#include <cmath>

#include "pipeline/pipeline.hpp"

namespace symgrasp::pipeline {

double principal_extent(const std::vector<Vec3>& points) {
  if (points.size() < 2) return 0.0;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : points) mean += p;
  mean /= double(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Matrix3d axes = eig.eigenvectors();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& p : points) {
    const Vec3 q = axes.transpose() * (p - mean);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (hi - lo).maxCoeff();
}

void judge(Completion& c, const Cloud& observed, const completion::SuperquadricOptions& bounds,
           const VerdictOptions& options) {
  const std::vector<Vec3>& shape = c.mesh.vertices.empty() ? c.completed.points : c.mesh.vertices;
  c.observed_extent = principal_extent(observed.points);
  c.completed_extent = principal_extent(shape);
  c.below_table = 0.0;
  if (c.table_known && !shape.empty()) {
    double lowest = std::numeric_limits<double>::infinity();
    for (const Vec3& p : shape) lowest = std::min(lowest, c.table.signed_distance(p));
    c.below_table = std::max(0.0, -lowest);
  }
  if (c.status == Status::kFailed) return;
  std::vector<std::string> reasons;
  if (c.superquadric) {
    const Vec3& size = c.superquadric->shape.size;
    for (int k = 0; k < 3; ++k) {
      if (size[k] >= bounds.size_max * (1.0 - options.bound_tolerance))
        reasons.push_back(fmt::format("superquadric half-axis {} is at its upper bound ({:.1f} mm)", "abc"[k], size[k] * 1e3));
      else if (size[k] <= bounds.size_min * (1.0 + options.bound_tolerance))
        reasons.push_back(fmt::format("superquadric half-axis {} is at its lower bound ({:.1f} mm)", "abc"[k], size[k] * 1e3));
    }
  }
  if (c.below_table > options.below_table)
    reasons.push_back(fmt::format("the completion extends {:.1f} mm below the table (more than {:.1f} mm)",
                                  c.below_table * 1e3, options.below_table * 1e3));
  if (c.completed_extent > options.oversize_factor * c.observed_extent)
    reasons.push_back(fmt::format("the completion's largest size {:.1f} mm exceeds {:g} x the observed extent {:.1f} mm",
                                  c.completed_extent * 1e3, options.oversize_factor, c.observed_extent * 1e3));
  if (c.free_space > options.free_space_max)
    reasons.push_back(fmt::format("{:.0f} % of the completion's surface lies where the sensor saw through it (more than {:.0f} %)",
                                  c.free_space * 100, options.free_space_max * 100));
  c.status = reasons.empty() ? Status::kOk : Status::kSuspect;
  c.reason.clear();
  for (const auto& r : reasons) c.reason += (c.reason.empty() ? "" : "; ") + r;
}

double free_space_violation(const Completion& c, const View& input, double depth_tolerance, int mask_margin_px,
                            double table_band) {
  if (c.completed.points.empty()) return 0.0;
  const View view = input.has_image() ? input : completion::with_virtual_image(input, Intrinsics{}, 2);
  const Intrinsics& K = view.intrinsics;
  const Pose camera_T_world = view.world_T_camera.inverse();
  const Vec3 eye = view.world_T_camera.translation();
  const std::size_t n = c.completed.points.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + 3999) / 4000);
  std::size_t counted = 0, violations = 0;
  for (std::size_t i = 0; i < n; i += stride) {
    const Vec3& q = c.completed.points[i];
    const Vec3 pc = camera_T_world * q;
    if (!(pc.z() > 1e-6)) continue;
    const Vec2 px = K.project(pc);
    const int u = int(std::lround(px.x())), v = int(std::lround(px.y()));
    if (!view.depth.contains(u, v)) continue;
    ++counted;
    bool near_mask = false;
    for (int dv = -mask_margin_px; dv <= mask_margin_px && !near_mask; ++dv)
      for (int du = -mask_margin_px; du <= mask_margin_px && !near_mask; ++du)
        near_mask = view.mask.contains(u + du, v + dv) && view.mask.at(u + du, v + dv) != 0;
    const float measured = view.depth.at(u, v);
    if (near_mask) {
      if (view.mask.at(u, v) != 0 && measured > 0 && pc.z() < measured - depth_tolerance) ++violations;
      continue;
    }
    if (input.has_image()) {
      if (measured > 0 && measured > pc.z() + depth_tolerance) ++violations;
    } else if (c.table_known && c.table.signed_distance(q) > table_band) {
      // Where the ray through q meets the table: the sensor saw the table there unless q hid it.
      const Vec3 dir = (q - eye).normalized();
      const double along = c.table.normal.dot(dir);
      if (along < -1e-9) {
        const double t = -c.table.signed_distance(eye) / along;  // eye + t dir on the plane
        if (t > (q - eye).norm() + depth_tolerance) ++violations;
      }
    }
  }
  return counted ? double(violations) / double(counted) : 0.0;
}

namespace {

using results::Json;

Json vec_json(const Vec3& v) { return Json(Json::Array{v.x(), v.y(), v.z()}); }

Json polygon_json(const std::vector<Vec2>& polygon) {
  Json out = Json::array();
  for (const Vec2& p : polygon) out.push_back(Json(Json::Array{p.x(), p.y()}));
  return out;
}

}  // namespace

/// Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise. In double precision:
/// OpenCV's convexHull and minAreaRect take float points (0.1 µm steps at a metre).
namespace {
std::vector<Vec2> convex_hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Vec2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}
}  // namespace

Vec3 footprint_size(const std::vector<Vec3>& points, const Plane& table) {
  if (points.empty()) return Vec3::Zero();
  const Vec3 n = table.normal.normalized();
  const Vec3 a = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
  const Vec3 b = n.cross(a);
  std::vector<Vec2> flat;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& p : points) {
    flat.emplace_back(p.dot(a), p.dot(b));
    const double h = table.signed_distance(p);
    lo = std::min(lo, h), hi = std::max(hi, h);
  }
  const std::vector<Vec2> hull = convex_hull(flat);
  double best_area = std::numeric_limits<double>::infinity();
  Vec2 best(0, 0);
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 e = (hull[(i + 1) % hull.size()] - hull[i]).normalized();
    const Vec2 f(-e.y(), e.x());
    double e0 = std::numeric_limits<double>::infinity(), e1 = -e0, f0 = e0, f1 = -e0;
    for (const Vec2& q : hull) e0 = std::min(e0, q.dot(e)), e1 = std::max(e1, q.dot(e)), f0 = std::min(f0, q.dot(f)), f1 = std::max(f1, q.dot(f));
    const double area = (e1 - e0) * (f1 - f0);
    if (area < best_area) best_area = area, best = Vec2(e1 - e0, f1 - f0);
  }
  std::array<double, 3> s{best.x(), best.y(), hi - lo};
  std::sort(s.begin(), s.end(), std::greater<>());
  return Vec3(s[0], s[1], s[2]);
}


results::Json completion_json(const Completion& c) {
  Json j = Json::object();
  j["method"] = MethodToString(c.method);
  j["kind"] = KindToString(c.kind);
  j["status"] = StatusToString(c.status);
  j["reason"] = c.reason;
  j["table_constraint"] = c.table_known;
  j["table_plane"] = Json(Json::Array{c.table.normal.x(), c.table.normal.y(), c.table.normal.z(), c.table.offset});
  if (!c.table_known)
    j["table_note"] = "no table was given: no table constraint was applied (the plane above is the guess through the "
                      "lowest point along up, used only for the up direction)";
  j["observed_points"] = c.observed_points;
  j["observed_extent_m"] = c.observed_extent;
  j["completed_extent_m"] = c.completed_extent;
  j["below_table_m"] = c.below_table;
  j["free_space_violation"] = c.free_space;
  j["completed_points"] = c.completed.size();
  j["mesh_faces"] = c.mesh.faces.size();
  if (c.symmetry) {
    const auto& s = *c.symmetry;
    Json o = Json::object();
    o["found"] = s.found;
    o["plane_normal"] = vec_json(s.plane.normal);
    o["plane_offset_m"] = s.plane.offset;
    o["delta1_px"] = s.delta1_px;
    o["delta2_m"] = s.delta2;
    o["mirrored_points"] = s.mirrored.size();
    j["symmetry"] = o;
  }
  if (c.superquadric) {
    const auto& f = *c.superquadric;
    Json o = Json::object();
    o["half_axes_m"] = vec_json(f.shape.size);
    o["e1"] = f.shape.e1;
    o["e2"] = f.shape.e2;
    o["centre_m"] = vec_json(f.shape.world_T_sq.translation());
    const Eigen::Quaterniond q(f.shape.world_T_sq.linear());
    o["rotation_wxyz"] = Json(Json::Array{q.w(), q.x(), q.y(), q.z()});
    o["cost"] = f.cost;
    o["iterations"] = f.iterations;
    o["converged"] = f.converged;
    j["superquadric"] = o;
  }
  if (c.extrusion) {
    const auto& x = *c.extrusion;
    Json o = Json::object();
    o["kind"] = x.kind;
    o["rotational_score"] = x.rotational_score;
    o["linear_score"] = x.linear_score;
    if (x.kind == "rotational") {
      o["axis_point_m"] = vec_json(x.rotational.axis.point);
      o["axis_direction"] = vec_json(x.rotational.axis.direction);
      o["axis_start"] = x.rotational.start;
      o["hollow"] = x.rotational.hollow;
      o["profile_rh_m"] = polygon_json(x.rotational.profile);
    } else if (x.kind == "linear") {
      o["axis_direction"] = vec_json(x.linear.axis);
      o["profile_origin_m"] = vec_json(x.linear.world_T_profile.translation());
      o["profile_uv_m"] = polygon_json(x.linear.polygon);
      o["extent_m"] = Json(Json::Array{x.linear.w_min, x.linear.w_max});
    }
    j["extrusion"] = o;
  }
  j["times_ms"] = Json(Json::Object{{"symmetry", c.times.symmetry_ms}, {"fit", c.times.fit_ms},
                                    {"analysis", c.times.analysis_ms}, {"mesh", c.times.mesh_ms},
                                    {"total", c.times.total_ms}});
  j["digest"] = c.digest;
  return j;
}

}  // namespace symgrasp::pipeline

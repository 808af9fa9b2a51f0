// completion/surface: exact meshes of rotational (lathe_mesh) and linear (extrusion_mesh)
// completions from their profiles, with core's procedural shapes, mapped into the world.
#include "completion/surface/surface.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace symgrasp::completion {
namespace {

bool finite(const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

bool on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

// Closed segments ab and cd share a point (touching counts).
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b);
  const double d3 = orient(a, b, c), d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  return (d1 == 0 && on_segment(c, d, a)) || (d2 == 0 && on_segment(c, d, b)) ||
         (d3 == 0 && on_segment(a, b, c)) || (d4 == 0 && on_segment(a, b, d));
}

// Throws unless the closed polygon is simple: no repeated consecutive point, no two
// non-adjacent edges meeting, no edge folding back onto its neighbour. O(n²): profiles are small.
void check_simple(const std::vector<Vec2>& poly, const char* who) {
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 &a = poly[i], &b = poly[(i + 1) % n], &c = poly[(i + 2) % n];
    if (a == b) throw std::invalid_argument(std::string(who) + ": repeated polygon point");
    // b's neighbours on the same side of b along one line: the polygon folds back (a spike).
    if (orient(a, b, c) == 0 && (a - b).dot(c - b) > 0)
      throw std::invalid_argument(std::string(who) + ": the polygon folds back on itself");
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segments_meet(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]))
        throw std::invalid_argument(std::string(who) + ": the polygon is not simple (edges " +
                                    std::to_string(i) + " and " + std::to_string(j) + " meet)");
    }
}

// Axis frame: origin axis.point, z along the (unit) direction, x the cross product of z with the
// world axis least aligned with it (a fixed choice, so the same axis gives the same mesh).
Pose axis_frame(const Line& axis) {
  if (!axis.point.allFinite() || !axis.direction.allFinite())
    throw std::invalid_argument("lathe_mesh: axis point and direction must be finite");
  const double n = axis.direction.norm();
  if (!(n > 1e-12)) throw std::invalid_argument("lathe_mesh: axis direction is zero");
  const Vec3 z = axis.direction / n;
  Eigen::Index least = 0;
  z.cwiseAbs().minCoeff(&least);
  const Vec3 x = Vec3::Unit(least).cross(z).normalized();
  const Vec3 y = z.cross(x);
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = axis.point;
  return T;
}

// Where closed segments ab and cd meet: their crossing, or a touching point.
Vec2 meeting_point(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b);
  if (d1 != d2 && ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0))) {
    const double t = d1 / (d1 - d2);
    return a + t * (b - a);
  }
  if (d1 == 0 && on_segment(c, d, a)) return a;
  if (d2 == 0 && on_segment(c, d, b)) return b;
  if (orient(a, b, c) == 0 && on_segment(a, b, c)) return c;
  return d;
}

// Drops repeated consecutive points and spikes; true when anything was dropped.
bool drop_repeats_and_spikes(std::vector<Vec2>& poly) {
  for (std::size_t i = 0; poly.size() >= 3 && i < poly.size(); ++i) {
    const std::size_t n = poly.size();
    const Vec2 &a = poly[(i + n - 1) % n], &b = poly[i], &c = poly[(i + 1) % n];
    if (a == b || (orient(a, b, c) == 0 && (a - b).dot(c - b) > 0)) {
      poly.erase(poly.begin() + std::ptrdiff_t(i));
      return true;
    }
  }
  return false;
}

}  // namespace

std::vector<Vec2> simple_polygon(const std::vector<Vec2>& polygon) {
  std::vector<Vec2> poly = polygon;
  const double sign = polygon_area(polygon) >= 0 ? 1.0 : -1.0;
  while (poly.size() >= 3) {
    if (drop_repeats_and_spikes(poly)) continue;
    const std::size_t n = poly.size();
    bool cut = false;
    for (std::size_t i = 0; i < n && !cut; ++i)
      for (std::size_t j = i + 2; j < n && !cut; ++j) {
        if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
        const Vec2 &a = poly[i], &b = poly[(i + 1) % n], &c = poly[j], &d = poly[(j + 1) % n];
        if (!segments_meet(a, b, c, d)) continue;
        const Vec2 x = meeting_point(a, b, c, d);
        // The two loops the meeting splits the polygon into; the larger one in the polygon's sense stays.
        std::vector<Vec2> inner{x}, outer;
        for (std::size_t k = i + 1; k <= j; ++k) inner.push_back(poly[k]);
        for (std::size_t k = j + 1; k < n; ++k) outer.push_back(poly[k]);
        for (std::size_t k = 0; k <= i; ++k) outer.push_back(poly[k]);
        outer.push_back(x);
        poly = sign * polygon_area(inner) > sign * polygon_area(outer) ? inner : outer;
        cut = true;
      }
    if (!cut) break;
  }
  return poly;
}

Mesh lathe_mesh(const Line& axis, const std::vector<Vec2>& profile_rh, int segments) {
  if (profile_rh.size() < 3)
    throw std::invalid_argument("lathe_mesh: the profile needs >= 3 points, got " +
                                std::to_string(profile_rh.size()));
  if (segments < 3)
    throw std::invalid_argument("lathe_mesh: segments must be >= 3, got " +
                                std::to_string(segments));
  for (const Vec2& p : profile_rh) {
    if (!finite(p)) throw std::invalid_argument("lathe_mesh: non-finite profile point");
    if (p.x() < 0) throw std::invalid_argument("lathe_mesh: negative radius in the profile");
  }
  check_simple(profile_rh, "lathe_mesh");
  if (!(polygon_area(profile_rh) > 0))
    throw std::invalid_argument(
        "lathe_mesh: the (r, h) profile must be counter-clockwise with a positive area");
  const Pose world_T_axis = axis_frame(axis);
  return transformed(make_revolved_profile(profile_rh, segments), world_T_axis);
}

Mesh extrusion_mesh(const Pose& world_T_profile, const std::vector<Vec2>& polygon_uv, double w_min,
                    double w_max) {
  if (polygon_uv.size() < 3)
    throw std::invalid_argument("extrusion_mesh: the polygon needs >= 3 points, got " +
                                std::to_string(polygon_uv.size()));
  for (const Vec2& p : polygon_uv)
    if (!finite(p)) throw std::invalid_argument("extrusion_mesh: non-finite polygon point");
  if (!std::isfinite(w_min) || !std::isfinite(w_max) || !(w_max > w_min))
    throw std::invalid_argument("extrusion_mesh: need finite w_min < w_max");
  if (!world_T_profile.matrix().allFinite())
    throw std::invalid_argument("extrusion_mesh: non-finite pose");
  check_simple(polygon_uv, "extrusion_mesh");
  if (!(polygon_area(polygon_uv) > 0))
    throw std::invalid_argument("extrusion_mesh: the (u, v) polygon must be counter-clockwise");
  const Pose world_T_prism = world_T_profile * Eigen::Translation3d(0.0, 0.0, w_min);
  return transformed(make_extruded_polygon(polygon_uv, w_max - w_min), world_T_prism);
}

}  // namespace symgrasp::completion

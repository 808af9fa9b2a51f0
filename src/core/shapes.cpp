// Procedural closed meshes with exactly known geometry: icospheres, solids of revolution of a
// closed (r, z) profile, and prisms. They give the dataset its ground truth and the tests their
// known answers.
#include "core/core.hpp"

#include <cmath>
#include <map>

namespace symgrasp {
namespace {

// Ear clipping of a simple counter-clockwise polygon (Meisters 1975); O(n^2), fine for profiles.
std::vector<Eigen::Vector3i> triangulate_polygon(const std::vector<Vec2>& poly) {
  std::vector<int> idx(poly.size());
  for (std::size_t i = 0; i < poly.size(); ++i) idx[i] = int(i);
  auto cross = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  };
  std::vector<Eigen::Vector3i> tris;
  std::size_t guard = 0;
  while (idx.size() > 3 && guard++ < 10 * poly.size() * poly.size()) {
    bool clipped = false;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const int ia = idx[(k + idx.size() - 1) % idx.size()], ib = idx[k], ic = idx[(k + 1) % idx.size()];
      const Vec2 &a = poly[ia], &b = poly[ib], &c = poly[ic];
      if (cross(a, b, c) <= 1e-15) continue;  // reflex or degenerate corner
      bool contains = false;
      for (int j : idx) {
        if (j == ia || j == ib || j == ic) continue;
        const Vec2& p = poly[j];
        if (cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0) { contains = true; break; }
      }
      if (contains) continue;
      tris.emplace_back(ia, ib, ic);
      idx.erase(idx.begin() + long(k));
      clipped = true;
      break;
    }
    if (!clipped) throw std::invalid_argument("triangulate_polygon: polygon is not simple and counter-clockwise");
  }
  if (idx.size() == 3) tris.emplace_back(idx[0], idx[1], idx[2]);
  return tris;
}

}  // namespace

double polygon_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

double polygon_perimeter(const std::vector<Vec2>& p) {
  double len = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) len += (p[(i + 1) % p.size()] - p[i]).norm();
  return len;
}

double revolved_profile_volume(const std::vector<Vec2>& p) {
  // V = 2π ∬ r dr dz = 2π ∮ r²/2 dz (Green), exact per straight edge.
  double v = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % p.size()];
    v += (b.y() - a.y()) * (a.x() * a.x() + a.x() * b.x() + b.x() * b.x()) / 6.0;
  }
  return 2.0 * kPi * v;
}

double revolved_profile_area(const std::vector<Vec2>& p) {
  double area = 0.0;  // each edge sweeps a frustum band π (r0 + r1) L
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % p.size()];
    area += kPi * (a.x() + b.x()) * (b - a).norm();
  }
  return area;
}

Mesh make_icosphere(double radius, int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  m.vertices = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& v : m.vertices) v.normalize();
  m.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return midpoint[key] = int(m.vertices.size()) - 1;
    };
    std::vector<Eigen::Vector3i> faces;
    faces.reserve(m.faces.size() * 4);
    for (const auto& f : m.faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      faces.emplace_back(f[0], ab, ca);
      faces.emplace_back(f[1], bc, ab);
      faces.emplace_back(f[2], ca, bc);
      faces.emplace_back(ab, bc, ca);
    }
    m.faces = std::move(faces);
  }
  for (Vec3& v : m.vertices) v *= radius;
  return m;
}

Mesh make_revolved_profile(const std::vector<Vec2>& profile, int segments) {
  if (profile.size() < 3 || segments < 3)
    throw std::invalid_argument("make_revolved_profile: need >= 3 profile points and >= 3 segments");
  Mesh m;
  // ring[i][j]: vertex of profile point i at angle j (all j equal for a pole).
  std::vector<std::vector<int>> ring(profile.size());
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const double r = profile[i].x(), z = profile[i].y();
    if (r < 0) throw std::invalid_argument("make_revolved_profile: negative radius in profile");
    if (r < 1e-12) {
      ring[i].assign(segments, int(m.vertices.size()));
      m.vertices.emplace_back(0.0, 0.0, z);
      continue;
    }
    for (int j = 0; j < segments; ++j) {
      const double a = 2.0 * kPi * j / segments;
      ring[i].push_back(int(m.vertices.size()));
      m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const std::size_t k = (i + 1) % profile.size();
    const bool pole_a = profile[i].x() < 1e-12, pole_b = profile[k].x() < 1e-12;
    if (pole_a && pole_b) continue;  // an edge along the axis sweeps nothing
    for (int j = 0; j < segments; ++j) {
      const int jn = (j + 1) % segments;
      // Normal = e_theta x profile tangent: outward for a counter-clockwise (r, z) profile.
      if (!pole_a) m.faces.emplace_back(ring[i][j], ring[i][jn], ring[k][j]);
      if (!pole_b) m.faces.emplace_back(ring[i][jn], ring[k][jn], ring[k][j]);
    }
  }
  return m;
}

Mesh make_extruded_polygon(const std::vector<Vec2>& poly, double length) {
  if (poly.size() < 3 || !(length > 0))
    throw std::invalid_argument("make_extruded_polygon: need >= 3 points and a positive length");
  if (polygon_area(poly) <= 0)
    throw std::invalid_argument("make_extruded_polygon: polygon must be counter-clockwise");
  const int n = int(poly.size());
  Mesh m;
  for (const Vec2& p : poly) m.vertices.emplace_back(p.x(), p.y(), 0.0);
  for (const Vec2& p : poly) m.vertices.emplace_back(p.x(), p.y(), length);
  for (const auto& t : triangulate_polygon(poly)) {
    m.faces.emplace_back(t[0], t[2], t[1]);              // bottom, facing -z
    m.faces.emplace_back(t[0] + n, t[1] + n, t[2] + n);  // top, facing +z
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.faces.emplace_back(i, j, j + n);
    m.faces.emplace_back(i, j + n, i + n);
  }
  return m;
}

}  // namespace symgrasp

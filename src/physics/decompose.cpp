// Convex pieces of the objects (no MuJoCo here): the exact decomposition of solids of revolution,
// prisms as themselves, and the convex hull of a scan where it is close enough to the scan.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "physics/physics.hpp"

namespace symgrasp::physics {
namespace {

constexpr int kWallSegments = 24;
constexpr double kMinThickness = 0.0003;  // m: thinner slabs are slivers the physics engine cannot hull

/// r of the edge a-b at height z (a.y() != b.y()).
double r_at(const Vec2& a, const Vec2& b, double z) { return a.x() + (b.x() - a.x()) * (z - a.y()) / (b.y() - a.y()); }

bool convex_polygon(const std::vector<Vec2>& p) {
  int sign = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[(i + 1) % p.size()] - p[i], b = p[(i + 2) % p.size()] - p[(i + 1) % p.size()];
    const double c = a.x() * b.y() - a.y() * b.x();
    if (std::abs(c) < 1e-15) continue;
    const int s = c > 0 ? 1 : -1;
    if (sign && s != sign) return false;
    sign = s;
  }
  return sign != 0;
}

}  // namespace

std::vector<ConvexPiece> revolved_pieces(const std::vector<Vec2>& profile, int segments) {
  if (profile.size() < 3 || segments < 3)
    throw std::invalid_argument("revolved_pieces: need >= 3 profile points and >= 3 segments");
  std::vector<double> heights;
  for (const Vec2& p : profile) {
    if (!(p.x() >= 0.0) || !p.allFinite()) throw std::invalid_argument("revolved_pieces: the profile needs finite r >= 0");
    heights.push_back(p.y());
  }
  std::sort(heights.begin(), heights.end());
  heights.erase(std::unique(heights.begin(), heights.end(), [](double a, double b) { return std::abs(a - b) < 1e-12; }),
                heights.end());
  std::vector<ConvexPiece> pieces;
  auto ring = [&](ConvexPiece& piece, double r, double z) {
    if (r < 1e-9) {
      piece.vertices.emplace_back(0.0, 0.0, z);
      return;
    }
    for (int j = 0; j < segments; ++j) {
      const double a = 2.0 * M_PI * j / segments;
      piece.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  };
  // The solid on the axis is kept as runs of consecutive slabs whose outer radius is concave in z
  // (a convex solid: one piece, the hull of its rings): a spheroid is one piece, not dozens of
  // slivers. `run` holds the (r, z) of the current run's rings.
  std::vector<Vec2> run;
  auto flush = [&]() {
    if (run.size() >= 2) {
      ConvexPiece p;
      for (const Vec2& q : run) ring(p, q.x(), q.y());
      if (p.vertices.size() >= 4) pieces.push_back(std::move(p));
    }
    run.clear();
  };
  for (std::size_t k = 0; k + 1 < heights.size(); ++k) {
    const double za = heights[k], zb = heights[k + 1], zm = 0.5 * (za + zb);
    // Edges crossing the slab's middle, by their r there: consecutive pairs bound the region.
    struct Crossing {
      double r_mid, r_a, r_b;
    };
    std::vector<Crossing> crossings;
    for (std::size_t i = 0; i < profile.size(); ++i) {
      const Vec2& a = profile[i];
      const Vec2& b = profile[(i + 1) % profile.size()];
      if ((a.y() - zm) * (b.y() - zm) >= 0.0) continue;
      crossings.push_back({r_at(a, b, zm), r_at(a, b, za), r_at(a, b, zb)});
    }
    std::sort(crossings.begin(), crossings.end(), [](const Crossing& x, const Crossing& y) { return x.r_mid < y.r_mid; });
    bool on_axis = false;
    for (std::size_t c = 0; c + 1 < crossings.size(); c += 2) {
      const Crossing& in = crossings[c];
      const Crossing& out = crossings[c + 1];
      const double in_a = std::max(0.0, in.r_a), in_b = std::max(0.0, in.r_b);
      if (in_a < 1e-9 && in_b < 1e-9) {  // on the axis: continue the convex run, or start one
        on_axis = true;
        const Vec2 a(out.r_a, za), b(out.r_b, zb);
        const bool continues = run.size() >= 2 && std::abs(run.back().y() - za) < 1e-12 &&
                               std::abs(run.back().x() - a.x()) < 1e-9;
        if (continues) {
          const Vec2 p0 = run[run.size() - 2], p1 = run.back();
          const double slope_before = (p1.x() - p0.x()) / (p1.y() - p0.y()), slope_after = (b.x() - a.x()) / (b.y() - a.y());
          if (slope_after <= slope_before + 1e-9) {
            run.push_back(b);
            continue;
          }
        }
        flush();
        run = {a, b};
        continue;
      }
      if (zb - za < kMinThickness) continue;  // a wall sliver thinner than a wedge can be
      for (int j = 0; j < segments; ++j) {  // off the axis: annular wedges between meridians
        ConvexPiece p;
        for (int side : {j, (j + 1) % segments}) {
          const double a = 2.0 * M_PI * side / segments, ca = std::cos(a), sa = std::sin(a);
          for (const auto& [r, z] : {std::pair<double, double>{in_a, za}, {out.r_a, za}, {in_b, zb}, {out.r_b, zb}})
            p.vertices.emplace_back(r * ca, r * sa, z);
        }
        pieces.push_back(std::move(p));
      }
    }
    if (!on_axis) flush();
  }
  flush();
  // A run thinner than kMinThickness (a lid's rim) would be flat: dropped.
  pieces.erase(std::remove_if(pieces.begin(), pieces.end(),
                              [](const ConvexPiece& p) {
                                double lo = std::numeric_limits<double>::infinity(), hi = -lo;
                                for (const Vec3& v : p.vertices) lo = std::min(lo, v.z()), hi = std::max(hi, v.z());
                                return hi - lo < kMinThickness;
                              }),
               pieces.end());
  return pieces;
}

PhysicsModel physics_model(const io::ObjectSpec& spec, const Mesh& mesh, double volume_tolerance) {
  PhysicsModel m;
  m.mesh_volume = std::abs(signed_volume(mesh));
  if (spec.procedural && spec.procedural->kind == "revolve") {
    // The procedural mesh is the revolved profile shifted to rest on z = 0 (io::build_procedural_mesh).
    double z_min = std::numeric_limits<double>::infinity();
    for (const Vec2& p : spec.procedural->polygon) z_min = std::min(z_min, p.y());
    // Walls in 24 wedges, not the mesh's 96: each wedge meets the table or a pad with a few contacts,
    // and 96 of them overflow any sensible contact buffer. A 24-gon chord loses
    // 1 - sin(2π/24)/(2π/24) = 1.1 % of a ring's area (0.5 mm inside a 56 mm radius).
    m.pieces = revolved_pieces(spec.procedural->polygon, std::min(spec.procedural->segments, kWallSegments));
    for (ConvexPiece& p : m.pieces)
      for (Vec3& v : p.vertices) v.z() -= z_min;
  } else if (spec.procedural && spec.procedural->kind == "extrude") {
    if (!convex_polygon(spec.procedural->polygon)) {
      m.reason = "no physics model: the prism's cross-section is not convex (no exact decomposition yet)";
      return m;
    }
    m.pieces = {ConvexPiece{mesh.vertices}};
  } else {
    m.pieces = {ConvexPiece{mesh.vertices}};
  }
  for (const ConvexPiece& p : m.pieces) m.volume += convex_volume(p);
  if (!spec.procedural && !(std::abs(m.volume - m.mesh_volume) <= volume_tolerance * m.mesh_volume)) {
    m.reason = fmt::format("no physics model: the convex hull holds {:.0f} ml against the mesh's {:.0f} ml "
                           "(more than {:.0f} % apart: a cavity or a concave side the hull would fill)",
                           m.volume * 1e6, m.mesh_volume * 1e6, 100 * volume_tolerance);
    m.pieces.clear();
  }
  return m;
}

}  // namespace symgrasp::physics

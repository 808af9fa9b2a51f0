// Convex pieces of the objects (no MuJoCo here): the exact decomposition of solids of revolution,
// prisms as themselves, and the convex hull of a scan where it is close enough to the scan.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "eval/eval.hpp"
#include "physics/physics.hpp"

namespace symgrasp::physics {
namespace {

constexpr int kWallSegments = 24;
constexpr std::size_t kMaxHullVertices = 200000;  // the YCB scans have 8 000; a 2-million-face file is refused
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

/// The profile's distinct vertex heights, ascending (the slabs' boundaries).
/// \throws std::invalid_argument for a profile too short, with r < 0 or not finite, or segments < 3.
std::vector<double> slab_heights(const std::vector<Vec2>& profile, int segments) {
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
  return heights;
}

/// Appends the ring of radius r at height z: `segments` points on the meridians, or the axis point.
void add_ring(ConvexPiece& piece, double r, double z, int segments) {
  if (r < 1e-9) {
    piece.vertices.emplace_back(0.0, 0.0, z);
    return;
  }
  for (int j = 0; j < segments; ++j) {
    const double a = 2.0 * kPi * j / segments;
    piece.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
}

/// A profile edge crossing a slab's middle: its r there and at the slab's bottom and top.
struct Crossing {
  double r_mid, r_a, r_b;
};

/// The edges crossing the middle of slab [za, zb], by their r there: consecutive pairs bound the
/// region (inner, outer).
std::vector<Crossing> slab_crossings(const std::vector<Vec2>& profile, double za, double zb) {
  const double zm = 0.5 * (za + zb);
  std::vector<Crossing> crossings;
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const Vec2& a = profile[i];
    const Vec2& b = profile[(i + 1) % profile.size()];
    if ((a.y() - zm) * (b.y() - zm) >= 0.0) continue;
    crossings.push_back({r_at(a, b, zm), r_at(a, b, za), r_at(a, b, zb)});
  }
  std::sort(crossings.begin(), crossings.end(), [](const Crossing& x, const Crossing& y) { return x.r_mid < y.r_mid; });
  return crossings;
}

/// The solid on the axis as runs of consecutive slabs whose outer radius is concave in z (a
/// convex solid: one piece, the hull of its rings): a spheroid is one piece, not dozens of
/// slivers. `run` holds the (r, z) of the current run's rings.
struct AxisRuns {
  int segments;
  std::vector<ConvexPiece>& pieces;
  std::vector<Vec2> run;

  /// Ends the current run as a piece (when it has two rings and 4 vertices).
  void flush() {
    if (run.size() >= 2) {
      ConvexPiece p;
      for (const Vec2& q : run) add_ring(p, q.x(), q.y(), segments);
      if (p.vertices.size() >= 4) pieces.push_back(std::move(p));
    }
    run.clear();
  }
  /// Adds the on-axis slab from (r_a, za) to (r_b, zb): it continues the run where the outer
  /// radius stays concave, else it starts a new one.
  void add(const Vec2& a, const Vec2& b) {
    const bool continues = run.size() >= 2 && std::abs(run.back().y() - a.y()) < 1e-12 &&
                           std::abs(run.back().x() - a.x()) < 1e-9;
    if (continues) {
      const Vec2 p0 = run[run.size() - 2], p1 = run.back();
      const double slope_before = (p1.x() - p0.x()) / (p1.y() - p0.y()), slope_after = (b.x() - a.x()) / (b.y() - a.y());
      if (slope_after <= slope_before + 1e-9) {
        run.push_back(b);
        return;
      }
    }
    flush();
    run = {a, b};
  }
};

/// The `segments` annular wedges of an off-axis interval [in, out] of slab [za, zb], each the hull
/// of its 8 corners.
void add_wedges(double in_a, double in_b, const Crossing& out, double za, double zb, int segments,
                std::vector<ConvexPiece>& pieces) {
  for (int j = 0; j < segments; ++j) {
    ConvexPiece p;
    for (int side : {j, (j + 1) % segments}) {
      const double a = 2.0 * kPi * side / segments, ca = std::cos(a), sa = std::sin(a);
      for (const auto& [r, z] : {std::pair<double, double>{in_a, za}, {out.r_a, za}, {in_b, zb}, {out.r_b, zb}})
        p.vertices.emplace_back(r * ca, r * sa, z);
    }
    pieces.push_back(std::move(p));
  }
}

/// Whether a piece is thinner than kMinThickness in z (a lid's rim: it would be flat).
bool flat_piece(const ConvexPiece& p) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& v : p.vertices) lo = std::min(lo, v.z()), hi = std::max(hi, v.z());
  return hi - lo < kMinThickness;
}

}  // namespace

std::vector<ConvexPiece> revolved_pieces(const std::vector<Vec2>& profile, int segments) {
  const std::vector<double> heights = slab_heights(profile, segments);
  std::vector<ConvexPiece> pieces;
  AxisRuns axis{segments, pieces, {}};
  for (std::size_t k = 0; k + 1 < heights.size(); ++k) {
    const double za = heights[k], zb = heights[k + 1];
    const std::vector<Crossing> crossings = slab_crossings(profile, za, zb);
    bool on_axis = false;
    for (std::size_t c = 0; c + 1 < crossings.size(); c += 2) {
      const Crossing& in = crossings[c];
      const Crossing& out = crossings[c + 1];
      const double in_a = std::max(0.0, in.r_a), in_b = std::max(0.0, in.r_b);
      if (in_a < 1e-9 && in_b < 1e-9) {  // on the axis: continue the convex run, or start one
        on_axis = true;
        axis.add(Vec2(out.r_a, za), Vec2(out.r_b, zb));
        continue;
      }
      if (zb - za < kMinThickness) continue;  // a wall sliver thinner than a wedge can be
      add_wedges(in_a, in_b, out, za, zb, segments, pieces);  // off the axis: between meridians
    }
    if (!on_axis) axis.flush();
  }
  axis.flush();
  pieces.erase(std::remove_if(pieces.begin(), pieces.end(), flat_piece), pieces.end());
  return pieces;
}


namespace {

struct Halfspaces {
  std::vector<Vec3> normal;
  std::vector<double> offset;  // inside: normal · x <= offset
  Box3 box;
  bool contains(const Vec3& p, double margin = 0.0) const {
    if ((p.array() < box.min.array() - margin).any() || (p.array() > box.max.array() + margin).any()) return false;
    for (std::size_t i = 0; i < normal.size(); ++i)
      if (normal[i].dot(p) > offset[i] + margin) return false;
    return true;
  }
};

/// Heights (profile frame) of the middles of the slabs where a solid of revolution's region does
/// not reach the axis although the profile spans them: its cavities and holes.
std::vector<double> axis_gaps(const std::vector<Vec2>& profile) {
  std::vector<double> heights;
  for (const Vec2& p : profile) heights.push_back(p.y());
  std::sort(heights.begin(), heights.end());
  heights.erase(std::unique(heights.begin(), heights.end()), heights.end());
  std::vector<double> gaps;
  for (std::size_t k = 0; k + 1 < heights.size(); ++k) {
    const double zm = 0.5 * (heights[k] + heights[k + 1]);
    double r_min = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < profile.size(); ++i) {
      const Vec2& a = profile[i];
      const Vec2& b = profile[(i + 1) % profile.size()];
      if ((a.y() - zm) * (b.y() - zm) < 0.0) r_min = std::min(r_min, r_at(a, b, zm));
    }
    if (std::isfinite(r_min) && r_min > 1e-6) gaps.push_back(zm);
  }
  return gaps;
}

/// Volume of a convex hull from its outward faces (divergence theorem).
double hull_volume(const std::vector<std::array<Vec3, 3>>& faces) {
  double v = 0.0;
  for (const auto& f : faces) v += f[0].dot(f[1].cross(f[2]));
  return v / 6.0;
}

ModelQuality quality_of(const std::vector<ConvexPiece>& pieces, const std::vector<std::vector<std::array<Vec3, 3>>>& faces,
                        const Mesh& mesh, const io::ObjectSpec& spec, RandomStream& rng, std::size_t samples) {
  ModelQuality q;
  q.mesh_volume = std::abs(signed_volume(mesh));
  std::vector<Halfspaces> hulls(pieces.size());
  Box3 all;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    for (const auto& f : faces[k]) {
      const Vec3 n = (f[1] - f[0]).cross(f[2] - f[0]);
      if (!(n.norm() > 1e-18)) continue;
      hulls[k].normal.push_back(n.normalized());
      hulls[k].offset.push_back(n.normalized().dot(f[0]));
    }
    for (const Vec3& v : pieces[k].vertices) hulls[k].box.extend(v), all.extend(v);
  }
  // 1. The union's volume.
  std::size_t inside = 0;
  const Vec3 lo = all.min, size = all.extents();
  for (std::size_t i = 0; i < samples; ++i) {
    const Vec3 p = lo + Vec3(rng.uniform() * size.x(), rng.uniform() * size.y(), rng.uniform() * size.z());
    for (const Halfspaces& h : hulls)
      if (h.contains(p)) {
        ++inside;
        break;
      }
  }
  q.union_volume = double(inside) / double(samples) * size.prod();
  q.volume_error = q.mesh_volume > 0 ? q.union_volume / q.mesh_volume - 1.0 : std::nan("");
  // 2. The outer boundary's distance to the mesh: area-weighted samples of every hull face, kept
  // where no other piece holds them (a face shared with a neighbouring piece lies on that piece:
  // within 1 µm of it counts as held).
  std::vector<std::pair<std::size_t, const std::array<Vec3, 3>*>> tris;
  std::vector<double> cumulative;
  double total = 0.0;
  for (std::size_t k = 0; k < faces.size(); ++k)
    for (const auto& f : faces[k]) {
      total += 0.5 * (f[1] - f[0]).cross(f[2] - f[0]).norm();
      tris.emplace_back(k, &f);
      cumulative.push_back(total);
    }
  std::vector<Vec3> boundary;
  for (int i = 0; i < 20000 && total > 0.0; ++i) {
    const double pick = rng.uniform() * total;
    const std::size_t t = std::size_t(std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    const auto& f = *tris[std::min(t, tris.size() - 1)].second;
    const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
    const Vec3 p = (1 - r1) * f[0] + r1 * (1 - r2) * f[1] + r1 * r2 * f[2];
    bool covered = false;
    for (std::size_t k = 0; k < hulls.size() && !covered; ++k)
      covered = k != tris[std::min(t, tris.size() - 1)].first && hulls[k].contains(p, 1e-6);
    if (!covered) boundary.push_back(p);
  }
  if (!boundary.empty()) {
    const eval::MeshDistance md(mesh);
    std::vector<double> d = md.distances(boundary);
    std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(0.95 * double(d.size() - 1)), d.end());
    q.boundary_p95 = d[std::size_t(0.95 * double(d.size() - 1))];
  }
  // 3. Probes in the cavities and holes of a procedural solid of revolution.
  if (spec.procedural && spec.procedural->kind == "revolve") {
    double z_min = std::numeric_limits<double>::infinity();
    for (const Vec2& p : spec.procedural->polygon) z_min = std::min(z_min, p.y());
    for (double z : axis_gaps(spec.procedural->polygon)) q.probes.emplace_back(0.0, 0.0, z - z_min);
  }
  for (const Vec3& p : q.probes)
    for (const Halfspaces& h : hulls) q.probes_outside = q.probes_outside && !h.contains(p);
  q.passes = std::abs(q.volume_error) <= 0.03 && q.boundary_p95 <= 0.002 && q.probes_outside;
  return q;
}

}  // namespace

double convex_volume(const ConvexPiece& piece) { return hull_volume(hull_faces({piece}).front()); }

ModelQuality model_quality(const std::vector<ConvexPiece>& pieces, const Mesh& mesh, const io::ObjectSpec& spec,
                           RandomStream& rng, std::size_t samples) {
  return quality_of(pieces, hull_faces(pieces), mesh, spec, rng, samples);
}

PhysicsModel physics_model(const io::ObjectSpec& spec, const Mesh& mesh) {
  PhysicsModel m;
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
    // A scan's hull from every vertex; a mesh far larger than any scan is refused outright (its
    // hull and the quality test would take minutes; input from others must not).
    if (mesh.vertices.size() > kMaxHullVertices) {
      m.reason = fmt::format("no physics model: the mesh has {} vertices (more than {} for a convex hull)",
                             mesh.vertices.size(), kMaxHullVertices);
      return m;
    }
    m.pieces = {ConvexPiece{mesh.vertices}};
  }
  // One compile gives every hull: their volume and the quality test's half-spaces.
  const auto faces = hull_faces(m.pieces);
  for (const auto& f : faces) m.volume += hull_volume(f);
  RandomStream rng(StreamKey{1, "physics", spec.full_name(), "-", 0, "quality"});
  m.quality = quality_of(m.pieces, faces, mesh, spec, rng, 50000);
  if (!m.quality.passes) {
    m.reason = fmt::format("no physics model: its {} convex piece{} hold {:.0f} ml against the mesh's {:.0f} ml "
                           "({:+.1f} %, at most 3 %), their outer boundary lies {:.1f} mm from it at the 95th "
                           "percentile (at most 2 mm){}",
                           m.pieces.size(), m.pieces.size() == 1 ? "" : "s", m.quality.union_volume * 1e6,
                           m.quality.mesh_volume * 1e6, 100 * m.quality.volume_error, m.quality.boundary_p95 * 1e3,
                           m.quality.probes_outside ? "" : ", and they close a cavity");
    m.pieces.clear();
  }
  return m;
}

}  // namespace symgrasp::physics

// Superquadric geometry without Ceres: inside-outside function, normals, volume, near-uniform
// sampling and meshing. Both the sampler and the mesher project a grid on the faces of the
// bounding box [−a, a] × [−b, b] × [−c, c] radially onto the surface: F is homogeneous,
// F(s·q) = s^(2/ε1)·F(q), so q / F(q)^(ε1/2) lies exactly on F = 1. For box-like shapes this map
// is nearly the identity (flat faces stay flat and evenly covered); for an ellipsoid it is the
// "cube-sphere" map, whose area distortion (at most ≈ 5×) the sampler removes by area weighting.
#include "completion/superquadric/superquadric.hpp"

#include "completion/superquadric/superquadric_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace symgrasp::completion {
namespace {

void check_shape(const Superquadric& sq, const char* where) {
  const bool ok = sq.size.allFinite() && (sq.size.array() > 0.0).all() && std::isfinite(sq.e1) &&
                  std::isfinite(sq.e2) && sq.e1 > 0.0 && sq.e2 > 0.0 &&
                  sq.world_T_sq.matrix().allFinite();
  if (!ok) {
    throw std::invalid_argument(std::string(where) +
                                ": superquadric needs finite sizes > 0 and exponents e1, e2 > 0");
  }
}

/// log(x) of |t| floored at 1e-300 so that a coordinate of exactly 0 stays finite in doubles.
double log_abs(double t) { return std::log(std::max(std::abs(t), 1e-300)); }

/// log(exp(p) + exp(q)) without overflow; -inf when both are -inf.
double log_sum_exp(double p, double q) {
  const double m = std::max(p, q);
  if (m == -std::numeric_limits<double>::infinity()) return m;
  return m + std::log(std::exp(p - m) + std::exp(q - m));
}

/// Outward box face `face` (0..5: +x, −x, +y, −y, +z, −z): normal axis k, sign s, and the two
/// in-face axes (ku, kv) ordered so that e_ku × e_kv = s·e_k (counter-clockwise seen from outside).
struct BoxFace {
  int k, ku, kv;
  double s;
};
BoxFace box_face(int face) {
  const int k = face / 2;
  const double s = (face % 2 == 0) ? 1.0 : -1.0;
  const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
  if (s > 0) return {k, k1, k2, s};
  return {k, k2, k1, s};
}

/// Point of the box face at (u, v) in [−1, 1]², in the SQ frame.
Vec3 box_point(const BoxFace& f, const Vec3& size, double u, double v) {
  Vec3 q;
  q[f.k] = f.s * size[f.k];
  q[f.ku] = u * size[f.ku];
  q[f.kv] = v * size[f.kv];
  return q;
}

/// Hilbert curve of an n × n grid (n a power of 2): index d -> cell (x, y). Consecutive indices are
/// neighbouring cells, and every aligned 2^k × 2^k block is one contiguous run of indices.
void hilbert_d2xy(int n, std::int64_t d, int& x, int& y) {
  x = y = 0;
  std::int64_t t = d;
  for (int s = 1; s < n; s *= 2) {
    const int rx = static_cast<int>(1 & (t / 2));
    const int ry = static_cast<int>(1 & (t ^ rx));
    if (ry == 0) {
      if (rx == 1) {
        x = s - 1 - x;
        y = s - 1 - y;
      }
      std::swap(x, y);
    }
    x += s * rx;
    y += s * ry;
    t /= 4;
  }
}

double triangle_area(const Vec3& p, const Vec3& q, const Vec3& r) {
  return 0.5 * (q - p).cross(r - p).norm();
}

/// Lattice of one box face at grid size m, projected onto the surface ((m+1)² points, row j by row).
void projected_lattice(const Superquadric& sq, const BoxFace& f, int m, std::vector<Vec3>& out) {
  out.resize(std::size_t(m + 1) * (m + 1));
  for (int j = 0; j <= m; ++j) {
    for (int i = 0; i <= m; ++i) {
      const Vec3 q = box_point(f, sq.size, -1.0 + 2.0 * i / m, -1.0 + 2.0 * j / m);
      out[std::size_t(j) * (m + 1) + i] = detail::project_to_surface_local(q, sq.size, sq.e1, sq.e2);
    }
  }
}

/// Area of lattice cell (i, j) of a projected lattice of grid size m: its two triangles.
double cell_area(const std::vector<Vec3>& lat, int m, int i, int j) {
  const std::size_t w = std::size_t(m) + 1;
  const Vec3& p00 = lat[std::size_t(j) * w + i];
  const Vec3& p10 = lat[std::size_t(j) * w + i + 1];
  const Vec3& p01 = lat[std::size_t(j + 1) * w + i];
  const Vec3& p11 = lat[std::size_t(j + 1) * w + i + 1];
  return triangle_area(p00, p10, p11) + triangle_area(p00, p11, p01);
}

/// The sampler's grid size: from 16, doubled (up to 1024) until every cell of the six projected
/// faces holds at most half a sample's share of the area; `total` is the area at that size (m²).
int sampling_grid(const Superquadric& sq, std::size_t n, double& total) {
  std::vector<Vec3> lattice;
  int m = 16;
  for (;; m *= 2) {
    total = 0.0;
    double largest = 0.0;
    for (int face = 0; face < 6; ++face) {
      projected_lattice(sq, box_face(face), m, lattice);
      for (int j = 0; j < m; ++j) {
        for (int i = 0; i < m; ++i) {
          const double a = cell_area(lattice, m, i, j);
          total += a;
          largest = std::max(largest, a);
        }
      }
    }
    if (largest <= 0.5 * total / static_cast<double>(n) || m >= 1024) break;
  }
  return m;
}

/// Appends the surface point over SQ-frame box point q and its outward normal, world frame
/// (R = the pose's rotation).
void add_sample(const Superquadric& sq, const Eigen::Matrix3d& R, const Vec3& q, Cloud& cloud) {
  const Vec3 x = detail::project_to_surface_local(q, sq.size, sq.e1, sq.e2);
  cloud.points.push_back(sq.world_T_sq * x);
  cloud.normals.push_back((R * detail::gradient_direction_local(x, sq.size, sq.e1, sq.e2)).normalized());
}

/// Systematic resampling along the Hilbert order of each face's cells at grid size m: sample k
/// sits in the cell whose cumulative area interval contains (k + ½)·total/n.
Cloud hilbert_resample(const Superquadric& sq, std::size_t n, int m, double total) {
  Cloud cloud;
  cloud.points.reserve(n);
  cloud.normals.reserve(n);
  std::vector<Vec3> lattice;
  const double step = total / static_cast<double>(n);
  const Eigen::Matrix3d R = sq.world_T_sq.linear();
  double cumulative = 0.0;
  std::size_t k = 0;
  for (int face = 0; face < 6 && k < n; ++face) {
    const BoxFace f = box_face(face);
    projected_lattice(sq, f, m, lattice);
    const std::int64_t cells = std::int64_t(m) * m;
    for (std::int64_t d = 0; d < cells && k < n; ++d) {
      int i = 0, j = 0;
      hilbert_d2xy(m, d, i, j);
      cumulative += cell_area(lattice, m, i, j);
      while (k < n && (static_cast<double>(k) + 0.5) * step < cumulative) {
        add_sample(sq, R, box_point(f, sq.size, -1.0 + (2.0 * i + 1.0) / m, -1.0 + (2.0 * j + 1.0) / m), cloud);
        ++k;
      }
    }
  }
  // Rounding of the running sum can leave the last sample(s) unplaced: put them in the last cell.
  for (; k < n; ++k) add_sample(sq, R, box_point(box_face(5), sq.size, 1.0 - 1.0 / m, 1.0 - 1.0 / m), cloud);
  return cloud;
}

}  // namespace

namespace detail {

double log_inside_outside_local(const Vec3& x, const Vec3& size, double e1, double e2) {
  // log 0 = -inf is fine here: log_sum_exp handles it, and F = 0 exactly at the centre.
  const double lx = std::log(std::abs(x.x() / size.x())), ly = std::log(std::abs(x.y() / size.y())),
               lz = std::log(std::abs(x.z() / size.z()));
  const double lxy = log_sum_exp((2.0 / e2) * lx, (2.0 / e2) * ly);
  return log_sum_exp((e2 / e1) * lxy, (2.0 / e1) * lz);
}

Vec3 gradient_direction_local(const Vec3& x, const Vec3& size, double e1, double e2) {
  // ∂F/∂x = (2/ε1)·A^(ε2/ε1 − 1)·|x/a|^(2/ε2 − 1)·sgn(x)/a with A = |x/a|^(2/ε2) + |y/b|^(2/ε2),
  // ∂F/∂z = (2/ε1)·|z/c|^(2/ε1 − 1)·sgn(z)/c; logs first, common factor 2/ε1 dropped.
  const double lx = log_abs(x.x() / size.x()), ly = log_abs(x.y() / size.y()),
               lz = log_abs(x.z() / size.z());
  const double log_a = log_sum_exp((2.0 / e2) * lx, (2.0 / e2) * ly);
  const double gx = (e2 / e1 - 1.0) * log_a + (2.0 / e2 - 1.0) * lx - std::log(size.x());
  const double gy = (e2 / e1 - 1.0) * log_a + (2.0 / e2 - 1.0) * ly - std::log(size.y());
  const double gz = (2.0 / e1 - 1.0) * lz - std::log(size.z());
  const double m = std::max({gx, gy, gz});
  Vec3 g(std::exp(gx - m), std::exp(gy - m), std::exp(gz - m));
  for (int i = 0; i < 3; ++i) {
    if (x[i] < 0.0) g[i] = -g[i];
    if (x[i] == 0.0) g[i] = 0.0;
  }
  const double norm = g.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return Vec3::UnitZ();
  return g / norm;
}

Vec3 project_to_surface_local(const Vec3& q, const Vec3& size, double e1, double e2) {
  // F(s·q) = s^(2/ε1)·F(q): s = F(q)^(−ε1/2) puts s·q on F = 1.
  const double log_f = log_inside_outside_local(q, size, e1, e2);
  return q * std::exp(-0.5 * e1 * log_f);
}

std::vector<Vec3> voxel_downsample(const std::vector<Vec3>& points, double voxel) {
  if (!(voxel > 0.0)) return points;
  struct Cell {
    Vec3 sum = Vec3::Zero();
    std::size_t count = 0;
  };
  std::vector<Cell> cells;
  std::unordered_map<std::uint64_t, std::size_t> index_of;
  index_of.reserve(points.size());
  for (const Vec3& p : points) {
    // 21 bits per axis of the floored voxel coordinate (±1e6 voxels: 30 km at 3 cm) in one key.
    std::uint64_t key = 0;
    for (int i = 0; i < 3; ++i) {
      const auto c = static_cast<std::int64_t>(std::floor(p[i] / voxel));
      key = (key << 21) | (static_cast<std::uint64_t>(c + (std::int64_t(1) << 20)) & 0x1FFFFF);
    }
    const auto [it, inserted] = index_of.emplace(key, cells.size());
    if (inserted) cells.emplace_back();
    Cell& cell = cells[it->second];
    cell.sum += p;
    ++cell.count;
  }
  std::vector<Vec3> out;
  out.reserve(cells.size());
  for (const Cell& c : cells) out.push_back(c.sum / static_cast<double>(c.count));
  return out;
}

}  // namespace detail

double inside_outside(const Superquadric& sq, const Vec3& p_world) {
  const Vec3 x = sq.world_T_sq.inverse(Eigen::Isometry) * p_world;
  return std::exp(detail::log_inside_outside_local(x, sq.size, sq.e1, sq.e2));
}

double superquadric_volume(const Superquadric& sq) {
  const auto beta = [](double x, double y) {
    return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y));
  };
  const double e1 = sq.e1, e2 = sq.e2;
  return 2.0 * sq.size.prod() * e1 * e2 * beta(0.5 * e1 + 1.0, e1) * beta(0.5 * e2, 0.5 * e2);
}

Vec3 superquadric_normal(const Superquadric& sq, const Vec3& p_world) {
  const Vec3 x = sq.world_T_sq.inverse(Eigen::Isometry) * p_world;
  return (sq.world_T_sq.linear() * detail::gradient_direction_local(x, sq.size, sq.e1, sq.e2))
      .normalized();
}

Cloud sample_superquadric(const Superquadric& sq, std::size_t n) {
  check_shape(sq, "sample_superquadric");
  if (n == 0) throw std::invalid_argument("sample_superquadric: n must be > 0");
  double total = 0.0;
  const int m = sampling_grid(sq, n, total);
  return hilbert_resample(sq, n, m, total);
}

Mesh mesh_superquadric(const Superquadric& sq, int resolution) {
  check_shape(sq, "mesh_superquadric");
  if (resolution < 1) throw std::invalid_argument("mesh_superquadric: resolution must be >= 1");
  const int r = resolution;
  const std::int64_t w = r + 1;

  Mesh mesh;
  // Vertices keyed by their integer lattice coordinates on the box surface, so box faces share
  // their border vertices; indices in order of first use (deterministic).
  std::unordered_map<std::int64_t, int> index_of;
  const auto vertex = [&](const BoxFace& f, int i, int j) {
    std::int64_t lat[3];
    lat[f.k] = f.s > 0 ? r : 0;
    lat[f.ku] = i;
    lat[f.kv] = j;
    const std::int64_t key = (lat[0] * w + lat[1]) * w + lat[2];
    const auto it = index_of.find(key);
    if (it != index_of.end()) return it->second;
    const Vec3 q = box_point(f, sq.size, -1.0 + 2.0 * i / r, -1.0 + 2.0 * j / r);
    mesh.vertices.push_back(sq.world_T_sq * detail::project_to_surface_local(q, sq.size, sq.e1, sq.e2));
    const int id = static_cast<int>(mesh.vertices.size()) - 1;
    index_of.emplace(key, id);
    return id;
  };
  // box_face orders (ku, kv) so that e_ku × e_kv points outward on every face: (i, j) -> (i + 1, j)
  // -> (i + 1, j + 1) is counter-clockwise seen from outside.
  for (int face = 0; face < 6; ++face) {
    const BoxFace f = box_face(face);
    const auto lattice_index = [&](int i, int j) { return vertex(f, i, j); };
    for (int j = 0; j < r; ++j) {
      for (int i = 0; i < r; ++i) {
        const int v00 = lattice_index(i, j), v10 = lattice_index(i + 1, j);
        const int v01 = lattice_index(i, j + 1), v11 = lattice_index(i + 1, j + 1);
        const double d1 = (mesh.vertices[v11] - mesh.vertices[v00]).squaredNorm();
        const double d2 = (mesh.vertices[v10] - mesh.vertices[v01]).squaredNorm();
        if (d1 <= d2) {
          mesh.faces.emplace_back(v00, v10, v11);
          mesh.faces.emplace_back(v00, v11, v01);
        } else {
          mesh.faces.emplace_back(v00, v10, v01);
          mesh.faces.emplace_back(v10, v11, v01);
        }
      }
    }
  }
  return mesh;
}

}  // namespace symgrasp::completion

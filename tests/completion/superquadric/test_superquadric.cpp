// Tests of completion/superquadric: the shape functions, the sampler and mesher, and the fit
// (paper §III-A, eq. 1–2). Every expectation states why it must hold.
#include "completion/superquadric/superquadric.hpp"
#include "completion/superquadric/superquadric_internal.hpp"

#include "eval/eval.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace symgrasp::completion {
namespace {

constexpr double kDeg = kPi / 180.0;

RandomStream stream(const std::string& stage) {
  return RandomStream(StreamKey{3, "test_superquadric", "", "", 0, stage});
}

Pose make_pose(double rx, double ry, double rz, const Vec3& t) {
  Pose T = Pose::Identity();
  T.linear() = (Eigen::AngleAxisd(rz, Vec3::UnitZ()) * Eigen::AngleAxisd(ry, Vec3::UnitY()) *
                Eigen::AngleAxisd(rx, Vec3::UnitX()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

Superquadric make_sq(const Vec3& size, double e1, double e2, const Pose& pose) {
  Superquadric sq;
  sq.size = size;
  sq.e1 = e1;
  sq.e2 = e2;
  sq.world_T_sq = pose;
  return sq;
}

// A rotated, off-origin pose shared by the exact-recovery tests.
Pose general_pose() { return make_pose(0.4, -0.7, 1.1, Vec3(0.30, -0.10, 0.12)); }

SuperquadricOptions options_for(const std::vector<Vec3>& observed) {
  SuperquadricOptions o;
  o.size_max = 1.5 * bounding_box(observed).extents().maxCoeff();
  return o;
}

/// Half-extent of a superquadric along unit direction n (its support function; the shape is
/// centrally symmetric), read off a fine mesh: vertices lie on the surface, so this approaches the
/// support from below with the mesh's O(h²) chord error (≈ µm at resolution 128).
double half_extent_along(const Superquadric& sq, const Vec3& n) {
  const Mesh m = mesh_superquadric(sq, 128);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& v : m.vertices) {
    lo = std::min(lo, n.dot(v));
    hi = std::max(hi, n.dot(v));
  }
  return 0.5 * (hi - lo);
}

double lowest_z(const Superquadric& sq) {
  const Mesh m = mesh_superquadric(sq, 128);
  double z = std::numeric_limits<double>::infinity();
  for (const Vec3& v : m.vertices) z = std::min(z, v.z());
  return z;
}

/// Distance from every point to its nearest other point (hash grid of cell `cell`, which must
/// exceed every nearest-neighbour distance).
std::vector<double> nearest_neighbour_distances(const std::vector<Vec3>& p, double cell) {
  const auto key = [](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791);
  };
  const auto cell_of = [&](const Vec3& x, int axis) {
    return static_cast<std::int64_t>(std::floor(x[axis] / cell));
  };
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < p.size(); ++i) {
    grid[key(cell_of(p[i], 0), cell_of(p[i], 1), cell_of(p[i], 2))].push_back(i);
  }
  std::vector<double> d(p.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::int64_t a = cell_of(p[i], 0), b = cell_of(p[i], 1), c = cell_of(p[i], 2);
    for (int da = -1; da <= 1; ++da) {
      for (int db = -1; db <= 1; ++db) {
        for (int dc = -1; dc <= 1; ++dc) {
          const auto it = grid.find(key(a + da, b + db, c + dc));
          if (it == grid.end()) continue;
          for (std::size_t j : it->second) {
            if (j != i) d[i] = std::min(d[i], (p[i] - p[j]).norm());
          }
        }
      }
    }
  }
  return d;
}

/// Mean nearest-neighbour spacing of samples at box-face centres and on the rounded edges of a
/// box-like superquadric: face centre = normal within 0.26° of a face normal and the point in the
/// central half of that face; edge = every normal component below 0.9 (the normal has turned
/// by more than 25° from every face normal).
struct Spacing {
  double face = 0.0, edge = 0.0;
  std::size_t n_face = 0, n_edge = 0;
};
Spacing face_and_edge_spacing(const Superquadric& sq, const Cloud& c, double cell) {
  const std::vector<double> d = nearest_neighbour_distances(c.points, cell);
  const Pose sq_T_world = sq.world_T_sq.inverse(Eigen::Isometry);
  Spacing s;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vec3 n = sq.world_T_sq.linear().transpose() * c.normals[i];
    const Vec3 x = sq_T_world * c.points[i];
    int k = 0;
    const double m = n.cwiseAbs().maxCoeff(&k);
    bool central = true;
    for (int j = 0; j < 3; ++j) {
      if (j != k && std::abs(x[j]) > 0.5 * sq.size[j]) central = false;
    }
    if (m > 0.99999 && central) {
      s.face += d[i];
      ++s.n_face;
    }
    if (m < 0.9) {
      s.edge += d[i];
      ++s.n_edge;
    }
  }
  s.face /= static_cast<double>(std::max<std::size_t>(s.n_face, 1));
  s.edge /= static_cast<double>(std::max<std::size_t>(s.n_edge, 1));
  return s;
}

double signed_power(double base, double e) {
  return (base < 0 ? -1.0 : 1.0) * std::pow(std::abs(base), e);
}

/// The naive sampler the module avoids: a uniform grid in (η, ω) of Barr's parametrisation.
Cloud naive_eta_omega_grid(const Superquadric& sq, int rows, int cols) {
  Cloud c;
  for (int i = 0; i < rows; ++i) {
    const double eta = -kPi / 2 + kPi * (i + 0.5) / rows;
    for (int j = 0; j < cols; ++j) {
      const double omega = -kPi + 2 * kPi * (j + 0.5) / cols;
      const Vec3 x(sq.size.x() * signed_power(std::cos(eta), sq.e1) * signed_power(std::cos(omega), sq.e2),
                   sq.size.y() * signed_power(std::cos(eta), sq.e1) * signed_power(std::sin(omega), sq.e2),
                   sq.size.z() * signed_power(std::sin(eta), sq.e1));
      c.points.push_back(sq.world_T_sq * x);
      c.normals.push_back(superquadric_normal(sq, c.points.back()));
    }
  }
  return c;
}

// ---------------------------------------------------------------------------------------------
// Shape functions.

TEST(InsideOutside, IsOneOnTheSurfaceBelowOneInsideAboveOneOutside) {
  for (const auto& [e1, e2] : {std::pair{0.1, 0.1}, {0.2, 1.0}, {1.0, 1.0}, {1.9, 0.5}}) {
    SCOPED_TRACE("e1 = " + std::to_string(e1) + ", e2 = " + std::to_string(e2));
    const Superquadric sq = make_sq({0.05, 0.03, 0.08}, e1, e2, general_pose());
    const Vec3 centre = sq.world_T_sq.translation();
    EXPECT_LT(inside_outside(sq, centre), 1.0);
    EXPECT_EQ(inside_outside(sq, centre), 0.0);  // every term is 0 there
    // The tips of the half-axes are on the surface whatever the exponents.
    for (int k = 0; k < 3; ++k) {
      const Vec3 tip = sq.world_T_sq * Vec3(Vec3::Unit(k) * sq.size[k]);
      EXPECT_NEAR(inside_outside(sq, tip), 1.0, 1e-12);
    }
    const Cloud c = sample_superquadric(sq, 2000);
    ASSERT_EQ(c.size(), 2000u);
    ASSERT_TRUE(c.has_normals());
    for (std::size_t i = 0; i < c.size(); ++i) {
      ASSERT_NEAR(inside_outside(sq, c.points[i]), 1.0, 1e-6) << i;
      // F is homogeneous of degree 2/ε1 along rays from the centre: F(s·x) = s^(2/ε1).
      const Vec3 half = centre + 0.5 * (c.points[i] - centre);
      const Vec3 out = centre + 1.5 * (c.points[i] - centre);
      ASSERT_NEAR(inside_outside(sq, half), std::pow(0.5, 2.0 / e1), 1e-9);
      ASSERT_GT(inside_outside(sq, out), 1.0);
      // Normals are unit and outward (the shape is star-shaped about its centre).
      ASSERT_NEAR(c.normals[i].norm(), 1.0, 1e-12);
      ASSERT_GT(c.normals[i].dot(c.points[i] - centre), 0.0);
    }
  }
}

TEST(InsideOutside, StaysFiniteForSharpExponentsAndFarPoints) {
  // 2/ε = 20: a point 10 half-axes away gives F = 10^20 in the plain formula's intermediate
  // terms; the log domain keeps it exact.
  const Superquadric sq = make_sq({0.05, 0.03, 0.08}, 0.1, 0.1, Pose::Identity());
  EXPECT_NEAR(std::log10(inside_outside(sq, Vec3(0.5, 0.0, 0.0))), 20.0, 1e-9);
  EXPECT_NEAR(inside_outside(sq, Vec3(0.025, 0.0, 0.0)), std::pow(0.5, 20.0), 1e-15);
}

TEST(Volume, MatchesClosedFormsAndLimits) {
  const Pose T = general_pose();
  // Ellipsoid: 4/3·π·abc exactly.
  EXPECT_NEAR(superquadric_volume(make_sq({0.04, 0.03, 0.06}, 1.0, 1.0, T)),
              4.0 / 3.0 * kPi * 0.04 * 0.03 * 0.06, 1e-15);
  // ε2 = 1, ε1 → 0: an elliptic cylinder 2c·πab; ε → 0: the box 8abc; ε = 2: the octahedron
  // 4/3·abc. Sharp exponents approach the limit from below.
  const double abc = 0.05 * 0.03 * 0.08;
  const double cyl = superquadric_volume(make_sq({0.05, 0.03, 0.08}, 0.02, 1.0, T));
  EXPECT_LT(cyl, 2.0 * kPi * abc);
  EXPECT_GT(cyl, 0.98 * 2.0 * kPi * abc);
  const double box = superquadric_volume(make_sq({0.05, 0.03, 0.08}, 0.02, 0.02, T));
  EXPECT_LT(box, 8.0 * abc);
  EXPECT_GT(box, 0.98 * 8.0 * abc);
  EXPECT_NEAR(superquadric_volume(make_sq({0.05, 0.03, 0.08}, 2.0, 2.0, T)), 4.0 / 3.0 * abc,
              1e-15);
}

// ---------------------------------------------------------------------------------------------
// Sampling and meshing.

TEST(SampleSuperquadric, IsNearUniformOnABoxLikeShape) {
  // ε = 0.1: a naive (η, ω) grid puts nearly every sample on the edges and corners. Near-uniform
  // sampling has the same density everywhere, so the mean nearest-neighbour spacing is the same
  // at the face centres and on the (highly curved) rounded edges.
  const Superquadric sq = make_sq({0.05, 0.03, 0.08}, 0.1, 0.1, general_pose());
  const Cloud c = sample_superquadric(sq, 20000);
  ASSERT_EQ(c.size(), 20000u);
  const Spacing s = face_and_edge_spacing(sq, c, 0.01);
  ASSERT_GT(s.n_face, 1000u);
  ASSERT_GT(s.n_edge, 300u);
  const double ratio = s.edge / s.face;
  RecordProperty("spacing_face_mm", std::to_string(s.face * 1e3));
  RecordProperty("spacing_edge_mm", std::to_string(s.edge * 1e3));
  EXPECT_GT(ratio, 0.7) << "face " << s.face * 1e3 << " mm, edge " << s.edge * 1e3 << " mm";
  EXPECT_LT(ratio, 1.3) << "face " << s.face * 1e3 << " mm, edge " << s.edge * 1e3 << " mm";
  // No two samples coincide: the grid is refined until no cell holds two samples.
  const std::vector<double> d = nearest_neighbour_distances(c.points, 0.01);
  EXPECT_GT(*std::min_element(d.begin(), d.end()), 0.0);

  // The same regions expose the naive grid (so the test can fail): its face centres are starved
  // of samples, which pile up on the edges.
  const Cloud naive = naive_eta_omega_grid(sq, 100, 200);
  const Spacing sn = face_and_edge_spacing(sq, naive, 0.05);
  const double share_face = double(s.n_face) / c.size(), naive_face = double(sn.n_face) / naive.size();
  const double share_edge = double(s.n_edge) / c.size(), naive_edge = double(sn.n_edge) / naive.size();
  EXPECT_LT(naive_face, 0.1 * share_face) << naive_face << " vs " << share_face;
  EXPECT_GT(naive_edge, 2.0 * share_edge) << naive_edge << " vs " << share_edge;
}

TEST(SampleSuperquadric, IsDeterministic) {
  const Superquadric sq = make_sq({0.05, 0.03, 0.08}, 0.3, 0.7, general_pose());
  const Cloud a = sample_superquadric(sq, 1234), b = sample_superquadric(sq, 1234);
  ASSERT_EQ(a.size(), 1234u);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.normals, b.normals);
}

TEST(MeshSuperquadric, IsClosedOutwardAndItsVolumeConvergesToTheClosedForm) {
  for (const auto& [e1, e2] : {std::pair{0.1, 0.1}, {0.2, 1.0}, {1.0, 1.0}, {1.9, 1.9}}) {
    SCOPED_TRACE("e1 = " + std::to_string(e1) + ", e2 = " + std::to_string(e2));
    const Superquadric sq = make_sq({0.05, 0.03, 0.08}, e1, e2, general_pose());
    const double analytic = superquadric_volume(sq);
    double error32 = 0.0;
    for (int r : {32, 128}) {
      const Mesh m = mesh_superquadric(sq, r);
      EXPECT_EQ(m.vertices.size(), std::size_t(6 * r * r + 2));
      EXPECT_EQ(m.faces.size(), std::size_t(12 * r * r));
      const MeshTopology topo = mesh_topology(m);
      EXPECT_TRUE(topo.watertight());
      EXPECT_TRUE(topo.oriented());
      EXPECT_EQ(topo.euler_characteristic(), 2);
      for (const Vec3& v : m.vertices) ASSERT_NEAR(inside_outside(sq, v), 1.0, 1e-9);
      const double volume = signed_volume(m);
      EXPECT_GT(volume, 0.0);  // outward orientation
      const double error = std::abs(volume / analytic - 1.0);
      if (r == 32) {
        error32 = error;
      } else {
        RecordProperty("volume_error_128_pct", std::to_string(error * 100));
        EXPECT_LT(error, 0.01);
        // Vertices on a smooth surface: the volume error falls as h² (16× from r = 32 to 128);
        // at least 8× shows the mesh converges to the surface.
        EXPECT_LT(error, error32 / 8.0);
        // An inscribed polyhedron of a convex body lies inside it.
        EXPECT_LT(volume, analytic);
      }
    }
  }
}

TEST(SampleAndMesh, RejectBadArguments) {
  const Superquadric ok = make_sq({0.05, 0.03, 0.08}, 0.5, 0.5, Pose::Identity());
  EXPECT_THROW(sample_superquadric(ok, 0), std::invalid_argument);
  EXPECT_THROW(mesh_superquadric(ok, 0), std::invalid_argument);
  Superquadric bad = ok;
  bad.size.y() = 0.0;
  EXPECT_THROW(sample_superquadric(bad, 10), std::invalid_argument);
  EXPECT_THROW(mesh_superquadric(bad), std::invalid_argument);
  bad = ok;
  bad.e1 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(sample_superquadric(bad, 10), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Fitting.

struct ExactCase {
  const char* name;
  Vec3 size;
  double e1, e2;
  bool z_only;  // a shape whose x, y axes are not compared (the cylinder-like one)
};

void PrintTo(const ExactCase& c, std::ostream* os) { *os << c.name; }

class FitExact : public ::testing::TestWithParam<ExactCase> {};

TEST_P(FitExact, RecoversAKnownSuperquadricFromItsFullSurface) {
  // Exact samples of a superquadric make the residual 0 at the true parameters; the fit must find
  // that minimum from PCA starts, up to the shape's symmetries (axis signs; for ε1 = ε2 any axis
  // permutation with the sizes permuted alike).
  const ExactCase& k = GetParam();
  const Superquadric truth = make_sq(k.size, k.e1, k.e2, general_pose());
  const Cloud c = sample_superquadric(truth, 2000);
  const SuperquadricFit fit = fit_superquadric(c.points, options_for(c.points));
  const Superquadric& f = fit.shape;
  RecordProperty("fit", fit.message);
  EXPECT_TRUE(fit.converged) << fit.message;
  EXPECT_NEAR(f.e1, k.e1, 0.05) << fit.message;
  EXPECT_NEAR(f.e2, k.e2, 0.05) << fit.message;
  EXPECT_LT((f.world_T_sq.translation() - truth.world_T_sq.translation()).norm(), 1e-3);
  const Eigen::Matrix3d Rt = truth.world_T_sq.linear(), Rf = f.world_T_sq.linear();
  double worst_angle = 0.0;
  for (int i = 0; i < 3; ++i) {
    // The fitted axis that matches true axis i, and its size.
    int j = 0;
    (Rf.transpose() * Rt.col(i)).cwiseAbs().maxCoeff(&j);
    if (k.z_only && i < 2) {
      // x, y of the cylinder-like shape: the sizes are a and b in some order.
      EXPECT_LT(j, 2);
      EXPECT_NEAR(f.size[j], truth.size[i], 0.02 * truth.size[i]);
      continue;
    }
    if (k.z_only) {
      EXPECT_EQ(j, 2) << "the z axis (ε1 ≠ ε2) must stay the z axis";
    }
    EXPECT_NEAR(f.size[j], truth.size[i], 0.02 * truth.size[i]) << "axis " << i;
    const double angle = std::acos(std::min(1.0, std::abs(Rf.col(j).dot(Rt.col(i)))));
    EXPECT_LT(angle, 1.0 * kDeg) << "axis " << i;
    worst_angle = std::max(worst_angle, angle);
  }
  RecordProperty("recovered", "size_mm " + std::to_string(f.size.x() * 1e3) + " " +
                                  std::to_string(f.size.y() * 1e3) + " " +
                                  std::to_string(f.size.z() * 1e3) + " e1 " + std::to_string(f.e1) +
                                  " e2 " + std::to_string(f.e2));
  RecordProperty("centre_error_mm",
                 std::to_string((f.world_T_sq.translation() - truth.world_T_sq.translation()).norm() * 1e3));
  RecordProperty("worst_compared_axis_deg", std::to_string(worst_angle / kDeg));
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, FitExact,
    ::testing::Values(ExactCase{"box", {0.05, 0.03, 0.08}, 0.2, 0.2, false},
                      ExactCase{"cylinder", {0.05, 0.03, 0.08}, 0.2, 1.0, true},
                      ExactCase{"ellipsoid", {0.04, 0.03, 0.06}, 1.0, 1.0, false}),
    [](const ::testing::TestParamInfo<ExactCase>& info) { return std::string(info.param.name); });

/// A cereal box (half-axes 100 × 35 × 150 mm, ε = 0.15) standing on the table, seen from 0.8 m at
/// 30° elevation and 35° azimuth from its front normal: the front, one narrow side and the top are
/// visible. Samples whose normal faces the viewpoint (the box is convex, so that is visibility),
/// with 1 mm Gaussian noise per coordinate.
struct FrontView {
  Superquadric truth;
  std::vector<Vec3> observed;
  Vec3 depth_axis;  // the box's thin axis, most parallel to the horizontal viewing direction
};
FrontView cereal_box_front_view(std::size_t surface_samples) {
  FrontView v;
  v.truth = make_sq({0.100, 0.035, 0.150}, 0.15, 0.15, make_pose(0.0, 0.0, 0.3, Vec3(0.35, 0.0, 0.150)));
  const Eigen::Matrix3d R = v.truth.world_T_sq.linear();
  const Vec3 centre = v.truth.world_T_sq.translation();
  const Vec3 front = -R.col(1), side = R.col(0);
  const double elevation = 30 * kDeg, azimuth = 35 * kDeg;
  const Vec3 to_eye = std::cos(elevation) * (std::cos(azimuth) * front + std::sin(azimuth) * side) +
                      std::sin(elevation) * Vec3::UnitZ();
  const Vec3 eye = centre + 0.8 * to_eye;
  const Cloud full = sample_superquadric(v.truth, surface_samples);
  RandomStream noise = stream("noise");
  for (std::size_t i = 0; i < full.size(); ++i) {
    if (full.normals[i].dot(eye - full.points[i]) <= 0.0) continue;
    Vec3 p = full.points[i];
    for (int k = 0; k < 3; ++k) p[k] += noise.gaussian(0.0, 0.001);
    v.observed.push_back(p);
  }
  v.depth_axis = R.col(1);
  return v;
}

TEST(Fit, MirroringRecoversTheHiddenDepthOfAFrontView) {
  // Paper §III-A: seen from the front, nothing bounds the depth of the box (points on the visible
  // faces fit a deeper box as well, and the front face's residual 2δ/b even falls as b grows), so
  // the plain fit runs deep; mirroring by the true symmetry plane (through the centre, ⟂ the table,
  // normal along the depth axis) supplies the back and fixes it. Same size_max for both: 1.5 × the
  // largest extent of the observed cloud.
  const FrontView v = cereal_box_front_view(4000);
  ASSERT_GT(v.observed.size(), 1500u);
  const SuperquadricOptions o = options_for(v.observed);
  const Vec3 centre = v.truth.world_T_sq.translation();
  std::vector<Vec3> mirrored = v.observed;
  for (const Vec3& p : v.observed) {
    mirrored.push_back(p - 2.0 * v.depth_axis.dot(p - centre) * v.depth_axis);
  }
  const SuperquadricFit plain = fit_superquadric(v.observed, o);
  const SuperquadricFit sym = fit_superquadric(mirrored, o);
  const double true_depth = v.truth.size.y();
  const double plain_error = std::abs(half_extent_along(plain.shape, v.depth_axis) - true_depth);
  const double sym_error = std::abs(half_extent_along(sym.shape, v.depth_axis) - true_depth);
  RecordProperty("hidden_half_axis_error_plain_mm", std::to_string(plain_error * 1e3));
  RecordProperty("hidden_half_axis_error_mirrored_mm", std::to_string(sym_error * 1e3));
  EXPECT_LT(sym_error, 0.005) << sym.message;
  EXPECT_GT(plain_error, sym_error) << plain.message;
  EXPECT_GT(plain_error, 0.010) << "expected the plain fit to run deep: " << plain.message;

  const Mesh truth_mesh = mesh_superquadric(v.truth, 128);
  RandomStream eval_rng = stream("eval");
  const eval::SurfaceMetrics m_sym = eval::compare_meshes(mesh_superquadric(sym.shape), truth_mesh, eval_rng);
  RandomStream eval_rng2 = stream("eval");
  const eval::SurfaceMetrics m_plain =
      eval::compare_meshes(mesh_superquadric(plain.shape), truth_mesh, eval_rng2);
  RecordProperty("chamfer_l1_mirrored_mm", std::to_string(m_sym.chamfer_l1 * 1e3));
  RecordProperty("chamfer_l1_plain_mm", std::to_string(m_plain.chamfer_l1 * 1e3));
  EXPECT_LT(m_sym.chamfer_l1, 0.004);
  EXPECT_GT(m_plain.chamfer_l1, m_sym.chamfer_l1);
}

TEST(Fit, SameInputGivesBitIdenticalParameters) {
  const FrontView v = cereal_box_front_view(2000);
  const SuperquadricOptions o = options_for(v.observed);
  const SuperquadricFit a = fit_superquadric(v.observed, o), b = fit_superquadric(v.observed, o);
  EXPECT_EQ(a.shape.size, b.shape.size);
  EXPECT_EQ(a.shape.e1, b.shape.e1);
  EXPECT_EQ(a.shape.e2, b.shape.e2);
  EXPECT_EQ(a.shape.world_T_sq.matrix(), b.shape.world_T_sq.matrix());
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.message, b.message);
}

TEST(Fit, TablePriorLiftsTheShapeOffATableAboveItsBottom) {
  // Exact samples of a full ellipsoid with the "table" 10 mm above its true bottom: without the
  // prior the fit is exact (bottom 10 mm below the plane); the one-sided prior, weighted like N
  // points each as far outside the surface as the bottom is below the plane, lifts most of it.
  const Superquadric truth = make_sq({0.04, 0.03, 0.06}, 1.0, 1.0, make_pose(0.5, 0.3, 0.8, Vec3(0.3, 0.1, 0.1)));
  const Cloud c = sample_superquadric(truth, 2000);
  SuperquadricOptions o = options_for(c.points);
  o.table.offset = -(lowest_z(truth) + 0.010);  // plane z = bottom + 10 mm
  const double table_z = -o.table.offset;
  const SuperquadricFit free_fit = fit_superquadric(c.points, o);
  EXPECT_NEAR(lowest_z(free_fit.shape), table_z - 0.010, 1e-5);
  o.rest_on_table = true;
  const SuperquadricFit lifted = fit_superquadric(c.points, o);
  EXPECT_GT(lowest_z(lifted.shape), table_z - 0.005) << lifted.message;
  EXPECT_LT(lowest_z(lifted.shape), table_z + 1e-4) << "a hinge never pushes above the plane";
  o.table_weight = 10.0;
  EXPECT_GT(lowest_z(fit_superquadric(c.points, o).shape), table_z - 0.0005);
}

TEST(Fit, TableContactKeepsAnExactFitOfATiltedShapeRestingOnTheTable) {
  // The prior's support function (the dual norm of F^(ε1/2)) must give the true lowest point: for
  // a tilted ellipsoid standing on z = 0 (its lowest point c_z − √(uᵀ·diag(a², b², c²)·u), u the
  // table normal in the SQ frame, set to 0) exact samples still fit with zero cost.
  Superquadric truth = make_sq({0.04, 0.03, 0.06}, 1.0, 1.0, make_pose(0.5, 0.3, 0.8, Vec3(0.3, 0.1, 0.0)));
  const Vec3 u = truth.world_T_sq.linear().transpose() * Vec3::UnitZ();
  truth.world_T_sq.translation().z() = std::sqrt((truth.size.array().square() * u.array().square()).sum());
  const Cloud c = sample_superquadric(truth, 2000);
  SuperquadricOptions o = options_for(c.points);
  o.rest_on_table = true;
  o.table_contact = true;
  const SuperquadricFit fit = fit_superquadric(c.points, o);
  EXPECT_LT(fit.cost, 1e-20) << fit.message;
  EXPECT_LT((fit.shape.world_T_sq.translation() - truth.world_T_sq.translation()).norm(), 1e-6);
}

TEST(Fit, TableContactPinsTheBottomOfATopView) {
  // Seen from above (60° elevation, only the upper half), a noisy ellipsoid's bottom is unseen and
  // the √(abc) factor shrinks the fit; an object standing on the table touches it, which the
  // two-sided prior enforces.
  const Superquadric truth = make_sq({0.04, 0.03, 0.06}, 1.0, 1.0, make_pose(0.0, 0.0, 0.3, Vec3(0.35, 0.0, 0.06)));
  const Cloud full = sample_superquadric(truth, 4000);
  RandomStream noise = stream("top-view");
  std::vector<Vec3> observed;
  const Vec3 eye = truth.world_T_sq.translation() + 0.8 * Vec3(-0.5, 0.0, std::sqrt(3.0) / 2.0);
  for (std::size_t i = 0; i < full.size(); ++i) {
    if (full.normals[i].dot(eye - full.points[i]) <= 0.0 || full.points[i].z() < 0.03) continue;
    Vec3 p = full.points[i];
    for (int k = 0; k < 3; ++k) p[k] += noise.gaussian(0.0, 0.001);
    observed.push_back(p);
  }
  SuperquadricOptions o = options_for(observed);
  const SuperquadricFit free_fit = fit_superquadric(observed, o);
  o.rest_on_table = true;
  o.table_contact = true;
  const SuperquadricFit contact = fit_superquadric(observed, o);
  const double free_error = (free_fit.shape.world_T_sq.translation() - truth.world_T_sq.translation()).norm();
  const double contact_error = (contact.shape.world_T_sq.translation() - truth.world_T_sq.translation()).norm();
  RecordProperty("centre_error_free_mm", std::to_string(free_error * 1e3));
  RecordProperty("centre_error_contact_mm", std::to_string(contact_error * 1e3));
  EXPECT_NEAR(lowest_z(contact.shape), 0.0, 0.001);
  EXPECT_LT(contact_error, free_error);
}

// Fit step 1: the start frames are proper rotations, no two the same family, and their z axes are
// the shape's own axes (a box-like shape standing upright, its half-axes 2, 5 and 9 cm all
// different, so PCA of its full surface finds them). With `up` the first frame stands z up with x
// along the longer horizontal axis; with permutations every one of the three axes is tried as z.
TEST(FitSteps, InitialFramesAreDistinctRotationsOnTheShapesAxes) {
  const Superquadric sq = make_sq({0.02, 0.05, 0.09}, 0.3, 0.3, make_pose(0.0, 0.0, 0.6, Vec3(0.3, -0.1, 0.09)));
  const std::vector<Vec3> pts = sample_superquadric(sq, 4000).points;
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : pts) centroid += p;
  centroid /= double(pts.size());
  const Eigen::Matrix3d axes = sq.world_T_sq.linear();
  const auto axis_of = [&](const Vec3& z) {  // which of the shape's axes z is (−1: none)
    for (int k = 0; k < 3; ++k)
      if (std::abs(z.dot(axes.col(k))) > 0.999) return k;
    return -1;
  };
  for (const bool permutations : {true, false})
    for (const bool with_up : {true, false}) {
      SuperquadricOptions o = options_for(pts);
      o.try_permutations = permutations;
      if (!with_up) o.up = std::nullopt;
      const std::vector<Eigen::Matrix3d> frames = detail::initial_frames(pts, centroid, o);
      SCOPED_TRACE(::testing::Message() << "permutations " << permutations << ", up " << with_up);
      ASSERT_EQ(frames.size(), permutations ? 3u : 1u);
      std::vector<int> z_axes;
      for (const Eigen::Matrix3d& R : frames) {
        EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
        EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
        z_axes.push_back(axis_of(R.col(2)));
        EXPECT_GE(z_axes.back(), 0) << "z is not one of the shape's axes";
      }
      std::sort(z_axes.begin(), z_axes.end());
      if (permutations) EXPECT_EQ(z_axes, (std::vector<int>{0, 1, 2}));
      else EXPECT_EQ(z_axes.front(), 2) << "z the up axis, which is also the longest";
      if (with_up) {
        EXPECT_GT(frames.front().col(2).dot(Vec3::UnitZ()), 0.999);
        EXPECT_EQ(axis_of(frames.front().col(0)), 1) << "x along the longer horizontal half-axis (5 cm)";
      }
    }
}

// Fit step 2: which points each voxel scale fits. A 10 × 10 × 10 lattice of 1 mm spacing, offset by
// half a spacing so that no point lies on a voxel face: 2 mm voxels hold 125 centroids, 5 mm ones 8
// (too few before the last scale: skipped; at the last: the full cloud), 0.97 mm ones every point
// (more than 80 %: skipped before the last); the budget keeps max_points evenly spaced points.
TEST(FitSteps, ScalePointsSkipsUselessScalesAndKeepsTheBudget) {
  std::vector<Vec3> lattice;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) lattice.emplace_back((i + 0.5) * 0.001, (j + 0.5) * 0.001, (k + 0.5) * 0.001);
  SuperquadricOptions o;
  std::ostringstream log;
  const auto at = [&](double scale, bool last) { return detail::scale_points(lattice, scale, last, o, log); };
  const auto coarse = at(0.002, false);
  ASSERT_TRUE(coarse);
  EXPECT_EQ(coarse->size(), 125u);
  EXPECT_FALSE(at(0.005, false)) << "8 centroids are fewer than 2 x 11 parameters";
  EXPECT_FALSE(at(0.00097, false)) << "a scale keeping every point is skipped before the last";
  const auto last = at(0.005, true);
  ASSERT_TRUE(last);
  EXPECT_EQ(*last, lattice) << "the last scale falls back on the full cloud";
  o.max_points = 300;
  const auto budget = at(0.0, true);
  ASSERT_TRUE(budget);
  EXPECT_EQ(*budget, evenly_spaced(lattice, 300));
  EXPECT_NE(log.str().find("(skipped);"), std::string::npos);
  EXPECT_NE(log.str().find("(too few: full cloud instead)"), std::string::npos);
  EXPECT_NE(log.str().find("(300 kept)"), std::string::npos);
}

TEST(Fit, RejectsBadInputs) {
  const Superquadric sq = make_sq({0.05, 0.03, 0.08}, 0.5, 0.5, Pose::Identity());
  const std::vector<Vec3> pts = sample_superquadric(sq, 200).points;
  SuperquadricOptions ok = options_for(pts);
  EXPECT_NO_THROW(fit_superquadric(pts, ok));
  EXPECT_THROW(fit_superquadric(std::vector<Vec3>(pts.begin(), pts.begin() + 10), ok),
               std::invalid_argument);
  EXPECT_THROW(fit_superquadric({}, ok), std::invalid_argument);
  EXPECT_THROW(fit_superquadric(pts, SuperquadricOptions{}), std::invalid_argument)
      << "size_max defaults to 0 and must be set";
  SuperquadricOptions o = ok;
  o.size_max = o.size_min;
  EXPECT_THROW(fit_superquadric(pts, o), std::invalid_argument);
  o = ok;
  o.size_min = 0.0;
  EXPECT_THROW(fit_superquadric(pts, o), std::invalid_argument);
  o = ok;
  o.eps_min = 1.0;
  o.eps_max = 0.5;
  EXPECT_THROW(fit_superquadric(pts, o), std::invalid_argument);
  o = ok;
  o.max_iterations = 0;
  EXPECT_THROW(fit_superquadric(pts, o), std::invalid_argument);
  o = ok;
  o.voxel_scales = {0.01, -0.003};
  EXPECT_THROW(fit_superquadric(pts, o), std::invalid_argument);
  o = ok;
  o.rest_on_table = true;
  o.eps_max = 2.5;
  EXPECT_THROW(fit_superquadric(pts, o), std::invalid_argument);
  std::vector<Vec3> with_nan = pts;
  with_nan[5].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fit_superquadric(with_nan, ok), std::invalid_argument);
}

}  // namespace
}  // namespace symgrasp::completion

// The fit's analytic Jacobian against central differences of the residual itself, at points
// inside, outside and near the axes, for a rotated superquadric with an unnormalised quaternion
// (the derivative through the normalisation is part of what is checked).
TEST(SuperquadricFit, AnalyticJacobianMatchesCentralDifferences) {
  using symgrasp::completion::detail::superquadric_residual;
  double size[3] = {0.04, 0.03, 0.06}, eps[2] = {0.6, 1.3}, centre[3] = {0.1, -0.05, 0.8};
  double quat[4] = {0.9, 0.2, -0.3, 0.25};  // |q| = 0.998..., not 1
  double* blocks[4] = {size, eps, centre, quat};
  const int sizes[4] = {3, 2, 3, 4};
  const std::vector<symgrasp::Vec3> points = {{0.13, -0.02, 0.84}, {0.05, -0.09, 0.75}, {0.1, -0.05, 0.87},
                                             {0.1001, -0.0499, 0.8}, {0.2, 0.1, 0.9}};
  for (const symgrasp::Vec3& p : points) {
    double g[12];
    superquadric_residual(size, eps, centre, quat, p, g);
    int k = 0;
    for (int b = 0; b < 4; ++b)
      for (int i = 0; i < sizes[b]; ++i, ++k) {
        double& v = blocks[b][i];
        const double h = 1e-7 * std::max(1.0, std::abs(v)), keep = v;
        v = keep + h;
        const double up = superquadric_residual(size, eps, centre, quat, p, nullptr);
        v = keep - h;
        const double down = superquadric_residual(size, eps, centre, quat, p, nullptr);
        v = keep;
        const double numeric = (up - down) / (2 * h);
        EXPECT_NEAR(g[k], numeric, 1e-5 * std::max(1e-3, std::abs(numeric))) << "parameter " << k << " at " << p.transpose();
      }
  }
}

// LWA3 kinematics: conventions, FK/IK round trips, the Jacobian against finite differences,
// feasible arm-angle intervals against brute force, manipulability, and reach over the table.
#include <gtest/gtest.h>

#include <cmath>

#include "arm/arm.hpp"
#include "core/core.hpp"

using namespace symgrasp;
using namespace symgrasp::arm;

namespace {

RandomStream stream(const std::string& stage) { return RandomStream(StreamKey{1, "test_arm", "", "", 0, stage}); }

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }  // to [-pi, pi]

Joints random_joints(RandomStream& rng, const Lwa3Geometry& g) {
  Joints q;
  for (int i = 0; i < 7; ++i) {
    const double limit = (i % 2 == 0) ? g.roll_limit : g.pitch_limit;
    q[i] = rng.uniform(-limit, limit);
  }
  return q;
}

/// Rotation angle of Ra Rbᵀ, radians.
double rotation_error(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  return Eigen::AngleAxisd(Ra * Rb.transpose()).angle();
}

bool inside(const std::vector<AngleInterval>& intervals, double psi, double margin) {
  for (const AngleInterval& i : intervals)
    if (psi >= i.lo - margin && psi <= i.hi + margin) return true;
  return false;
}

/// A world-frame TCP pose at `p` with approach `z` and closing direction `y`, in the arm's base.
Pose base_T_tcp_of(const Vec3& p, const Vec3& y, const Vec3& z) {
  Pose world_T_tcp = Pose::Identity();
  world_T_tcp.linear().col(0) = y.cross(z);
  world_T_tcp.linear().col(1) = y;
  world_T_tcp.linear().col(2) = z;
  world_T_tcp.translation() = p;
  return default_world_T_arm_base().inverse() * world_T_tcp;
}

}  // namespace

TEST(Lwa3, ZeroConfigurationHangsDownWithTheDocumentedTcpFrame) {
  const Lwa3 arm;
  const Pose T = arm.forward(Joints::Zero());
  EXPECT_TRUE(T.translation().isApprox(Vec3(0, 0, -0.9045), 1e-12));
  EXPECT_TRUE(T.linear().col(2).isApprox(-Vec3::UnitZ(), 1e-12));  // approach: down
  EXPECT_TRUE(T.linear().col(1).isApprox(Vec3::UnitY(), 1e-12));   // closing: base +y
  const auto centres = arm.joint_centres(Joints::Zero());
  EXPECT_TRUE(centres[1].isApprox(Vec3(0, 0, -0.328), 1e-12));
  EXPECT_TRUE(centres[2].isApprox(Vec3(0, 0, -0.6045), 1e-12));
  // q2 > 0 swings the arm toward -x (right-handed about +y).
  Joints q = Joints::Zero();
  q[1] = 0.3;
  EXPECT_LT(arm.elbow(q).x(), 0.0);
  EXPECT_TRUE(arm.within_limits(Joints::Constant(radians(119))));
  q = Joints::Zero();
  q[3] = radians(121);
  EXPECT_FALSE(arm.within_limits(q));
  q = Joints::Zero();
  q[4] = radians(269);
  EXPECT_TRUE(arm.within_limits(q));
}

TEST(Lwa3, ArmAngleIsMeasuredFromTheElbowBelowTheShoulderWristLine) {
  const Lwa3 arm;
  // Wrist 0.55 m straight ahead (SW along base +x), tool pointing further ahead.
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()).toRotationMatrix();  // z -> +x
  T.translation() = Vec3(0.55 + 0.3, 0, 0);
  ASSERT_TRUE(arm.reachable(T));
  auto at = [&](double psi) {
    const auto solutions = arm.inverse(T, psi);
    EXPECT_FALSE(solutions.empty()) << psi;
    return solutions.empty() ? Vec3(Vec3::Zero()) : arm.elbow(solutions.front().q);
  };
  EXPECT_LT(at(0.0).z(), -0.1);                  // psi = 0: elbow down
  EXPECT_NEAR(at(0.0).y(), 0.0, 1e-12);
  EXPECT_GT(at(radians(90)).y(), 0.1);           // right-handed about +x: -z turns to +y
  EXPECT_NEAR(at(radians(90)).z(), 0.0, 1e-12);
  EXPECT_GT(at(radians(180)).z(), 0.1);          // elbow up
  // Vertical SW: the reference is base +x.
  Joints q = Joints::Zero();
  q[3] = 0.8;
  q[2] = -0.3;  // the elbow bends in the plane turned by q3 about the vertical upper arm
  const Pose hanging = arm.forward(q);
  const Vec3 w = arm.wrist(q);
  EXPECT_NEAR(arm_angle_reference(w).dot(w), 0.0, 1e-12);
  EXPECT_GT(arm_angle_reference(Vec3(0, 0, -1)).x(), 0.99);
  for (const IkSolution& s : arm.inverse(hanging, arm.arm_angle(q)))
    EXPECT_LT((arm.forward(s.q).translation() - hanging.translation()).norm(), 1e-9);
}

TEST(Lwa3, InverseOfForwardReturnsThePoseAndTheArmAngle) {
  const Lwa3 arm;
  RandomStream rng = stream("poses");
  int checked = 0, recovered = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Joints q0 = random_joints(rng, arm.geometry());
    const Pose T = arm.forward(q0);
    ASSERT_TRUE(arm.reachable(T));

    // The configuration itself comes back from its own psi and branch (roll joints wrapped).
    const bool regular = std::abs(std::sin(q0[1])) > 0.02 && std::abs(std::sin(q0[3])) > 0.02 &&
                         std::abs(std::sin(q0[5])) > 0.02;
    if (regular) {
      const auto s = arm.inverse(T, arm.arm_angle(q0), branch_of(q0));
      ASSERT_TRUE(s.has_value()) << trial;
      for (int i = 0; i < 7; ++i) EXPECT_NEAR(wrap(s->q[i] - q0[i]), 0.0, 1e-6) << trial << " q" << i + 1;
      ++recovered;
    }

    for (int branch = 0; branch < kBranches; ++branch) {
      const auto intervals = arm.feasible_arm_angles(T, branch);
      if (intervals.empty()) continue;
      const AngleInterval& in = intervals[rng.uniform_int(intervals.size())];
      const double psi = in.lo + (in.hi - in.lo) * rng.uniform(0.01, 0.99);
      const auto all = arm.inverse(T, psi);
      const auto one = arm.inverse(T, psi, branch);
      ASSERT_TRUE(one.has_value()) << trial << " branch " << branch << " psi " << psi;
      bool listed = false;
      for (const IkSolution& s : all) {
        const Pose F = arm.forward(s.q);
        EXPECT_LT((F.translation() - T.translation()).norm(), 1e-6);
        EXPECT_LT(rotation_error(F.linear(), T.linear()), 1e-6);
        EXPECT_TRUE(arm.within_limits(s.q));
        for (int i = 0; i < 7; i += 2) EXPECT_LE(std::abs(s.q[i]), kPi);  // roll closest to 0
        EXPECT_NEAR(wrap(arm.arm_angle(s.q) - psi), 0.0, 1e-6);
        EXPECT_EQ(branch_of(s.q), s.branch);
        if (s.branch == branch) {
          listed = true;
          EXPECT_TRUE(s.q.isApprox(one->q, 1e-14));
        }
        ++checked;
      }
      EXPECT_TRUE(listed);
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(recovered, 150);
}

TEST(Lwa3, InverseRejectsUnreachablePosesAndBadBranches) {
  const Lwa3 arm;
  Pose far = Pose::Identity();
  far.translation() = Vec3(1.0, 0, 0);
  EXPECT_FALSE(arm.reachable(far));
  EXPECT_TRUE(arm.inverse(far, 0.0).empty());
  EXPECT_FALSE(arm.inverse(far, 0.0, 0).has_value());
  EXPECT_TRUE(arm.feasible_arm_angles(far, 0).empty());
  EXPECT_THROW(arm.inverse(far, 0.0, 8), std::invalid_argument);
  EXPECT_THROW(arm.feasible_arm_angles(far, -1), std::invalid_argument);
  Lwa3Geometry bad;
  bad.elbow_wrist = 0.0;
  EXPECT_THROW(Lwa3{bad}, InputError);
}

TEST(Lwa3, JacobianMatchesCentralDifferencesOfForward) {
  const Lwa3 arm;
  RandomStream rng = stream("jacobian");
  const double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const Joints q = random_joints(rng, arm.geometry());
    const Jacobian J = arm.jacobian(q);
    for (int i = 0; i < 7; ++i) {
      Joints qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Pose Tp = arm.forward(qp), Tm = arm.forward(qm);
      const Vec3 v = (Tp.translation() - Tm.translation()) / (2 * h);
      const Eigen::AngleAxisd dR(Tp.linear() * Tm.linear().transpose());  // spatial: R+ R-ᵀ
      const Vec3 w = dR.angle() * dR.axis() / (2 * h);
      EXPECT_LT((J.block<3, 1>(0, i) - v).norm(), 1e-6) << trial << " joint " << i + 1;
      EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-6) << trial << " joint " << i + 1;
    }
  }
}

TEST(Lwa3, FeasibleArmAnglesAgreeWithBruteForce) {
  const double step = radians(0.1), margin = radians(0.2);
  auto check = [&](const Lwa3& arm, int poses, const std::string& stage) {
    RandomStream rng = stream(stage);
    int feasible = 0, infeasible = 0;
    for (int trial = 0; trial < poses; ++trial) {
      const Pose T = arm.forward(random_joints(rng, arm.geometry()));
      for (int branch = 0; branch < kBranches; ++branch) {
        const auto intervals = arm.feasible_arm_angles(T, branch);
        for (std::size_t k = 0; k < intervals.size(); ++k) {
          EXPECT_LE(intervals[k].lo, intervals[k].hi);
          EXPECT_GE(intervals[k].lo, -kPi);
          EXPECT_LE(intervals[k].hi, kPi);
          if (k > 0) {
            EXPECT_LT(intervals[k - 1].hi, intervals[k].lo);
          }
        }
        for (int j = 0; j <= 3600; ++j) {
          const double psi = -kPi + j * step;
          const bool solved = arm.inverse(T, psi, branch).has_value();
          const bool listed = inside(intervals, psi, 0.0);
          bool near_boundary = false;  // within 0.2° of an end: either answer is acceptable
          for (const AngleInterval& i : intervals)
            near_boundary |= std::abs(psi - i.lo) < margin || std::abs(psi - i.hi) < margin;
          if (!near_boundary) {
            EXPECT_EQ(solved, listed) << stage << " pose " << trial << " branch " << branch
                                      << " psi " << psi;
          }
          (solved ? feasible : infeasible)++;
        }
      }
    }
    EXPECT_GT(feasible, 0) << stage;
    EXPECT_GT(infeasible, 0) << stage;  // the limits did cut some arm angles
  };
  check(Lwa3{}, 20, "brute_force");
  // A roll limit under 180° binds: exercises the grid-and-bisection path.
  Lwa3Geometry tight;
  tight.roll_limit = radians(150);
  check(Lwa3{tight}, 6, "brute_force_tight_roll");
}

TEST(Lwa3, ManipulabilityIsTheJacobianVolumeAndVanishesWithTheElbowStraight) {
  const Lwa3 arm;
  RandomStream rng = stream("manipulability");
  for (int trial = 0; trial < 50; ++trial) {
    Joints q = random_joints(rng, arm.geometry());
    if (std::abs(q[3]) < radians(10)) q[3] = radians(10);  // away from the elbow singularity
    // Independently: the product of J's singular values.
    const Eigen::MatrixXd J = arm.jacobian(q);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
    const double product = svd.singularValues().prod();
    const double m = arm.manipulability(q);
    EXPECT_NEAR(m, product, 1e-9 * std::max(1.0, product)) << trial;
    EXPECT_GT(m, 1e-6) << trial;
    q[3] = 0.0;  // elbow straight: no joint moves the wrist along shoulder->wrist
    EXPECT_LT(arm.manipulability(q), 1e-7) << trial;
  }
}

TEST(Lwa3, TableTwoCellsHaveFeasibleSideAndTopGrasps) {
  const Lwa3 arm;
  for (const char* cell : {"B4", "C3", "C4"}) {
    const TableLocation loc = table_location(cell);
    for (double z : {0.05, 0.10}) {
      const Vec3 p(loc.xy.x(), loc.xy.y(), z);
      const Pose side = base_T_tcp_of(p, Vec3::UnitY(), Vec3::UnitX());
      const Pose top = base_T_tcp_of(p, Vec3::UnitY(), -Vec3::UnitZ());
      for (const auto& [name, T] : {std::pair{"side", side}, std::pair{"top", top}}) {
        EXPECT_TRUE(arm.reachable(T)) << cell << " " << name << " z=" << z;
        double widest = 0.0;
        int branch_found = -1;
        for (int branch = 0; branch < kBranches; ++branch)
          for (const AngleInterval& in : arm.feasible_arm_angles(T, branch))
            if (in.hi - in.lo > widest) {
              widest = in.hi - in.lo;
              branch_found = branch;
            }
        EXPECT_GT(widest, 0.0) << cell << " " << name << " z=" << z;
        if (branch_found >= 0) {
          const auto intervals = arm.feasible_arm_angles(T, branch_found);
          for (const AngleInterval& in : intervals) {
            const auto s = arm.inverse(T, 0.5 * (in.lo + in.hi), branch_found);
            ASSERT_TRUE(s.has_value()) << cell << " " << name;
            EXPECT_LT((arm.forward(s->q).translation() - T.translation()).norm(), 1e-9);
          }
        }
      }
    }
  }
}

// Grasp candidates on a completed mesh, their extrusion families, and superquadric candidates.
#include <algorithm>
#include <cmath>

#include "grasp/grasp.hpp"
#include "grasp/grasp_internal.hpp"

namespace symgrasp::grasp {

namespace {

struct Site {
  Vec3 point, normal;  // outward unit normal
};

// Area-weighted surface samples with their faces' normals.
std::vector<Site> sample_sites(const Mesh& mesh, int n, RandomStream& rng) {
  std::vector<double> cumulative;
  std::vector<std::size_t> face_of;
  double total = 0.0;
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto& f = mesh.faces[i];
    const double a = 0.5 * (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]).norm();
    if (a <= 0.0) continue;
    total += a;
    cumulative.push_back(total);
    face_of.push_back(i);
  }
  std::vector<Site> sites;
  if (cumulative.empty()) return sites;
  sites.reserve(std::size_t(n));
  for (int k = 0; k < n; ++k) {
    const double r = rng.uniform() * total;
    const std::size_t j = std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin());
    const auto& f = mesh.faces[face_of[std::min(j, face_of.size() - 1)]];
    const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
    sites.push_back({a + u * (b - a) + v * (c - a), (b - a).cross(c - a).normalized()});
  }
  return sites;
}

// A unit vector perpendicular to `n`, as close as possible to `hint`.
Vec3 perpendicular(const Vec3& n, const Vec3& hint) {
  Vec3 p = hint - hint.dot(n) * n;
  if (p.norm() < 1e-6) {
    const Vec3 alt = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    p = alt - alt.dot(n) * n;
  }
  return p.normalized();
}

// The family axis' frame: e1, e2 perpendicular to the axis (φ = 0 along e1).
struct AxisFrame {
  Vec3 o, u, e1, e2;
  explicit AxisFrame(const Line& axis) : o(axis.point), u(axis.direction.normalized()) {
    e1 = perpendicular(u, Vec3::UnitX());
    e2 = u.cross(e1);
  }
  double phi_of(const Vec3& v) const { return std::atan2(v.dot(e2), v.dot(e1)); }
  double radius_of(const Vec3& p) const { return (p - o - (p - o).dot(u) * u).norm(); }
};

Grasp transform_grasp(const Grasp& g, const AxisFrame& f, double phi, double alpha) {
  const Eigen::AngleAxisd R(phi, f.u);
  Grasp out = g;
  out.centre = f.o + R * (g.centre - f.o) + alpha * f.u;
  out.approach = R * g.approach;
  out.closing = R * g.closing;
  return out;
}

bool same_grasp(const Grasp& a, const Grasp& b, const PlannerOptions& o) {
  if ((a.centre - b.centre).norm() > o.duplicate_distance) return false;
  if (std::acos(std::clamp(a.approach.dot(b.approach), -1.0, 1.0)) > o.duplicate_angle) return false;
  // Closing lines: ±closing is the same jaw.
  return std::acos(std::clamp(std::abs(a.closing.dot(b.closing)), 0.0, 1.0)) <= o.duplicate_angle;
}

/// What the seed steps of one plan share: the family, its axis frame and slice, and what a seed
/// is checked against.
struct SeedContext {
  SeedContext(const GraspFamily& f, const PlannerOptions& options, const CollisionMesh& object_mesh,
              const Obstacles& obstacles, const Vec3* com, const ArmReach* reach)
      : o(options), object(object_mesh), seed_obstacles(obstacles), centre_of_mass(com), arm(reach),
        frame(f.axis), rotational(f.kind == GraspFamily::Kind::kRotational), linear(f.kind == GraspFamily::Kind::kLinear),
        alpha_mid(0.5 * (f.alpha_min + f.alpha_max)), cap_cos(std::cos(30.0 * kPi / 180.0)) {}
  const PlannerOptions& o;
  const CollisionMesh& object;
  const Obstacles& seed_obstacles;  ///< the object alone for a family seed, else every obstacle
  const Vec3* centre_of_mass;
  const ArmReach* arm;
  AxisFrame frame;
  bool rotational, linear;
  double alpha_mid;  ///< m, the middle of the family's extent along its axis
  double cap_cos;    ///< approaches within 30° of a linear axis are end-cap grasps
};

/// Whether a site lies in the seed slice: one δφ sector of a rotational shape (or on its axis),
/// the δα slab at mid-extent and the end caps of a linear one, anywhere without a family.
bool in_seed_slice(const Site& site, const SeedContext& c) {
  if (c.rotational)
    return c.frame.radius_of(site.point) < 0.005 || std::abs(c.frame.phi_of(site.point - c.frame.o)) < 0.5 * c.o.steps.delta_phi;
  if (c.linear) {
    const double a = (site.point - c.frame.o).dot(c.frame.u);
    return std::abs(a - c.alpha_mid) < 0.5 * c.o.steps.delta_alpha || std::abs(site.normal.dot(c.frame.u)) > c.cap_cos;
  }
  return true;
}

/// Step 1, approach sites: area-weighted samples in batches of 10 000 (at most 200) until `sites`
/// lie in the seed slice.
std::vector<Site> approach_sites(const Mesh& mesh, const SeedContext& c, RandomStream& rng) {
  std::vector<Site> slice;
  for (int batch = 0; batch < 200 && slice.size() < std::size_t(c.o.sites); ++batch)
    for (const Site& site : sample_sites(mesh, 10000, rng))
      if (slice.size() < std::size_t(c.o.sites) && in_seed_slice(site, c)) slice.push_back(site);
  return slice;
}

/// Step 2, the candidates at one site: approach along the inward normal (and straight down a
/// family's axis at upward-facing sites: a bevelled rim or a rounded shoulder is gripped from
/// above, not along its tilted normal), closing directions over 180° perpendicular to it, centres
/// at each depth and at the middle of the material under the site.
std::vector<Grasp> site_candidates(const Site& s, const SeedContext& c) {
  const PlannerOptions& o = c.o;
  const AxisFrame& frame = c.frame;
  const double down_cos = std::cos(60.0 * kPi / 180.0);
  std::vector<Vec3> approaches{-s.normal};
  if ((c.rotational || c.linear) && s.normal.dot(frame.u) > down_cos && s.normal.dot(frame.u) < 0.999)
    approaches.push_back(-frame.u);
  std::vector<Grasp> candidates;
  for (const Vec3& a : approaches) {
    // Closing directions start from the shape's own: radial about a rotational axis (a wall's
    // rim needs a radial closing within the friction cone's 26.6°), along a linear one, else up.
    Vec3 hint = Vec3::UnitZ();
    if (c.rotational) {
      const Vec3 radial = s.point - frame.o - (s.point - frame.o).dot(frame.u) * frame.u;
      if (radial.norm() > 1e-4) hint = radial.normalized();
    } else if (c.linear) {
      hint = frame.u;
    }
    const Vec3 e1 = perpendicular(a, hint), e2 = a.cross(e1);
    // The middle of the material under the site: its first exit along the approach, halved.
    std::vector<double> depths = o.depths;
    for (const LineCrossing& x : c.object.crossings(s.point, a, 1e-6, c.object.bounds().extents().norm()))
      if (x.normal.dot(a) > 0.0) {
        depths.push_back(0.5 * x.t);
        break;
      }
    for (int k = 0; k < o.closing_directions; ++k) {
      const double angle = kPi * k / o.closing_directions;
      for (double depth : depths) {
        Grasp& g = candidates.emplace_back();
        g.approach = a;
        g.closing = std::cos(angle) * e1 + std::sin(angle) * e2;
        g.centre = s.point + depth * a;
      }
    }
  }
  return candidates;
}

/// A valid family seed moved to its family's reference member: φ = 0 about a rotational axis, or
/// mid-extent along a linear one (end caps stay). \return whether it moved.
bool move_to_reference(Grasp& g, const SeedContext& c) {
  const AxisFrame& frame = c.frame;
  double phi = 0.0, alpha = 0.0;
  if (c.rotational) {
    const Vec3 radial = g.centre - frame.o;
    const double r = frame.radius_of(g.centre);
    const Vec3 dir = r > 0.005 ? radial : (std::abs(g.approach.dot(frame.u)) < 0.99 ? g.approach : g.closing);
    phi = frame.phi_of(dir);
  } else if (std::abs(g.approach.dot(frame.u)) < c.cap_cos) {
    alpha = (g.centre - frame.o).dot(frame.u) - c.alpha_mid;
  }
  if (phi == 0.0 && alpha == 0.0) return false;
  g = transform_grasp(g, frame, -phi, -alpha);
  return true;
}

/// Step 3, collision filter and IK: the candidate checked (a family seed without IK and
/// obstacles, another member may be reachable and free), then moved to its family's reference
/// and checked there; a candidate without a family must have an arm solution.
Verdict check_seed(Grasp& g, const SeedContext& c) {
  const auto geometric = [&](Grasp& candidate) {
    return check_grasp(candidate, c.object, c.seed_obstacles, c.o.gripper, c.o.check, c.centre_of_mass);
  };
  Verdict v = geometric(g);
  if (v == Verdict::kOk && (c.rotational || c.linear)) {
    if (move_to_reference(g, c)) v = geometric(g);
  } else if (v == Verdict::kOk && c.arm && !c.arm->reachable(g, c.o.steps.delta_psi)) {
    v = Verdict::kNoIk;
  }
  return v;
}

/// Appends a valid seed unless it duplicates one already kept; its family is its index.
void add_seed(Grasp g, const PlannerOptions& o, GraspPlan& plan) {
  bool duplicate = false;
  for (const Grasp& other : plan.seeds) duplicate = duplicate || same_grasp(g, other, o);
  if (duplicate) return;
  g.family = int(plan.seeds.size());
  plan.seeds.push_back(g);
}

}  // namespace

GraspPlanner::GraspPlanner(const Mesh& completed, Obstacles obstacles, PlannerOptions options, const ArmReach* arm)
    : mesh_(completed), centre_of_mass_(centre_of_mass(completed)), object_(completed), obstacles_(std::move(obstacles)), options_(std::move(options)), arm_(arm) {
  if (object_.triangles() == 0) throw std::invalid_argument("GraspPlanner: the completed mesh has no face");
}

Verdict GraspPlanner::check(Grasp& g, bool with_ik) const {
  const Verdict v = check_grasp(g, object_, obstacles_, options_.gripper, options_.check, &centre_of_mass_);
  if (v != Verdict::kOk) return v;
  if (with_ik && arm_ && !arm_->reachable(g, options_.steps.delta_psi)) return Verdict::kNoIk;
  return Verdict::kOk;
}

Verdict GraspPlanner::member(const Grasp& seed, const GraspFamily& family, double phi, double alpha, Grasp& out,
                             bool with_ik) const {
  if (family.kind == GraspFamily::Kind::kNone) {
    out = seed;
  } else {
    out = transform_grasp(seed, AxisFrame(family.axis), family.kind == GraspFamily::Kind::kRotational ? phi : 0.0, alpha);
  }
  out.phi = phi;
  out.alpha = alpha;
  if (family.kind != GraspFamily::Kind::kNone) {
    // Members stay on the completed shape's extent along the axis.
    const double along = (out.centre - family.axis.point).dot(family.axis.direction.normalized());
    if (along < family.alpha_min || along > family.alpha_max) return Verdict::kNoContact;
  }
  return check(out, with_ik);
}

std::vector<std::pair<double, double>> family_members(const Grasp& seed, const GraspFamily& family,
                                                      const PlannerOptions& o) {
  std::vector<std::pair<double, double>> members;  // (φ, α)
  if (family.kind == GraspFamily::Kind::kRotational) {
    const int around = int(std::lround(2.0 * kPi / o.steps.delta_phi));
    for (int k = 0; k < around; ++k) members.emplace_back(k * o.steps.delta_phi, 0.0);
  } else if (std::abs(seed.approach.dot(family.axis.direction.normalized())) >= std::cos(30.0 * kPi / 180.0)) {
    members.emplace_back(0.0, 0.0);  // an end-cap grasp: moving along the axis leaves the cap
  } else {
    const double alpha_mid = 0.5 * (family.alpha_min + family.alpha_max);
    const int lo = int(std::ceil((family.alpha_min - alpha_mid) / o.steps.delta_alpha - 1e-9));
    const int hi = int(std::floor((family.alpha_max - alpha_mid) / o.steps.delta_alpha + 1e-9));
    for (int k = lo; k <= hi; ++k) members.emplace_back(0.0, k * o.steps.delta_alpha);
  }
  return members;
}

GraspPlan GraspPlanner::plan(const GraspFamily& family, RandomStream& rng) const {
  Stopwatch clock;
  GraspPlan plan;
  // A family seed is checked against the object alone: the table and clutter may block it at the
  // slice's φ or α but not at other members, which are all checked against everything.
  Obstacles none;
  none.table = false;
  const bool has_family = family.kind != GraspFamily::Kind::kNone;
  const SeedContext c(family, options_, object_, has_family ? none : obstacles_, &centre_of_mass_, arm_);

  // 1. Approach sites; 2. candidates at each; 3. the valid ones, deduplicated, are the seeds.
  for (const Site& site : approach_sites(mesh_, c, rng))
    for (Grasp& g : site_candidates(site, c)) {
      ++plan.candidates;
      const Verdict v = check_seed(g, c);
      if (v != Verdict::kOk) {
        ++plan.rejected[std::size_t(v)];
        continue;
      }
      add_seed(g, options_, plan);
    }

  // 4. Families: every member checked, IK included.
  if (!has_family) {
    plan.grasps = plan.seeds;
  } else {
    for (const Grasp& seed : plan.seeds)
      for (const auto& [phi, alpha] : family_members(seed, family, options_)) {
        Grasp g;
        ++plan.candidates;
        const Verdict v = member(seed, family, phi, alpha, g);
        if (v != Verdict::kOk) {
          ++plan.rejected[std::size_t(v)];
          continue;
        }
        plan.grasps.push_back(g);
      }
  }
  plan.plan_ms = clock.elapsed_ms();
  return plan;
}

GraspPlan GraspPlanner::plan_superquadric(const Pose& world_T_shape, const Vec3& half_extents) const {
  Stopwatch clock;
  GraspPlan plan;
  const Eigen::Matrix3d R = world_T_shape.linear();
  const Vec3 centre = world_T_shape.translation();
  int up_axis = 0;
  R.row(2).cwiseAbs().maxCoeff(&up_axis);
  const Vec3 up = R.col(up_axis) * (R(2, up_axis) >= 0.0 ? 1.0 : -1.0);
  for (int i = 0; i < 3; ++i) {
    for (double sign : {1.0, -1.0}) {
      const Vec3 approach = sign * R.col(i);
      if (approach.z() > 0.5) continue;  // would come up from below the table
      for (int j = 0; j < 3; ++j) {
        if (j == i) continue;
        for (double h : options_.superquadric_heights) {
          Grasp g;
          g.approach = approach;
          g.closing = R.col(j);
          g.centre = centre + h * half_extents[up_axis] * up;
          ++plan.candidates;
          const Verdict v = check(g);
          if (v != Verdict::kOk) {
            ++plan.rejected[std::size_t(v)];
            continue;
          }
          g.family = int(plan.seeds.size());
          plan.seeds.push_back(g);
        }
      }
    }
  }
  plan.grasps = plan.seeds;
  plan.plan_ms = clock.elapsed_ms();
  return plan;
}

}  // namespace symgrasp::grasp

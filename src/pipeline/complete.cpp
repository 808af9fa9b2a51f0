// `complete`: one View, one registered method, the project's defaults; failures from the cloud
// become a Completion with status failed and its reason.
#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "pipeline/pipeline.hpp"

namespace symgrasp::pipeline {
namespace {

/// Fewest observed points any method is run on.
constexpr std::size_t kMinPoints = 20;

/// FNV-1a 64 over raw bytes (Fowler, Noll, Vo): a digest for equality, not for security.
struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  void add(const Vec3& v) { add(v.data(), 3 * sizeof(double)); }
  void add(double v) { add(&v, sizeof v); }
  std::string hex() const { return fmt::format("{:016x}", h); }
};

/// Every k-th point so that at most `max_points` remain (Poisson on 300k revolved points takes
/// 15 s and gains nothing over 20k).
Cloud thinned(const Cloud& c, std::size_t max_points) {
  if (max_points == 0 || c.size() <= max_points) return c;
  const std::size_t stride = (c.size() + max_points - 1) / max_points;
  Cloud out;
  for (std::size_t i = 0; i < c.size(); i += stride) {
    out.points.push_back(c.points[i]);
    if (c.has_normals()) out.normals.push_back(c.normals[i]);
  }
  return out;
}

/// The superquadric options for one View: the bound from the observed cloud, up and table from
/// the View, the table prior only where the table is known.
completion::SuperquadricOptions superquadric_options(const View& view, bool table_known, const CompletionSpec& spec) {
  completion::SuperquadricOptions sq = spec.superquadric;
  sq.size_max = spec.size_max_factor * bounding_box(view.cloud.points).extents().maxCoeff();
  sq.table = view.table;
  sq.up = view.up();
  sq.rest_on_table = spec.superquadric.rest_on_table && table_known;
  sq.table_contact = sq.rest_on_table && spec.superquadric.table_contact;
  return sq;
}

void complete_superquadric(const View& view, const CompletionSpec& spec, const completion::SuperquadricOptions& sq,
                           Completion& c) {
  Stopwatch clock;
  std::vector<Vec3> input = view.cloud.points;
  c.kind = Kind::kSuperquadric;
  if (spec.method == Method::kSuperquadricSymmetry) {
    c.symmetry = completion::find_symmetry(view, spec.symmetry);
    c.times.symmetry_ms = clock.elapsed_ms();
    if (c.symmetry->found) {
      input = c.symmetry->completed.points;
      c.kind = Kind::kSuperquadricMirrored;
    }
  }
  clock.restart();
  c.superquadric = completion::fit_superquadric(input, sq);
  c.times.fit_ms = clock.elapsed_ms();
  clock.restart();
  c.mesh = completion::mesh_superquadric(c.superquadric->shape, spec.superquadric_mesh_resolution);
  c.completed = completion::sample_superquadric(c.superquadric->shape, spec.superquadric_samples);
  c.times.mesh_ms = clock.elapsed_ms();
}

std::string no_extrusion_reason(const completion::ExtrusionChoice& choice) {
  return "no extrusion explains the cloud (rotational: " +
         (choice.rotational.found ? fmt::format("{:.2f} of the normals", choice.rotational_score) : choice.rotational.reason) +
         "; linear: " + (choice.linear.found ? fmt::format("{:.2f}", choice.linear_score) : choice.linear.reason) + ")";
}

void complete_extrusion(const View& view, bool table_known, const CompletionSpec& spec, Completion& c) {
  completion::RotationalOptions rotational = spec.rotational;
  completion::LinearOptions linear = spec.linear;
  rotational.table.reset();
  linear.table.reset();
  linear.up = view.up();
  if (table_known) rotational.table = view.table, linear.table = view.table;
  RandomStream rng = completion_stream(view, spec.seed);
  Stopwatch clock;
  c.extrusion = completion::choose_extrusion(view.cloud, rotational, linear, spec.choice, rng);
  c.times.analysis_ms = clock.elapsed_ms();
  const completion::ExtrusionChoice& choice = *c.extrusion;
  if (choice.kind == "none") {
    c.status = Status::kFailed;
    c.reason = no_extrusion_reason(choice);
    return;
  }
  const bool rotational_kind = choice.kind == "rotational";
  c.kind = rotational_kind ? Kind::kRotational : Kind::kLinear;
  c.completed = choice.completed;
  if (rotational_kind) {
    const auto& f = choice.rotational;
    c.hollow = f.hollow;
    c.family.kind = grasp::GraspFamily::Kind::kRotational;
    c.family.axis = Line{f.axis.point, f.axis.direction.normalized()};
    c.family.alpha_min = std::numeric_limits<double>::infinity();
    c.family.alpha_max = -std::numeric_limits<double>::infinity();
    for (const Vec2& p : f.profile) {
      c.family.alpha_min = std::min(c.family.alpha_min, p.y());
      c.family.alpha_max = std::max(c.family.alpha_max, p.y());
    }
  } else {
    const auto& f = choice.linear;
    c.family.kind = grasp::GraspFamily::Kind::kLinear;
    c.family.axis = Line{f.world_T_profile.translation(), f.world_T_profile.linear().col(2)};
    c.family.alpha_min = f.w_min;
    c.family.alpha_max = f.w_max;
  }
  clock.restart();
  // A profile the mesher cannot use (too few points, self-intersecting) is no completion.
  try {
    switch (spec.extrusion_mesh) {
      case ExtrusionMesh::kLathe: {
        // Noise can leave small loops in a profile: the mesh is built from the simple polygon
        // (which the Completion then reports).
        completion::ExtrusionChoice& x = *c.extrusion;
        if (rotational_kind) {
          x.rotational.profile = completion::simple_polygon(x.rotational.profile);
          c.mesh = completion::lathe_mesh(x.rotational.axis, x.rotational.profile, spec.lathe_segments);
        } else {
          x.linear.polygon = completion::simple_polygon(x.linear.polygon);
          c.mesh = completion::extrusion_mesh(x.linear.world_T_profile, x.linear.polygon, x.linear.w_min, x.linear.w_max);
        }
        break;
      }
      case ExtrusionMesh::kPoisson:
        c.mesh = completion::poisson_mesh(thinned(choice.completed, spec.poisson_max_points), spec.poisson, rng.next_u64());
        break;
      case ExtrusionMesh::kNone:
      case ExtrusionMesh::kCount:
        break;
    }
  } catch (const std::exception& e) {
    c.status = Status::kFailed;
    c.reason = std::string("no completion: the ") + choice.kind + " profile cannot be meshed (" + e.what() + ")";
    c.mesh = Mesh{};
  }
  c.times.mesh_ms = clock.elapsed_ms();
}

std::string completion_digest(const Completion& c) {
  Fnv1a h;
  for (const Vec3& v : c.mesh.vertices) h.add(v);
  for (const auto& f : c.mesh.faces) h.add(f.data(), 3 * sizeof(int));
  for (const Vec3& p : c.completed.points) h.add(p);
  for (const Vec3& n : c.completed.normals) h.add(n);
  return h.hex();
}

}  // namespace

std::string view_digest(const View& view) {
  Fnv1a h;
  for (const Vec3& p : view.cloud.points) h.add(p);
  for (const Vec3& n : view.cloud.normals) h.add(n);
  h.add(view.table.normal);
  h.add(view.table.offset);
  return h.hex();
}

RandomStream completion_stream(const View& view, std::uint64_t seed) {
  return RandomStream(StreamKey{seed, "complete", view_digest(view), "-", 0, "completion"});
}

Completion complete(const View& input, const std::optional<Plane>& table, const CompletionSpec& spec) {
  Stopwatch total;
  Completion c;
  c.method = spec.method;
  c.table_known = table.has_value();
  View view = input;
  if (table) view.table = *table;
  c.table = view.table;
  c.observed_points = view.cloud.size();
  c.status = Status::kOk;
  const completion::SuperquadricOptions sq = superquadric_options(view, c.table_known, spec);
  try {
    if (view.cloud.size() < kMinPoints)
      throw std::runtime_error(fmt::format("{} points are too few to complete (at least {} expected)", view.cloud.size(), kMinPoints));
    if (!view.cloud.has_normals()) throw std::runtime_error("the cloud has no normals");
    switch (spec.method) {
      case Method::kSuperquadric:
      case Method::kSuperquadricSymmetry:
        complete_superquadric(view, spec, sq, c);
        break;
      case Method::kExtrusion:
        complete_extrusion(view, c.table_known, spec, c);
        break;
      case Method::kVisibleOnly:
        c.kind = Kind::kVisible;
        c.completed = view.cloud;
        break;
      case Method::kCount:
        throw std::runtime_error("no such method");
    }
  } catch (const std::exception& e) {
    c.status = Status::kFailed;
    c.reason = e.what();
  }
  if (c.status == Status::kFailed) {
    c.kind = Kind::kNone;
    c.mesh = Mesh{};
    c.completed = Cloud{};
    c.family = grasp::GraspFamily{};
  }
  if (c.completed_shape() && c.method != Method::kVisibleOnly) c.free_space = free_space_violation(c, view);
  judge(c, view.cloud, sq, spec.verdict);
  c.times.total_ms = total.elapsed_ms();
  c.digest = completion_digest(c);
  return c;
}

}  // namespace symgrasp::pipeline

// Which extrusion explains a partial cloud: rotational, linear or none, by the share of surface
// normals each fitted model accounts for.
#include <cmath>

#include "completion/extrusion/extrusion.hpp"

namespace symgrasp::completion {

double rotational_explained(const Cloud& cloud, const Line& axis, double tolerance_deg) {
  if (!cloud.has_normals() || cloud.size() == 0) return 0.0;
  const Vec3 d = axis.direction.normalized();
  const double limit = std::sin(tolerance_deg * M_PI / 180.0);
  std::size_t explained = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vec3 radial = (cloud.points[i] - axis.point) - d * d.dot(cloud.points[i] - axis.point);
    if (radial.norm() < 1e-3) { ++explained; continue; }
    // The meridian plane holds the axis and the radial direction; its normal is tangential.
    const Vec3 tangential = d.cross(radial).normalized();
    explained += std::abs(cloud.normals[i].dot(tangential)) <= limit;
  }
  return double(explained) / double(cloud.size());
}

ExtrusionChoice choose_extrusion(const Cloud& cloud, const RotationalOptions& rotational, const LinearOptions& linear,
                                 const ExtrusionChoiceOptions& options, RandomStream& rng) {
  ExtrusionChoice c;
  // Separate substreams: each analysis draws the same numbers whether or not the other runs.
  RandomStream rot_rng = rng.substream(1), lin_rng = rng.substream(2);
  c.rotational = fit_rotational(cloud, rotational, rot_rng);
  c.linear = fit_linear(cloud, linear, lin_rng);
  if (c.rotational.found) c.rotational_score = rotational_explained(cloud, c.rotational.axis, options.tolerance_deg);
  if (c.linear.found) c.linear_score = c.linear.explained;
  if (c.rotational.found && c.rotational_score >= options.min_explained &&
      c.rotational_score >= c.linear_score - options.rotational_margin) {
    c.kind = "rotational";
    c.completed = c.rotational.completed;
  } else if (c.linear.found && c.linear_score >= options.min_explained) {
    c.kind = "linear";
    c.completed = c.linear.completed;
  } else {
    c.kind = "none";
    c.completed = cloud;
  }
  return c;
}

}  // namespace symgrasp::completion

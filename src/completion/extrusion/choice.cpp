// Which extrusion explains a partial cloud: rotational, linear or none, by the share of surface
// normals each fitted model accounts for.
#include <cmath>

#include "completion/extrusion/extrusion.hpp"

namespace symgrasp::completion {

double rotational_explained(const Cloud& cloud, const Line& axis, double tolerance_deg, double cap_deg) {
  if (!cloud.has_normals() || cloud.size() == 0) return 0.0;
  const Vec3 d = axis.direction.normalized();
  const double limit = std::sin(tolerance_deg * kPi / 180.0);
  const double cap_cos = std::cos(cap_deg * kPi / 180.0);
  std::size_t explained = 0, informative = 0, explained_all = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vec3 radial = (cloud.points[i] - axis.point) - d * d.dot(cloud.points[i] - axis.point);
    bool in_meridian = true;
    // The meridian plane holds the axis and the radial direction; its normal is tangential.
    if (radial.norm() >= 1e-3) in_meridian = std::abs(cloud.normals[i].dot(d.cross(radial).normalized())) <= limit;
    explained_all += in_meridian;
    if (cap_deg > 0 && std::abs(cloud.normals[i].normalized().dot(d)) >= cap_cos) continue;  // a cap point
    ++informative;
    explained += in_meridian;
  }
  // A view of caps alone says nothing either way: every point counts then.
  if (informative < std::max<std::size_t>(20, cloud.size() / 20)) return double(explained_all) / double(cloud.size());
  return double(explained) / double(informative);
}

ExtrusionChoice choose_extrusion(const Cloud& cloud, const RotationalOptions& rotational, const LinearOptions& linear,
                                 const ExtrusionChoiceOptions& options, RandomStream& rng) {
  ExtrusionChoice c;
  // Separate substreams: each analysis draws the same numbers whether or not the other runs.
  RandomStream rot_rng = rng.substream(1), lin_rng = rng.substream(2);
  c.rotational = fit_rotational(cloud, rotational, rot_rng);
  c.linear = fit_linear(cloud, linear, lin_rng);
  if (c.rotational.found)
    c.rotational_score = rotational_explained(cloud, c.rotational.axis, options.tolerance_deg);
  if (c.linear.found) c.linear_score = c.linear.explained;
  const bool linear_ok = c.linear.found && c.linear_score >= options.min_explained;
  // The table-normal start helps objects of revolution whose normals leave the axis loose; it
  // must not turn an object that the linear extrusion explains better than the data's own
  // (RANSAC-start) rotational axis into a disc of revolution (a soap bar seen from above).
  if (c.rotational.found && c.rotational.start == "table" && c.rotational.ransac_axis && linear_ok) {
    const double ransac_score =
        rotational_explained(cloud, *c.rotational.ransac_axis, options.tolerance_deg);
    const bool ransac_wins = ransac_score >= options.min_explained && ransac_score >= c.linear_score - options.rotational_margin;
    if (!ransac_wins) {
      c.kind = "linear";
      c.completed = c.linear.completed;
      return c;
    }
  }
  if (c.rotational.found && c.rotational_score >= options.min_explained &&
      c.rotational_score >= c.linear_score - options.rotational_margin) {
    c.kind = "rotational";
    c.completed = c.rotational.completed;
  } else if (linear_ok) {
    c.kind = "linear";
    c.completed = c.linear.completed;
  } else {
    c.kind = "none";
    c.completed = cloud;
  }
  return c;
}

}  // namespace symgrasp::completion

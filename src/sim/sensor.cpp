// Kinect v1 sensor effects on a noiseless render. Sources: Khoshelham & Elberink, "Accuracy and
// resolution of Kinect depth data for indoor mapping applications", Sensors 12(2), 2012 (disparity
// model, σ_z ≈ 1.425e-3 z², 1/8-px disparity resolution); Nguyen, Izadi & Lovell, "Modeling Kinect
// sensor noise for improved 3D reconstruction and tracking", 3DIMPVT 2012 (axial σ_z(z, θ) and
// lateral σ_L(θ)); Handa et al., ICL-NUIM, ICRA 2014 (invalid pixels at depth edges and grazing
// angles); the paper's §V-A ("holes and noise").
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <stdexcept>

#include "sim/sim.hpp"

namespace symgrasp::sim {
namespace {

constexpr double kHalfPi = kPi / 2;

enum class Cause : std::uint8_t { kValid, kNoHit, kShadow, kEdge, kGrazing, kHole, kRange };

}  // namespace

double disparity_depth_step(const NoiseModel& m, const KinectCamera& cam, double z) {
  return z * z / (cam.disparity_focal * cam.baseline) * m.subpixel;
}

std::string NoiseKindToString(NoiseKind kind) {
  switch (kind) {
    case NoiseKind::kDisparity: return "disparity";
    case NoiseKind::kNguyen: return "nguyen";
    case NoiseKind::kNone: return "none";
  }
  return "unknown";
}

bool StringToNoiseKind(const std::string& name, NoiseKind* kind) {
  for (const NoiseKind k : {NoiseKind::kDisparity, NoiseKind::kNguyen, NoiseKind::kNone})
    if (name == NoiseKindToString(k)) {
      *kind = k;
      return true;
    }
  return false;
}

double expected_axial_sigma(const NoiseModel& m, const KinectCamera&, double z, double theta) {
  switch (m.model) {
    case NoiseKind::kNone: return 0.0;
    case NoiseKind::kDisparity: return m.khoshelham_k * z * z;
    case NoiseKind::kNguyen: {
      double s = m.nguyen_axial_a + m.nguyen_axial_b * (z - m.nguyen_axial_z0) * (z - m.nguyen_axial_z0);
      if (theta > kPi / 3) s += m.nguyen_angle_c * theta * theta / (std::sqrt(z) * (kHalfPi - theta) * (kHalfPi - theta));
      return s;
    }
  }
  throw std::invalid_argument("expected_axial_sigma: unknown noise model");
}

double disparity_noise_px(const NoiseModel& m, const KinectCamera& cam) {
  const double fb = cam.disparity_focal * cam.baseline;
  return std::sqrt(std::max(0.0, std::pow(m.khoshelham_k * fb, 2) - m.subpixel * m.subpixel / 12));
}

double disparity_depth(const NoiseModel& m, const KinectCamera& cam, double z, double sigma_px, double g) {
  const double fb = cam.disparity_focal * cam.baseline;
  const double d = fb / z + sigma_px * g;
  const double q = std::round(d / m.subpixel) * m.subpixel;
  return q > 0 ? fb / q : 0.0;
}

double nguyen_theta_cap(const SensorOptions& o) { return std::clamp(o.grazing_max_deg, 0.0, 89.0) * kPi / 180.0; }

double expected_lateral_sigma_px(const NoiseModel& m, double theta) {
  if (m.model != NoiseKind::kNguyen) return 0.0;
  return m.nguyen_lateral_a + m.nguyen_lateral_b * theta / (kHalfPi - theta);
}

namespace {

/// Per-pixel state of one frame (row-major, W × H): each hit's incidence angle and what the
/// sensor effects made of the pixel so far.
struct Pixels {
  int W = 0, H = 0;
  std::vector<float> theta;  ///< rad, between the pixel's ray and the surface normal (0 off the object)
  std::vector<Cause> cause;
};

/// The world point the clean render saw at pixel (u, v).
Vec3 world_point(const KinectCamera& camera, const Render& clean, int u, int v) {
  return Vec3(camera.world_T_camera * camera.intrinsics.back_project(u, v, clean.depth.at(u, v)));
}

/// The incidence angle of every hit pixel (the angle between its ray and the surface normal);
/// hits are kValid, the rest kNoHit.
Pixels incidence_angles(const KinectCamera& camera, const Render& clean) {
  Pixels px;
  px.W = camera.intrinsics.width;
  px.H = camera.intrinsics.height;
  const int W = px.W;
  const std::size_t N = std::size_t(W) * px.H;
  px.theta.assign(N, 0.0f);
  px.cause.assign(N, Cause::kNoHit);
  const Vec3 eye = camera.world_T_camera.translation();
  tbb::parallel_for(0, px.H, [&](int v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = std::size_t(v) * W + u;
      if (clean.object_id.at(u, v) < 0 || !(clean.depth.at(u, v) > 0)) continue;
      const Vec3 to_eye = (eye - world_point(camera, clean, u, v)).normalized();
      const double c = std::clamp(double(clean.normal.at(u, v).cast<double>().dot(to_eye)), -1.0, 1.0);
      px.theta[i] = float(std::acos(std::abs(c)));
      px.cause[i] = Cause::kValid;
    }
  });
  return px;
}

/// Shadows: a ray from each valid hit toward the IR projector; blocked ones are kShadow.
void mark_shadows(const RayCaster& caster, const KinectCamera& camera, const Render& clean, Pixels& px) {
  const int W = px.W;
  std::vector<std::size_t> hits;
  hits.reserve(px.cause.size());
  for (std::size_t i = 0; i < px.cause.size(); ++i)
    if (px.cause[i] == Cause::kValid) hits.push_back(i);
  std::vector<Vec3> from(hits.size()), to(hits.size(), camera.projector_position());
  tbb::parallel_for(std::size_t(0), hits.size(), [&](std::size_t k) {
    from[k] = world_point(camera, clean, int(hits[k] % W), int(hits[k] / W));
  });
  const std::vector<char> blocked = caster.occluded(from, to);
  for (std::size_t k = 0; k < hits.size(); ++k)
    if (blocked[k]) px.cause[hits[k]] = Cause::kShadow;
}

/// Edges: valid pixels at a depth discontinuity of the clean render (a 4-neighbour off the object
/// or more than edge_jump away), both sides of the jump, are kEdge.
void mark_edges(const Render& clean, const SensorOptions& o, Pixels& px) {
  const int W = px.W;
  std::vector<Cause> marked = px.cause;
  tbb::parallel_for(0, px.H, [&](int v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = std::size_t(v) * W + u;
      if (px.cause[i] != Cause::kValid) continue;
      const float z = clean.depth.at(u, v);
      const int nu[4] = {u - 1, u + 1, u, u}, nv[4] = {v, v, v - 1, v + 1};
      for (int k = 0; k < 4; ++k) {
        if (!clean.depth.contains(nu[k], nv[k])) continue;
        const float zn = clean.object_id.at(nu[k], nv[k]) < 0 ? 0.0f : clean.depth.at(nu[k], nv[k]);
        if (zn <= 0 || std::abs(zn - z) > o.edge_jump) { marked[i] = Cause::kEdge; break; }
      }
    }
  });
  px.cause = std::move(marked);
}

/// Grazing: valid pixels seen beyond grazing_max_deg of incidence are kGrazing.
void mark_grazing(const SensorOptions& o, Pixels& px) {
  const float limit = float(o.grazing_max_deg * kPi / 180.0);
  for (std::size_t i = 0; i < px.cause.size(); ++i)
    if (px.cause[i] == Cause::kValid && px.theta[i] > limit) px.cause[i] = Cause::kGrazing;
}

/// The valid pixels' depths with axial (and for "nguyen" lateral) noise, 0 elsewhere; one stream
/// per row, so identical whatever the threads.
Image<float> noisy_depth(const KinectCamera& camera, const Render& clean, const SensorOptions& o, const Pixels& px,
                         const RandomStream& rng) {
  const NoiseModel& m = o.noise;
  const int W = px.W;
  Image<float> depth(W, px.H, 0.0f);
  const double sigma_disparity = disparity_noise_px(m, camera);
  const bool disparity = m.model == NoiseKind::kDisparity, nguyen = m.model == NoiseKind::kNguyen;
  const double theta_cap = nguyen_theta_cap(o);
  tbb::parallel_for(0, px.H, [&](int v) {
    RandomStream row = rng.substream(std::uint64_t(v));
    for (int u = 0; u < W; ++u) {
      const std::size_t i = std::size_t(v) * W + u;
      if (px.cause[i] != Cause::kValid) continue;
      double z = clean.depth.at(u, v);
      if (disparity) {
        z = disparity_depth(m, camera, z, sigma_disparity, row.gaussian());
      } else if (nguyen) {
        const double sl = expected_lateral_sigma_px(m, std::min(double(px.theta[i]), theta_cap));
        const int su = int(std::lround(u + sl * row.gaussian())), sv = int(std::lround(v + sl * row.gaussian()));
        double th = px.theta[i];
        if (clean.depth.contains(su, sv) && px.cause[std::size_t(sv) * W + su] == Cause::kValid) {
          z = clean.depth.at(su, sv);
          th = px.theta[std::size_t(sv) * W + su];
        }
        z += expected_axial_sigma(m, camera, z, std::min(th, theta_cap)) * row.gaussian();
      }
      depth.at(u, v) = float(z);
    }
  });
  return depth;
}

/// Holes: hole_count discs of random centre and radius (px), from their own substream; the valid
/// pixels inside become kHole with depth 0.
void punch_holes(const SensorOptions& o, const RandomStream& rng, Pixels& px, Image<float>& depth) {
  const int W = px.W, H = px.H;
  RandomStream holes = rng.substream(std::uint64_t(1) << 40);
  for (int h = 0; h < o.hole_count; ++h) {
    const double cu = holes.uniform(0, W), cv = holes.uniform(0, H);
    const double r = holes.uniform(o.hole_radius_min, o.hole_radius_max);
    for (int v = std::max(0, int(cv - r)); v <= std::min(H - 1, int(cv + r)); ++v)
      for (int u = std::max(0, int(cu - r)); u <= std::min(W - 1, int(cu + r)); ++u) {
        const std::size_t i = std::size_t(v) * W + u;
        if (px.cause[i] == Cause::kValid && (u - cu) * (u - cu) + (v - cv) * (v - cv) <= r * r) {
          px.cause[i] = Cause::kHole;
          depth.pixels[i] = 0.0f;
        }
      }
  }
}

/// Range: valid depths outside the sensor's range become kRange; every invalid pixel's depth is
/// zeroed, and the frame's counts of each cause are taken.
void apply_range_and_count(const KinectCamera& camera, Pixels& px, SensorFrame& frame) {
  for (std::size_t i = 0; i < px.cause.size(); ++i) {
    float& z = frame.depth.pixels[i];
    Cause& cause = px.cause[i];
    if (cause == Cause::kValid && (z < camera.min_range || z > camera.max_range)) cause = Cause::kRange;
    if (cause != Cause::kValid) z = 0.0f;
    switch (cause) {
      case Cause::kValid: ++frame.valid_pixels; break;
      case Cause::kShadow: ++frame.shadowed; break;
      case Cause::kEdge: ++frame.edge_pixels; break;
      case Cause::kGrazing: ++frame.grazing_pixels; break;
      case Cause::kHole: ++frame.hole_pixels; break;
      case Cause::kRange: ++frame.out_of_range; break;
      case Cause::kNoHit: break;
    }
  }
}

}  // namespace

SensorFrame simulate_frame(const RayCaster& caster, const KinectCamera& camera, const SensorOptions& o,
                           const RandomStream& rng) {
  (void)expected_axial_sigma(o.noise, camera, 1.0, 0.0);  // validates the model name
  SensorFrame frame;
  frame.clean = caster.render(camera.intrinsics, camera.world_T_camera);
  Pixels px = incidence_angles(camera, frame.clean);
  if (o.shadow) mark_shadows(caster, camera, frame.clean, px);
  if (o.edges) mark_edges(frame.clean, o, px);
  if (o.grazing) mark_grazing(o, px);
  frame.depth = noisy_depth(camera, frame.clean, o, px, rng);
  if (o.holes) punch_holes(o, rng, px, frame.depth);
  apply_range_and_count(camera, px, frame);
  return frame;
}

}  // namespace symgrasp::sim

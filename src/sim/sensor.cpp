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

double expected_axial_sigma(const NoiseModel& m, const KinectCamera&, double z, double theta) {
  if (m.model == "none") return 0.0;
  if (m.model == "disparity") return m.khoshelham_k * z * z;
  if (m.model == "nguyen") {
    double s = m.nguyen_axial_a + m.nguyen_axial_b * (z - m.nguyen_axial_z0) * (z - m.nguyen_axial_z0);
    if (theta > kPi / 3) s += m.nguyen_angle_c * theta * theta / (std::sqrt(z) * (kHalfPi - theta) * (kHalfPi - theta));
    return s;
  }
  throw InputError("noise model '" + m.model + "' is not one of disparity, nguyen, none");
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
  if (m.model != "nguyen") return 0.0;
  return m.nguyen_lateral_a + m.nguyen_lateral_b * theta / (kHalfPi - theta);
}

SensorFrame simulate_frame(const RayCaster& caster, const KinectCamera& camera, const SensorOptions& o,
                           const RandomStream& rng) {
  const Intrinsics& K = camera.intrinsics;
  const NoiseModel& m = o.noise;
  (void)expected_axial_sigma(m, camera, 1.0, 0.0);  // validates the model name
  SensorFrame frame;
  frame.clean = caster.render(K, camera.world_T_camera);
  const Render& clean = frame.clean;
  const int W = K.width, H = K.height;
  const Vec3 eye = camera.world_T_camera.translation();

  // Incidence angle of every hit pixel (the angle between its ray and the surface normal).
  const std::size_t N = std::size_t(W) * H;
  std::vector<float> theta(N, 0.0f);
  std::vector<Cause> cause(N, Cause::kNoHit);
  auto world_point = [&](int u, int v) {
    return Vec3(camera.world_T_camera * K.back_project(u, v, clean.depth.at(u, v)));
  };
  tbb::parallel_for(0, H, [&](int v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = std::size_t(v) * W + u;
      if (clean.object_id.at(u, v) < 0 || !(clean.depth.at(u, v) > 0)) continue;
      const Vec3 to_eye = (eye - world_point(u, v)).normalized();
      const double c = std::clamp(double(clean.normal.at(u, v).cast<double>().dot(to_eye)), -1.0, 1.0);
      theta[i] = float(std::acos(std::abs(c)));
      cause[i] = Cause::kValid;
    }
  });

  if (o.shadow) {  // a shadow ray from each hit toward the IR projector
    std::vector<std::size_t> hits;
    hits.reserve(N);
    for (std::size_t i = 0; i < N; ++i)
      if (cause[i] == Cause::kValid) hits.push_back(i);
    std::vector<Vec3> from(hits.size()), to(hits.size(), camera.projector_position());
    tbb::parallel_for(std::size_t(0), hits.size(), [&](std::size_t k) {
      from[k] = world_point(int(hits[k] % W), int(hits[k] / W));
    });
    const std::vector<char> blocked = caster.occluded(from, to);
    for (std::size_t k = 0; k < hits.size(); ++k)
      if (blocked[k]) cause[hits[k]] = Cause::kShadow;
  }
  if (o.edges) {  // depth discontinuities in the clean render, both sides of the jump
    std::vector<Cause> marked = cause;
    tbb::parallel_for(0, H, [&](int v) {
      for (int u = 0; u < W; ++u) {
        const std::size_t i = std::size_t(v) * W + u;
        if (cause[i] != Cause::kValid) continue;
        const float z = clean.depth.at(u, v);
        const int nu[4] = {u - 1, u + 1, u, u}, nv[4] = {v, v, v - 1, v + 1};
        for (int k = 0; k < 4; ++k) {
          if (!clean.depth.contains(nu[k], nv[k])) continue;
          const float zn = clean.object_id.at(nu[k], nv[k]) < 0 ? 0.0f : clean.depth.at(nu[k], nv[k]);
          if (zn <= 0 || std::abs(zn - z) > o.edge_jump) { marked[i] = Cause::kEdge; break; }
        }
      }
    });
    cause = std::move(marked);
  }
  if (o.grazing) {
    const float limit = float(o.grazing_max_deg * kPi / 180.0);
    for (std::size_t i = 0; i < N; ++i)
      if (cause[i] == Cause::kValid && theta[i] > limit) cause[i] = Cause::kGrazing;
  }

  // Axial (and for "nguyen" lateral) noise, one stream per row: identical whatever the threads.
  frame.depth = Image<float>(W, H, 0.0f);
  const double sigma_disparity = disparity_noise_px(m, camera);
  const bool disparity = m.model == "disparity", nguyen = m.model == "nguyen";
  const double theta_cap = nguyen_theta_cap(o);
  tbb::parallel_for(0, H, [&](int v) {
    RandomStream row = rng.substream(std::uint64_t(v));
    for (int u = 0; u < W; ++u) {
      const std::size_t i = std::size_t(v) * W + u;
      if (cause[i] != Cause::kValid) continue;
      double z = clean.depth.at(u, v);
      if (disparity) {
        z = disparity_depth(m, camera, z, sigma_disparity, row.gaussian());
      } else if (nguyen) {
        const double sl = expected_lateral_sigma_px(m, std::min(double(theta[i]), theta_cap));
        const int su = int(std::lround(u + sl * row.gaussian())), sv = int(std::lround(v + sl * row.gaussian()));
        double th = theta[i];
        if (clean.depth.contains(su, sv) && cause[std::size_t(sv) * W + su] == Cause::kValid) {
          z = clean.depth.at(su, sv);
          th = theta[std::size_t(sv) * W + su];
        }
        z += expected_axial_sigma(m, camera, z, std::min(th, theta_cap)) * row.gaussian();
      }
      frame.depth.at(u, v) = float(z);
    }
  });

  if (o.holes) {
    RandomStream holes = rng.substream(std::uint64_t(1) << 40);
    for (int h = 0; h < o.hole_count; ++h) {
      const double cu = holes.uniform(0, W), cv = holes.uniform(0, H);
      const double r = holes.uniform(o.hole_radius_min, o.hole_radius_max);
      for (int v = std::max(0, int(cv - r)); v <= std::min(H - 1, int(cv + r)); ++v)
        for (int u = std::max(0, int(cu - r)); u <= std::min(W - 1, int(cu + r)); ++u) {
          const std::size_t i = std::size_t(v) * W + u;
          if (cause[i] == Cause::kValid && (u - cu) * (u - cu) + (v - cv) * (v - cv) <= r * r) {
            cause[i] = Cause::kHole;
            frame.depth.pixels[i] = 0.0f;
          }
        }
    }
  }
  for (std::size_t i = 0; i < cause.size(); ++i) {
    float& z = frame.depth.pixels[i];
    if (cause[i] == Cause::kValid && (z < camera.min_range || z > camera.max_range)) cause[i] = Cause::kRange;
    if (cause[i] != Cause::kValid) z = 0.0f;
    switch (cause[i]) {
      case Cause::kValid: ++frame.valid_pixels; break;
      case Cause::kShadow: ++frame.shadowed; break;
      case Cause::kEdge: ++frame.edge_pixels; break;
      case Cause::kGrazing: ++frame.grazing_pixels; break;
      case Cause::kHole: ++frame.hole_pixels; break;
      case Cause::kRange: ++frame.out_of_range; break;
      case Cause::kNoHit: break;
    }
  }
  return frame;
}

}  // namespace symgrasp::sim

// The paper's synthetic partial view, `view: cut` (§V-A): "we then cut out a partial point cloud
// representing 30 % of the data and simulated Kinect-like noise by adding holes and noise".
//
// The patch grows over dense area-weighted surface samples rather than over whole faces (a face
// of a low-poly box can hold 15 % of its area): a uniform hash grid links samples closer than
// 2.5 sample spacings whose normals are less than 135° apart, and Dijkstra over that graph from
// the sample facing the view direction takes samples in order of (graph-)geodesic distance. The
// noise is the sensor's (sensor.cpp, Khoshelham & Elberink 2012; Nguyen, Izadi & Lovell 2012),
// applied along each point's ray from a viewpoint `distance` metres along the view direction.
//
// Randomness: the samples, then the view direction, then one 64-bit draw are taken from `rng`
// in that order, whatever the noise model, holes or subsampling (so those settings never change
// the patch). The drawn value keys a root substream; point k of the samples draws its noise from
// root.substream(k), the holes and the subsampling from their own substreams of the root.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "eval/eval.hpp"
#include "sim/sim.hpp"

namespace symgrasp::sim {
namespace {

constexpr double kRadiusInSpacings = 2.5;  ///< graph radius over the sample spacing √(A/N)
/// Two samples are linked only if their normals are less than 135° apart: the patch may turn
/// round a box's 90° edge or a 60° prism's edge, never across a thin wall (opposite normals,
/// dot ≈ −1) nor round a wedge sharper than 45°.
const double kMinNormalDot = -std::sqrt(0.5);
constexpr std::uint64_t kHoleStream = std::uint64_t(1) << 40;   // above any sample index
constexpr std::uint64_t kSubsampleStream = kHoleStream + 1;

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void validate(const Mesh& mesh, const CutOptions& o, const SensorOptions& holes, const KinectCamera& camera) {
  if (mesh.empty()) throw std::invalid_argument("cut_view: expected a mesh with at least one face, got an empty mesh");
  if (!(o.fraction > 0.0 && o.fraction <= 1.0))
    throw std::invalid_argument("cut_view: expected fraction in (0, 1], got " + str(o.fraction));
  if (o.samples == 0) throw std::invalid_argument("cut_view: expected samples > 0, got 0");
  if (!(o.elevation_min_deg >= -90.0 && o.elevation_max_deg <= 90.0))
    throw std::invalid_argument("cut_view: expected elevations within [-90, 90] degrees, got [" +
                                str(o.elevation_min_deg) + ", " + str(o.elevation_max_deg) + "]");
  if (!(o.elevation_min_deg <= o.elevation_max_deg))
    throw std::invalid_argument("cut_view: expected elevation_min_deg <= elevation_max_deg, got " +
                                str(o.elevation_min_deg) + " > " + str(o.elevation_max_deg));
  if (!(o.distance > 0.0 && std::isfinite(o.distance)))
    throw std::invalid_argument("cut_view: expected a finite distance > 0 m, got " + str(o.distance));
  if (!(camera.intrinsics.fx > 0.0))
    throw std::invalid_argument("cut_view: expected camera fx > 0 px, got " + str(camera.intrinsics.fx));
  if (holes.holes) {
    if (holes.hole_count < 0)
      throw std::invalid_argument("cut_view: expected hole_count >= 0, got " + std::to_string(holes.hole_count));
    if (!(holes.hole_radius_min >= 0.0 && holes.hole_radius_min <= holes.hole_radius_max &&
          std::isfinite(holes.hole_radius_max)))
      throw std::invalid_argument("cut_view: expected 0 <= hole_radius_min <= hole_radius_max (px), got [" +
                                  str(holes.hole_radius_min) + ", " + str(holes.hole_radius_max) + "]");
  }
}

/// Uniform hash grid over points with cell size `h`: neighbours within h of a point lie in the
/// 27 cells around its own.
class HashGrid {
 public:
  HashGrid(const std::vector<Vec3>& points, double h) : points_(points), h_(h) {
    origin_ = bounding_box(points).min;
    order_.resize(points.size());
    std::iota(order_.begin(), order_.end(), std::uint32_t(0));
    std::vector<std::uint64_t> keys(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) keys[i] = key(cell(points[i]));
    std::stable_sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
    for (std::size_t k = 0; k < order_.size();) {
      std::size_t e = k;
      while (e < order_.size() && keys[order_[e]] == keys[order_[k]]) ++e;
      cells_.emplace(keys[order_[k]], std::make_pair(std::uint32_t(k), std::uint32_t(e)));
      k = e;
    }
  }

  /// Calls f(j, squared distance) for every point j != i closer than h to point i.
  template <typename F>
  void for_each_neighbour(std::size_t i, F&& f) const {
    const Vec3& p = points_[i];
    const Eigen::Array3i c = cell(p);
    const double h2 = h_ * h_;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Array3i n = c + Eigen::Array3i(dx, dy, dz);
          if ((n < 0).any()) continue;
          const auto it = cells_.find(key(n));
          if (it == cells_.end()) continue;
          for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
            const std::uint32_t j = order_[k];
            if (j == i) continue;
            const double d2 = (points_[j] - p).squaredNorm();
            if (d2 < h2) f(j, d2);
          }
        }
  }

 private:
  Eigen::Array3i cell(const Vec3& p) const {
    return ((p - origin_) / h_).array().floor().cast<int>();
  }
  static std::uint64_t key(const Eigen::Array3i& c) {  // 21 bits per axis
    return (std::uint64_t(std::uint32_t(c.x()) & 0x1FFFFFu)) | (std::uint64_t(std::uint32_t(c.y()) & 0x1FFFFFu) << 21) |
           (std::uint64_t(std::uint32_t(c.z()) & 0x1FFFFFu) << 42);
  }

  const std::vector<Vec3>& points_;
  double h_;
  Vec3 origin_;
  std::vector<std::uint32_t> order_;
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;
};

/// Sample indices of the patch in the order Dijkstra settles them, seed first, at most `target`.
std::vector<std::uint32_t> grow_patch(const Cloud& samples, std::size_t seed, double radius, std::size_t target) {
  const HashGrid grid(samples.points, radius);
  const std::size_t n = samples.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<char> settled(n, 0);
  using Item = std::pair<double, std::uint32_t>;  // ties broken by index: deterministic order
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  std::vector<std::uint32_t> patch;
  patch.reserve(target);
  dist[seed] = 0.0;
  queue.emplace(0.0, std::uint32_t(seed));
  while (!queue.empty() && patch.size() < target) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (settled[i]) continue;
    settled[i] = 1;
    patch.push_back(i);
    const Vec3& ni = samples.normals[i];
    grid.for_each_neighbour(i, [&](std::uint32_t j, double d2) {
      if (settled[j] || ni.dot(samples.normals[j]) <= kMinNormalDot) return;
      const double nd = d + std::sqrt(d2);
      if (nd < dist[j]) {
        dist[j] = nd;
        queue.emplace(nd, j);
      }
    });
  }
  return patch;
}

/// The view direction: azimuth uniform in [0, 2π), then elevation uniform in the configured range.
Vec3 view_direction(const CutOptions& options, RandomStream& rng) {
  const double azimuth = rng.uniform(0.0, 2.0 * kPi);
  const double elevation = rng.uniform(options.elevation_min_deg, options.elevation_max_deg) * kPi / 180.0;
  return Vec3(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
}

/// The seed of the patch: the sample farthest along d from c (lowest index on ties).
std::size_t facing_sample(const Cloud& samples, const Vec3& c, const Vec3& d) {
  std::size_t seed = 0;
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double h = (samples.points[i] - c).dot(d);
    if (h > best) { best = h; seed = i; }
  }
  return seed;
}

/// The patch's points after the noise, with their noisy depths along the viewing axis (m).
struct NoisyPatch {
  std::vector<Vec3> points;
  std::vector<double> depths;
};

/// Step 4: noise along each patch point's ray from `eye`, at its depth and incidence angle; point
/// k draws from root.substream(k); points the noise puts behind the sensor give no return.
NoisyPatch noisy_patch(const Cloud& samples, const std::vector<std::uint32_t>& patch, const Vec3& eye, const Vec3& d,
                       const NoiseModel& noise, const SensorOptions& holes, const KinectCamera& camera,
                       const RandomStream& root) {
  const double sigma_disparity = disparity_noise_px(noise, camera);
  const double theta_cap = nguyen_theta_cap(holes);  // faces edge-on to the view stay finite
  NoisyPatch out;
  out.points.reserve(patch.size());
  out.depths.reserve(patch.size());
  for (const std::uint32_t k : patch) {
    const Vec3& p = samples.points[k];
    if (noise.model == NoiseKind::kNone) {  // the sample itself, exactly (no round trip through the ray)
      out.points.push_back(p);
      out.depths.push_back(-(p - eye).dot(d));
      continue;
    }
    const Vec3 ray = p - eye;
    const double length = ray.norm();
    const Vec3 u = ray / length;
    const double z = -ray.dot(d);  // depth along the viewing axis (the camera looks along −d)
    double z_noisy = z;
    Vec3 lateral = Vec3::Zero();
    if (noise.model == NoiseKind::kDisparity) {
      RandomStream s = root.substream(k);
      z_noisy = disparity_depth(noise, camera, z, sigma_disparity, s.gaussian());
      if (!(z_noisy > 0)) continue;  // no return
    } else if (noise.model == NoiseKind::kNguyen) {
      RandomStream s = root.substream(k);
      const double theta = std::min(std::acos(std::min(1.0, std::abs(samples.normals[k].dot(u)))), theta_cap);
      z_noisy = z + expected_axial_sigma(noise, camera, z, theta) * s.gaussian();
      const double sigma_m = expected_lateral_sigma_px(noise, theta) * z / camera.intrinsics.fx;
      const auto [e1, e2] = perpendicular_basis_from_smallest_axis(u);
      const double g1 = s.gaussian(), g2 = s.gaussian();
      lateral = sigma_m * (g1 * e1 + g2 * e2);
      if (!(z_noisy > 0)) continue;  // behind the sensor: no return
    }
    out.points.push_back(eye + u * (length * z_noisy / z) + lateral);
    out.depths.push_back(z_noisy);
  }
  return out;
}

/// Step 5, holes after the noise: blobs centred on random patch points, radius in pixels at the
/// centre's depth, everything within that 3-D distance removed (counted in `removed`).
/// \return the indices of the points kept, in patch order.
std::vector<std::size_t> punch_holes(const NoisyPatch& patch, const SensorOptions& holes, const KinectCamera& camera,
                                     const RandomStream& root, std::size_t& removed) {
  const std::vector<Vec3>& points = patch.points;
  std::vector<char> keep(points.size(), 1);
  if (holes.holes && !points.empty()) {
    RandomStream s = root.substream(kHoleStream);
    for (int h = 0; h < holes.hole_count; ++h) {
      const std::size_t centre = std::size_t(s.uniform_int(points.size()));
      const double r_px = s.uniform(holes.hole_radius_min, holes.hole_radius_max);
      const double r = r_px * patch.depths[centre] / camera.intrinsics.fx;
      const Vec3 q = points[centre];
      for (std::size_t i = 0; i < points.size(); ++i)
        if (keep[i] && (points[i] - q).squaredNorm() <= r * r) {
          keep[i] = 0;
          ++removed;
        }
    }
  }
  std::vector<std::size_t> kept;
  kept.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (keep[i]) kept.push_back(i);
  return kept;
}

/// Step 6: a uniform subsample of `count` of `kept` without replacement (partial Fisher–Yates),
/// patch order kept; nothing when count is 0 or not below the size.
void subsample(std::vector<std::size_t>& kept, std::size_t count, const RandomStream& root) {
  if (count == 0 || count >= kept.size()) return;
  RandomStream s = root.substream(kSubsampleStream);
  for (std::size_t i = 0; i < count; ++i) std::swap(kept[i], kept[i + std::size_t(s.uniform_int(kept.size() - i))]);
  kept.resize(count);
  std::sort(kept.begin(), kept.end());
}

}  // namespace

CutView cut_view(const Mesh& mesh, const CutOptions& options, const NoiseModel& noise, const SensorOptions& holes,
                 const KinectCamera& camera, RandomStream& rng) {
  validate(mesh, options, holes, camera);
  const Box3 box = bounding_box(mesh.vertices);
  const Vec3 c = box.center();
  const double reach = 0.5 * box.extents().norm();
  if (!(options.distance > reach))
    throw std::invalid_argument("cut_view: expected a distance beyond the object's bounding sphere (> " + str(reach) +
                                " m) so that every point lies in front of the viewpoint, got " + str(options.distance));

  // 1. Samples, then the view direction, then the key of the per-call root substream.
  const Cloud samples = eval::sample_surface(mesh, options.samples, rng);
  const std::size_t n = samples.size();
  CutView view;
  view.direction = view_direction(options, rng);
  const RandomStream root = rng.substream(rng.next_u64());
  const Vec3& d = view.direction;
  view.viewpoint = c + options.distance * d;

  // 2. The seed faces the view; 3. one connected patch of round(fraction · N) samples grows from it
  // (fewer if the component runs out).
  const std::size_t seed = facing_sample(samples, c, d);
  view.seed = samples.points[seed];
  const double spacing = std::sqrt(surface_area(mesh) / double(n));
  const std::size_t target = std::max<std::size_t>(1, std::size_t(std::llround(options.fraction * double(n))));
  const std::vector<std::uint32_t> patch = grow_patch(samples, seed, kRadiusInSpacings * spacing, target);
  view.patch_samples = patch.size();
  view.area_fraction = double(patch.size()) / double(n);

  // 4. Noise; 5. holes; 6. subsampling.
  const NoisyPatch noisy = noisy_patch(samples, patch, view.viewpoint, d, noise, holes, camera, root);
  std::vector<std::size_t> kept = punch_holes(noisy, holes, camera, root, view.hole_samples);
  subsample(kept, options.output_points, root);
  view.cloud.points.reserve(kept.size());
  for (const std::size_t i : kept) view.cloud.points.push_back(noisy.points[i]);
  return view;
}

}  // namespace symgrasp::sim

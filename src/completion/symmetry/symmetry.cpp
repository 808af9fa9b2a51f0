// Mirror-symmetry plane search (Bohg et al., ICRA 2011, as implemented by the authors of the
// ICRA 2015 paper), with a sub-grid refinement of our own. See symmetry.hpp for the method.
#include "completion/symmetry/symmetry.hpp"

#include "completion/symmetry/symmetry_search.hpp"

#include <Eigen/Eigenvalues>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace symgrasp::completion {
namespace {

using symmetry_search::Candidate;
using symmetry_search::Frame;
using symmetry_search::Score;

/// δ1 contribution of a mirrored point behind the camera, or of any point when the mask is empty.
constexpr double kFarPx = 1e4;
/// The distance transform is computed on the mask's bounding box grown by this many pixels.
constexpr int kRoiMarginPx = 64;

void check_options(const SymmetryOptions& o) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("SymmetryOptions: " + what);
  };
  if (o.headings < 1) fail("headings must be >= 1");
  if (o.offsets < 1) fail("offsets must be >= 1");
  if (!(o.heading_range_deg >= 0.0 && o.heading_range_deg <= 90.0))
    fail("heading_range_deg must be in [0, 90]");
  if (!(o.offset_step > 0.0)) fail("offset_step must be > 0");
  if (!(o.reject_delta1_px > 0.0)) fail("reject_delta1_px must be > 0");
  if (!(o.reject_delta2 > 0.0)) fail("reject_delta2 must be > 0");
  if (!(o.accept_delta1_px > 0.0)) fail("accept_delta1_px must be > 0");
  if (!(o.refine_heading_step_deg > 0.0)) fail("refine_heading_step_deg must be > 0");
  if (!(o.refine_offset_step > 0.0)) fail("refine_offset_step must be > 0");
  if (o.refine_halvings < 0) fail("refine_halvings must be >= 0");
  if (o.refine_max_evaluations < 0) fail("refine_max_evaluations must be >= 0");
  if (!(o.front_tolerance >= 0.0)) fail("front_tolerance must be >= 0");
  if (o.splat_radius_px < 0) fail("splat_radius_px must be >= 0");
  if (o.unknown_margin_px < 0 || o.unknown_margin_px > 64) fail("unknown_margin_px must be in [0, 64]");
  if (!(o.unknown_weight >= 0.0 && o.unknown_weight <= 1.0)) fail("unknown_weight must be in [0, 1]");
}

void check_intrinsics(const Intrinsics& K, const char* who) {
  if (K.width <= 0 || K.height <= 0 || !(K.fx > 0.0) || !(K.fy > 0.0))
    throw std::invalid_argument(std::string(who) + ": intrinsics need a positive size and focal length");
}

inline int nearest_pixel(double x) { return static_cast<int>(std::floor(x + 0.5)); }

/// The observation a mirrored cloud is checked against: the cloud in the camera frame, the depth
/// image, the mask and the mask's distance transform over a region of interest.
class Scorer {
 public:
  /// `unknown_margin_px` > 0: pixels with no valid depth within that distance of the mask are
  /// "unknown" (neither mask nor free space); a mirrored point on one adds `unknown_weight` times
  /// its distance to the mask to the energy. `view` must outlive the Scorer (its images are not
  /// copied).
  Scorer(const View& view, int unknown_margin_px, double unknown_weight)
      : K_(view.intrinsics),
        depth_(view.depth),
        mask_(view.mask),
        world_T_camera_(view.world_T_camera),
        unknown_weight_(unknown_weight) {
    camera_T_world_ = view.world_T_camera.inverse();
    points_.reserve(view.cloud.size());
    for (const Vec3& p : view.cloud.points) points_.push_back(camera_T_world_ * p);
    // Region of interest: the mask's bounding box grown by a margin, clipped to the image.
    int u0 = K_.width, v0 = K_.height, u1 = -1, v1 = -1;
    for (int v = 0; v < K_.height; ++v)
      for (int u = 0; u < K_.width; ++u)
        if (mask_.at(u, v)) u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    if (u1 < 0) return;  // empty mask: every point is kFarPx off it
    const int margin = std::max(kRoiMarginPx, 2 * unknown_margin_px + 2);
    roi_u0_ = std::max(0, u0 - margin);
    roi_v0_ = std::max(0, v0 - margin);
    roi_w_ = std::min(K_.width - 1, u1 + margin) - roi_u0_ + 1;
    roi_h_ = std::min(K_.height - 1, v1 + margin) - roi_v0_ + 1;
    label_ = cv::Mat(roi_h_, roi_w_, CV_8U);
    cv::Mat free_space(roi_h_, roi_w_, CV_8U);  // 0 on the mask, 255 elsewhere
    for (int v = 0; v < roi_h_; ++v)
      for (int u = 0; u < roi_w_; ++u) {
        const bool m = mask_.at(u + roi_u0_, v + roi_v0_) != 0;
        label_.at<std::uint8_t>(v, u) = m ? kMask : kFree;
        free_space.at<std::uint8_t>(v, u) = m ? 0 : 255;
      }
    cv::distanceTransform(free_space, dt_, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    if (unknown_margin_px <= 0) return;
    bool any_unknown = false;
    for (int v = 0; v < roi_h_; ++v)
      for (int u = 0; u < roi_w_; ++u)
        if (label_.at<std::uint8_t>(v, u) == kFree && dt_.at<float>(v, u) <= unknown_margin_px &&
            measured(u + roi_u0_, v + roi_v0_) == 0.0) {
          label_.at<std::uint8_t>(v, u) = kUnknown;
          free_space.at<std::uint8_t>(v, u) = 0;
          any_unknown = true;
        }
    // Off-mask distances are then measured to the nearest pixel that may be the object.
    if (any_unknown) {
      dt_mask_ = dt_.clone();
      cv::distanceTransform(free_space, dt_, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    }
  }

  /// Camera-frame plane of a world plane: n_c = Rᵀ n, d_c = n·t + d.
  void to_camera(const Plane& world, Vec3& n_c, double& d_c) const {
    n_c = world_T_camera_.linear().transpose() * world.normal;
    d_c = world.normal.dot(world_T_camera_.translation()) + world.offset;
  }

  /// Pixel distance of an off-mask pixel to the mask (see symmetry.hpp for out-of-image pixels).
  double off_mask_distance(int iu, int iv) const {
    if (roi_w_ == 0) return kFarPx;
    const int cu = std::clamp(iu - roi_u0_, 0, roi_w_ - 1);
    const int cv_ = std::clamp(iv - roi_v0_, 0, roi_h_ - 1);
    double d = dt_.at<float>(cv_, cu);
    const int du = iu - roi_u0_ - cu, dv = iv - roi_v0_ - cv_;
    if (du != 0 || dv != 0) d += std::sqrt(double(du) * du + double(dv) * dv);
    return d;
  }

  /// kMask, kUnknown or kFree (anything outside the region of interest is free).
  int label_at(int iu, int iv) const {
    const int u = iu - roi_u0_, v = iv - roi_v0_;
    if (u < 0 || v < 0 || u >= roi_w_ || v >= roi_h_) return kFree;
    return label_.at<std::uint8_t>(v, u);
  }

  /// Measured depth at an in-image pixel, or 0 where it is invalid.
  double measured(int iu, int iv) const {
    const double D = depth_.at(iu, iv);
    return (std::isfinite(D) && D > 0.0) ? D : 0.0;
  }

  Score score(const Plane& world_plane) const {
    Vec3 n;
    double d;
    to_camera(world_plane, n, d);
    double sum_dt = 0.0, sum_front = 0.0, sum_front_px = 0.0, sum_unknown = 0.0;
    std::size_t n_off = 0, n_in = 0, n_front = 0;
    for (const Vec3& p : points_) {
      const Vec3 q = p - 2.0 * (n.dot(p) + d) * n;
      if (!(q.z() > 1e-9)) {
        sum_dt += kFarPx;
        ++n_off;
        continue;
      }
      const double iz = 1.0 / q.z();
      const int iu = nearest_pixel(K_.fx * q.x() * iz + K_.cx);
      const int iv = nearest_pixel(K_.fy * q.y() * iz + K_.cy);
      const int label = label_at(iu, iv);
      if (label == kUnknown) {  // no return next to the object: no evidence for δ1 or δ2
        sum_unknown += dt_mask_.at<float>(iv - roi_v0_, iu - roi_u0_);
        continue;
      }
      if (label == kMask) {
        const double D = measured(iu, iv);
        if (D > 0.0) {
          ++n_in;
          const double front = D - q.z();
          if (front > 0.0) {
            ++n_front;
            sum_front += front;
            sum_front_px += front * K_.fx * iz;
          }
        }
      } else {
        sum_dt += off_mask_distance(iu, iv);
        ++n_off;
      }
    }
    Score s;
    s.delta1 = n_off ? sum_dt / double(n_off) : 0.0;
    s.delta2 = n_in ? sum_front / double(n_in) : 0.0;
    s.energy = points_.empty() ? 0.0 : 
                      (sum_dt + sum_front_px + unknown_weight_ * sum_unknown) / double(points_.size());
    s.off_mask = int(n_off);
    s.in_mask = int(n_in);
    s.in_front = int(n_front);
    return s;
  }

  /// Whether mirrored world point q lies more than `tolerance` in front of a valid measured depth.
  bool in_front(const Vec3& q_world, double tolerance) const {
    const Vec3 q = camera_T_world_ * q_world;
    if (!(q.z() > 1e-9)) return false;
    const int iu = nearest_pixel(K_.fx * q.x() / q.z() + K_.cx);
    const int iv = nearest_pixel(K_.fy * q.y() / q.z() + K_.cy);
    if (iu < 0 || iv < 0 || iu >= K_.width || iv >= K_.height) return false;
    const double D = measured(iu, iv);
    return D > 0.0 && D - q.z() > tolerance;
  }

 private:
  Intrinsics K_;
  const Image<float>& depth_;
  const Image<std::uint8_t>& mask_;
  Pose world_T_camera_, camera_T_world_;
  double unknown_weight_ = 0.0;
  std::vector<Vec3> points_;
  int roi_u0_ = 0, roi_v0_ = 0, roi_w_ = 0, roi_h_ = 0;
  cv::Mat label_;    // kMask / kUnknown / kFree over the region of interest
  cv::Mat dt_;       // distance (px) to the nearest kMask or kUnknown pixel
  cv::Mat dt_mask_;  // distance (px) to the nearest kMask pixel (when there are kUnknown pixels)
  static constexpr std::uint8_t kFree = 0, kMask = 1, kUnknown = 2;
};

/// `input` itself when it has an image (checked), else `storage` filled with a virtual one.
const View& prepared_view(const View& input, const SymmetryOptions& options, View& storage) {
  const bool has_image = input.has_image();
  if (!has_image) storage = with_virtual_image(input, options.virtual_image, options.splat_radius_px);
  const View& view = has_image ? input : storage;
  check_intrinsics(view.intrinsics, "find_symmetry");
  const std::size_t pixels = std::size_t(view.intrinsics.width) * std::size_t(view.intrinsics.height);
  if (view.depth.width != view.intrinsics.width || view.depth.height != view.intrinsics.height ||
      view.depth.pixels.size() != pixels || view.mask.width != view.intrinsics.width ||
      view.mask.height != view.intrinsics.height || view.mask.pixels.size() != pixels)
    throw std::invalid_argument("find_symmetry: depth and mask must both be " +
                                std::to_string(view.intrinsics.width) + "x" +
                                std::to_string(view.intrinsics.height) + " (the intrinsics' size)");
  return view;
}

}  // namespace

PlaneScore score_plane(const View& input, const Plane& plane, const SymmetryOptions& options) {
  check_options(options);
  View storage;
  const View& view = prepared_view(input, options, storage);
  const Scorer scorer(view, input.has_image() ? options.unknown_margin_px : 0,
                      options.unknown_weight);
  Plane p = plane;
  const double norm = p.normal.norm();
  if (!(norm > 0.0)) throw std::invalid_argument("score_plane: the plane's normal must be non-zero");
  // A unit normal to rounding (the search's planes) is scored as given, bit for bit as the search
  // scored it; dividing by a norm of 1 - 1e-16 moves the last bits.
  if (std::abs(norm - 1.0) > 1e-12) {
    p.normal /= norm;
    p.offset /= norm;
  }
  const Score s = scorer.score(p);
  PlaneScore out;
  out.delta1_px = s.delta1;
  out.delta2 = s.delta2;
  out.energy_px = s.energy;
  out.off_mask = s.off_mask;
  out.in_mask = s.in_mask;
  out.in_front = s.in_front;
  return out;
}

View with_virtual_image(const View& view, const Intrinsics& K, int splat_radius_px) {
  if (splat_radius_px < 0) throw std::invalid_argument("with_virtual_image: splat_radius_px must be >= 0");
  check_intrinsics(K, "with_virtual_image");
  View out = view;
  out.intrinsics = K;
  out.depth = Image<float>(K.width, K.height, 0.0f);
  out.mask = Image<std::uint8_t>(K.width, K.height, 0);
  const Pose camera_T_world = view.world_T_camera.inverse();
  const int r = splat_radius_px;
  for (const Vec3& p : view.cloud.points) {
    const Vec3 q = camera_T_world * p;
    if (!(q.z() > 1e-9)) continue;
    const Vec2 uv = K.project(q);
    if (!uv.allFinite()) continue;
    const int iu = nearest_pixel(uv.x()), iv = nearest_pixel(uv.y());
    if (iu < -r || iv < -r || iu >= K.width + r || iv >= K.height + r) continue;
    const float z = static_cast<float>(q.z());
    for (int dv = -r; dv <= r; ++dv)
      for (int du = -r; du <= r; ++du) {
        if (du * du + dv * dv > r * r) continue;
        const int u = iu + du, v = iv + dv;
        if (!out.depth.contains(u, v)) continue;
        float& D = out.depth.at(u, v);
        if (D == 0.0f || z < D) D = z;
      }
  }
  for (std::size_t i = 0; i < out.depth.pixels.size(); ++i)
    if (out.depth.pixels[i] > 0.0f) out.mask.pixels[i] = 255;
  return out;
}

namespace symmetry_search {

bool better(const Score& a, const Score& b, const SymmetryOptions& o) {
  const bool ra = a.rejected(o), rb = b.rejected(o);
  if (ra != rb) return !ra;
  if (ra) {
    if (a.badness(o) != b.badness(o)) return a.badness(o) < b.badness(o);
    return a.delta1 < b.delta1;
  }
  const bool aa = a.accepted(o), ab = b.accepted(o);
  if (aa != ab) return aa;
  if (aa) {
    if (a.delta2 != b.delta2) return a.delta2 < b.delta2;
    return a.delta1 < b.delta1;
  }
  return a.delta1 < b.delta1;
}

Frame initial_frame(const View& view) {
  Frame f;
  f.up = view.table.normal.normalized();
  const double d_table = view.table.offset / view.table.normal.norm();
  const Vec3 e1 = f.up.unitOrthogonal();
  const Vec3 e2 = f.up.cross(e1);
  // PCA of the cloud's projection onto the table, in (e1, e2) coordinates.
  Vec2 mean = Vec2::Zero();
  for (const Vec3& p : view.cloud.points) mean += Vec2(p.dot(e1), p.dot(e2));
  mean /= double(view.cloud.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Vec3& p : view.cloud.points) {
    const Vec2 q = Vec2(p.dot(e1), p.dot(e2)) - mean;
    cov += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Vec2 minor2 = eig.eigenvectors().col(0), major2 = eig.eigenvectors().col(1);
  const Vec3 minor_axis = (minor2.x() * e1 + minor2.y() * e2).normalized();
  const Vec3 major_axis = (major2.x() * e1 + major2.y() * e2).normalized();
  f.c = mean.x() * e1 + mean.y() * e2 - d_table * f.up;  // on the table plane
  // Horizontal viewing ray from the viewpoint to c.
  Vec3 ray = f.c - view.viewpoint();
  ray -= ray.dot(f.up) * f.up;
  if (ray.norm() > 1e-9) {
    ray.normalize();
    // The symmetry line is the axis most perpendicular to the ray; the normal is the other one.
    f.n0 = std::abs(major_axis.dot(ray)) > std::abs(minor_axis.dot(ray)) ? major_axis : minor_axis;
    if (f.n0.dot(ray) < 0.0) f.n0 = -f.n0;
  } else {
    // Camera straight above c: the plane contains the major axis. Sign: deterministic.
    f.n0 = minor_axis;
    int k = 0;
    f.n0.cwiseAbs().maxCoeff(&k);
    if (f.n0[k] < 0.0) f.n0 = -f.n0;
  }
  f.side = f.up.cross(f.n0);
  return f;
}

Candidate grid_search(const Frame& frame, const SymmetryOptions& options, const PlaneScorer& score) {
  const double range = options.heading_range_deg * kPi / 180.0;
  const double heading_step = options.headings > 1 ? 2.0 * range / double(options.headings - 1) : 0.0;
  Candidate best;
  bool have_best = false;
  for (int i = 0; i < options.headings; ++i) {
    const double theta = options.headings > 1 ? -range + i * heading_step : 0.0;
    for (int j = 0; j < options.offsets; ++j) {
      const double offset = j * options.offset_step;
      const Score s = score(frame.plane(theta, offset));
      if (!have_best || better(s, best.score, options)) {
        best.score = s;
        best.theta = theta;
        best.offset = offset;
        have_best = true;
      }
    }
  }
  return best;
}

Candidate refine_candidate(const Frame& frame, const SymmetryOptions& options, const PlaneScorer& score,
                           Candidate start) {
  const double range = options.heading_range_deg * kPi / 180.0;
  Candidate best = start;
  const bool keep_accepted = best.score.accepted(options);
  const double offset_lo = -options.offset_step;
  const double offset_hi = options.offsets * options.offset_step;
  double h_theta = options.refine_heading_step_deg * kPi / 180.0;
  double h_offset = options.refine_offset_step;
  int halvings = 0, evaluations = 0;
  static constexpr std::array<std::array<int, 2>, 8> kNeighbours{
      {{-1, 0}, {1, 0}, {0, -1}, {0, 1}, {-1, -1}, {-1, 1}, {1, -1}, {1, 1}}};
  while (evaluations < options.refine_max_evaluations) {
    bool moved = false;
    Candidate next = best;
    for (const auto& k : kNeighbours) {
      if (evaluations >= options.refine_max_evaluations) break;
      const double theta = best.theta + k[0] * h_theta;
      const double offset = best.offset + k[1] * h_offset;
      if (theta < -range - 1e-12 || theta > range + 1e-12 || offset < offset_lo - 1e-12 ||
          offset > offset_hi + 1e-12)
        continue;
      const Score s = score(frame.plane(theta, offset));
      ++evaluations;
      if (s.rejected(options) || (keep_accepted && !s.accepted(options))) continue;
      if (s.energy < next.score.energy) {
        next.score = s;
        next.theta = theta;
        next.offset = offset;
        moved = true;
      }
    }
    if (moved) {
      best = next;
    } else {
      if (halvings >= options.refine_halvings) break;
      h_theta *= 0.5;
      h_offset *= 0.5;
      ++halvings;
    }
  }
  return best;
}

Cloud mirror_cloud(const Cloud& cloud, const Plane& plane, const InFront& in_front) {
  Cloud mirrored;
  const Vec3 n = plane.normal;
  const bool normals = cloud.has_normals();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vec3& p = cloud.points[i];
    const Vec3 q = p - 2.0 * plane.signed_distance(p) * n;
    if (in_front(q)) continue;
    mirrored.points.push_back(q);
    if (normals) {
      const Vec3& m = cloud.normals[i];
      mirrored.normals.push_back(m - 2.0 * n.dot(m) * n);
    }
  }
  return mirrored;
}

}  // namespace symmetry_search

SymmetryResult find_symmetry(const View& input, const SymmetryOptions& options) {
  const Stopwatch watch;
  check_options(options);
  SymmetryResult result;
  if (input.cloud.points.empty()) {
    result.elapsed_ms = watch.elapsed_ms();
    return result;
  }
  if (!(input.table.normal.norm() > 0.0) || !input.table.normal.allFinite())
    throw std::invalid_argument("find_symmetry: the view's table normal must be non-zero");

  View virtual_view;
  const View& view = prepared_view(input, options, virtual_view);
  const Scorer scorer(view, input.has_image() ? options.unknown_margin_px : 0,
                      options.unknown_weight);
  const symmetry_search::PlaneScorer score = [&](const Plane& plane) {
    ++result.candidates;
    return scorer.score(plane);
  };
  const Frame frame = symmetry_search::initial_frame(view);

  Candidate best = symmetry_search::grid_search(frame, options, score);
  result.initial_plane = frame.plane(0.0, 0.0);
  result.grid_plane = frame.plane(best.theta, best.offset);
  result.grid_delta1_px = best.score.delta1;
  result.grid_delta2 = best.score.delta2;
  result.found = !best.score.rejected(options);
  if (options.refine && result.found) best = symmetry_search::refine_candidate(frame, options, score, best);
  result.plane = frame.plane(best.theta, best.offset);
  result.delta1_px = best.score.delta1;
  result.delta2 = best.score.delta2;

  result.mirrored = symmetry_search::mirror_cloud(
      input.cloud, result.plane, [&](const Vec3& q) { return scorer.in_front(q, options.front_tolerance); });
  result.completed = input.cloud;
  result.completed.points.insert(result.completed.points.end(), result.mirrored.points.begin(),
                                 result.mirrored.points.end());
  if (input.cloud.has_normals())
    result.completed.normals.insert(result.completed.normals.end(), result.mirrored.normals.begin(),
                                    result.mirrored.normals.end());
  else
    result.completed.normals.clear();
  result.elapsed_ms = watch.elapsed_ms();
  return result;
}

}  // namespace symgrasp::completion

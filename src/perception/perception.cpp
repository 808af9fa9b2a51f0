// Perception without PCL headers: back-projection, the perceive pipeline and view_from_cloud.
// The PCL steps are in pcl_backend.cpp.
#include "perception/perception.hpp"
#include "perception/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

namespace symgrasp::perception {
namespace {

void check_options(const PerceptionOptions& o) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("PerceptionOptions: " + what);
  };
  if (!(o.table_inlier_threshold > 0.0)) fail("table_inlier_threshold must be > 0");
  if (o.table_max_iterations < 1) fail("table_max_iterations must be >= 1");
  if (!(o.object_min_height <= o.object_max_height))
    fail("object_min_height must be <= object_max_height");
  if (!(o.cluster_tolerance > 0.0)) fail("cluster_tolerance must be > 0");
  if (o.cluster_min_points < 1 || o.cluster_max_points < o.cluster_min_points)
    fail("need 1 <= cluster_min_points <= cluster_max_points");
  if (o.normal_neighbours != kNeighboursFromCloud && o.normal_neighbours < 3)
    fail("normal_neighbours must be 0 (from the cloud) or >= 3");
  if (!(o.voxel_size >= 0.0)) fail("voxel_size must be >= 0");
  if (!(o.min_depth <= o.max_depth)) fail("min_depth must be <= max_depth");
}

}  // namespace

Cloud back_project(const Image<float>& depth, const Intrinsics& K, const Pose& world_T_camera,
                   double min_depth, double max_depth, std::vector<int>* pixel_index) {
  if (depth.width != K.width || depth.height != K.height ||
      depth.pixels.size() != std::size_t(depth.width) * std::size_t(depth.height))
    throw std::invalid_argument("back_project: depth image is " + std::to_string(depth.width) + "x" +
                                std::to_string(depth.height) + " but the intrinsics are " +
                                std::to_string(K.width) + "x" + std::to_string(K.height));
  Cloud cloud;
  if (pixel_index) pixel_index->clear();
  const auto valid = [&](float z) { return std::isfinite(z) && z > 0.0f && double(z) >= min_depth && double(z) <= max_depth; };
  const std::size_t count = std::size_t(std::count_if(depth.pixels.begin(), depth.pixels.end(), valid));
  cloud.points.resize(count);
  if (pixel_index) pixel_index->resize(count);
  const Eigen::Matrix3d R = world_T_camera.linear();
  const Vec3 t = world_T_camera.translation();
  std::size_t n = 0;
  for (int v = 0; v < depth.height; ++v) {
    const float* row = depth.pixels.data() + std::size_t(v) * std::size_t(depth.width);
    const double y = (v - K.cy) / K.fy;
    for (int u = 0; u < depth.width; ++u) {
      const float zf = row[u];
      if (!valid(zf)) continue;
      const double z = zf;
      cloud.points[n] = R * Vec3((u - K.cx) / K.fx * z, y * z, z) + t;
      if (pixel_index) (*pixel_index)[n] = v * depth.width + u;
      ++n;
    }
  }
  return cloud;
}

Perception perceive(const Image<float>& depth, const Intrinsics& K, const Pose& world_T_camera,
                    const PerceptionOptions& options) {
  check_options(options);
  std::vector<int> pixel_of_point;
  const Cloud all = back_project(depth, K, world_T_camera, options.min_depth, options.max_depth,
                                 &pixel_of_point);
  Perception result;
  result.valid_pixels = all.size();
  result.table = fit_table_plane(all.points, options);
  // The table's normal faces the camera: "up" in a world frame whose camera looks down on the
  // table, and also in the camera frame of a real capture (where +z is the optical axis).
  if (result.table.plane.signed_distance(world_T_camera.translation()) < 0.0) {
    result.table.plane.normal = -result.table.plane.normal;
    result.table.plane.offset = -result.table.plane.offset;
  }
  const Plane& table = result.table.plane;

  // Object points: from object_min_height above the plane (a few mm, not 1 cm, which would clip every object's bottom).
  std::vector<Vec3> above;
  std::vector<int> above_pixel;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const double h = table.signed_distance(all.points[i]);
    if (h >= options.object_min_height && h <= options.object_max_height) {
      above.push_back(all.points[i]);
      above_pixel.push_back(pixel_of_point[i]);
    }
  }
  result.above_table_points = above.size();

  const Vec3 camera = world_T_camera.translation();
  for (const std::vector<int>& cluster :
       organized_euclidean_clusters(above, above_pixel, K, world_T_camera, options.cluster_tolerance,
                                    options.cluster_min_points, options.cluster_max_points)) {
    PerceivedObject object;
    std::vector<Vec3> points;
    std::vector<int> pixels;
    points.reserve(cluster.size());
    pixels.reserve(cluster.size());
    View& view = object.view;
    view.depth = depth;
    view.mask = Image<std::uint8_t>(depth.width, depth.height, 0);
    Vec3 sum = Vec3::Zero();
    for (int i : cluster) {
      points.push_back(above[i]);
      pixels.push_back(above_pixel[i]);
      sum += above[i];
      view.mask.pixels[std::size_t(above_pixel[i])] = 255;
    }
    object.pixels = cluster.size();
    object.centroid = sum / static_cast<double>(cluster.size());
    view.intrinsics = K;
    view.world_T_camera = world_T_camera;
    view.table = table;
    // Without a voxel grid the points are pixels: their neighbours come from the image.
    view.cloud = options.voxel_size > 0.0
                     ? estimate_normals(voxel_downsample(points, options.voxel_size), camera, options.normal_neighbours)
                     : detail::pca_normals(points, camera, options.normal_neighbours,
                                           *detail::pixel_neighbours(points, pixels, K, world_T_camera));
    result.objects.push_back(std::move(object));
  }
  // Order by centroid, never by PCL's cluster order.
  std::sort(result.objects.begin(), result.objects.end(),
            [](const PerceivedObject& a, const PerceivedObject& b) {
              return std::make_tuple(a.centroid.x(), a.centroid.y(), a.centroid.z(), a.pixels) <
                     std::make_tuple(b.centroid.x(), b.centroid.y(), b.centroid.z(), b.pixels);
            });
  return result;
}

View view_from_cloud(const Cloud& cloud, const Vec3& viewpoint, const Vec3& up, int k) {
  if (cloud.points.empty()) throw std::invalid_argument("view_from_cloud: empty cloud");
  if (!(up.norm() > 0.0) || !up.allFinite())
    throw std::invalid_argument("view_from_cloud: 'up' must be a non-zero finite vector");
  const Vec3 n_up = up.normalized();
  Vec3 centroid = Vec3::Zero();
  double lowest = std::numeric_limits<double>::infinity();
  for (const Vec3& p : cloud.points) {
    centroid += p;
    lowest = std::min(lowest, n_up.dot(p));
  }
  centroid /= static_cast<double>(cloud.size());
  if (!((viewpoint - centroid).norm() > 1e-9))
    throw std::invalid_argument("view_from_cloud: the viewpoint is at the cloud's centroid");

  View view;
  view.cloud = cloud.has_normals() ? cloud : estimate_normals(cloud.points, viewpoint, k);
  view.world_T_camera = look_at(viewpoint, centroid);
  view.table.normal = n_up;
  view.table.offset = -lowest;  // n·x + d = 0 through the lowest point
  return view;
}

}  // namespace symgrasp::perception

// PCL 1.13: RANSAC plane segmentation and normal estimation oriented toward the camera. The only
// translation unit of test_stack with PCL headers (≈ 11 s to compile, docs/BUILDING.md, "Build cost").
// Guards docs/BUILDING.md, pitfall 2 (no -march=native / AVX: PCL crashes in RANSAC and cloud
// destructors when its headers see __AVX__) and pitfall 11 (normals orient toward
// sensor_origin_, default (0,0,0)).
#include "core/core.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <gtest/gtest.h>

#include <cmath>

namespace {

symgrasp::RandomStream stream(const std::string& stage) {
  symgrasp::StreamKey key;
  key.seed = 2015;
  key.experiment = "test_stack";
  key.stage = stage;
  return symgrasp::RandomStream(key);
}

pcl::PointXYZ to_pcl(const symgrasp::Vec3& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

/// 2000 points on z = 0 (uniform over 0.5 m x 0.5 m, 1 mm gaussian noise in z), then 300
/// outliers uniform in the 0.5 m cube around it.
pcl::PointCloud<pcl::PointXYZ>::Ptr plane_with_outliers() {
  auto rng = stream("plane");
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (int i = 0; i < 2000; ++i)
    cloud->push_back(to_pcl({rng.uniform(-0.25, 0.25), rng.uniform(-0.25, 0.25),
                             rng.gaussian(0.0, 0.001)}));
  for (int i = 0; i < 300; ++i)
    cloud->push_back(to_pcl({rng.uniform(-0.25, 0.25), rng.uniform(-0.25, 0.25),
                             rng.uniform(-0.25, 0.25)}));
  return cloud;
}

struct PlaneFit {
  pcl::ModelCoefficients coefficients;
  pcl::PointIndices inliers;
};

PlaneFit segment_plane(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud) {
  // SACSegmentation(random = false) seeds its boost::mt19937 with 12345 (not std::rand, not the
  // clock) and RANSAC runs single-threaded unless setNumberOfThreads(>= 0): deterministic.
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(0.01);
  seg.setInputCloud(cloud);
  PlaneFit fit;
  seg.segment(fit.inliers, fit.coefficients);
  return fit;
}

TEST(PclRansac, FindsPlaneAmongOutliers) {
  const auto cloud = plane_with_outliers();
  const PlaneFit fit = segment_plane(cloud);
  ASSERT_EQ(fit.coefficients.values.size(), 4u);
  const Eigen::Vector3d n(fit.coefficients.values[0], fit.coefficients.values[1],
                          fit.coefficients.values[2]);
  ASSERT_GT(n.norm(), 0.0);
  const double angle_deg = std::acos(std::min(1.0, std::abs(n.normalized().z()))) * 180.0 / M_PI;
  EXPECT_LT(angle_deg, 1.0);
  EXPECT_LT(std::abs(fit.coefficients.values[3]) / n.norm(), 0.001);  // offset: plane through z = 0
  EXPECT_GE(fit.inliers.indices.size(), 1990u);
  // Every plane point is an inlier at 10 sigma; only the outliers that fall within 1 cm may join.
  std::size_t plane_inliers = 0;
  for (int i : fit.inliers.indices) plane_inliers += (i < 2000);
  EXPECT_GE(plane_inliers, 1990u);
  std::cout << "[ pcl      ] plane " << fit.coefficients.values[0] << " "
            << fit.coefficients.values[1] << " " << fit.coefficients.values[2] << " "
            << fit.coefficients.values[3] << ", " << fit.inliers.indices.size() << " inliers\n";
}

TEST(PclRansac, SameInputGivesSameModel) {
  const auto cloud = plane_with_outliers();
  const PlaneFit a = segment_plane(cloud);
  const PlaneFit b = segment_plane(cloud);
  EXPECT_EQ(a.coefficients.values, b.coefficients.values);
  EXPECT_EQ(a.inliers.indices, b.inliers.indices);
}

/// 2000 points uniform on the sphere of radius 0.1 m centred at the origin: the default sensor
/// origin (0,0,0) lies INSIDE it, so un-oriented-by-us normals would all point inward.
pcl::PointCloud<pcl::PointXYZ>::Ptr sphere_cloud() {
  auto rng = stream("sphere");
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (int i = 0; i < 2000; ++i) cloud->push_back(to_pcl(0.1 * rng.unit_vector()));
  return cloud;
}

pcl::PointCloud<pcl::Normal> estimate_normals(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                                              const Eigen::Vector3f* viewpoint) {
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  ne.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setKSearch(20);
  if (viewpoint) ne.setViewPoint(viewpoint->x(), viewpoint->y(), viewpoint->z());
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  return normals;
}

/// Point `p` of the origin-centred sphere faces `camera` at more than ~12° from grazing.
bool clearly_visible(const Eigen::Vector3f& p, const Eigen::Vector3f& camera) {
  return p.normalized().dot((camera - p).normalized()) > 0.2f;
}

TEST(PclNormals, PointTowardTheViewpoint) {
  const auto cloud = sphere_cloud();
  const Eigen::Vector3f camera(0.5f, 0.0f, 0.3f);  // outside the sphere
  const auto normals = estimate_normals(cloud, &camera);
  ASSERT_EQ(normals.size(), cloud->size());
  std::size_t visible = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const Eigen::Vector3f p = (*cloud)[i].getVector3fMap();
    const Eigen::Vector3f n = normals[i].getNormalVector3fMap();
    ASSERT_TRUE(n.allFinite()) << "point " << i;
    EXPECT_GT(n.dot(camera - p), 0.0f) << "point " << i;
    // Where the camera clearly sees the surface (more than ~12° from grazing), oriented normals
    // are the outward (radial) ones.
    if (clearly_visible(p, camera)) {
      ++visible;
      EXPECT_GT(n.dot(p.normalized()), 0.98f) << "point " << i;
    }
  }
  EXPECT_GT(visible, 400u);
}

TEST(PclNormals, DefaultViewpointIsTheOriginPitfall11) {
  // Without setViewPoint, PCL orients toward sensor_origin_ = (0,0,0): here the sphere's centre,
  // so the normals the camera sees point inward, away from it. This is what docs/BUILDING.md,
  // pitfall 11 is about.
  const auto cloud = sphere_cloud();
  const Eigen::Vector3f camera(0.5f, 0.0f, 0.3f);
  const auto normals = estimate_normals(cloud, nullptr);
  std::size_t visible = 0, away = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const Eigen::Vector3f p = (*cloud)[i].getVector3fMap();
    if (!clearly_visible(p, camera)) continue;
    ++visible;
    away += normals[i].getNormalVector3fMap().dot(camera - p) < 0.0f;
  }
  EXPECT_GT(visible, 400u);
  EXPECT_EQ(away, visible);
}

}  // namespace

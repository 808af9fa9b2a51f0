#include <gtest/gtest.h>

#include <cmath>

#include "core/core.hpp"

using namespace symgrasp;

TEST(Icosphere, FaceCountAndVerticesOnSphere) {
  const Mesh m = make_icosphere(0.05, 5);
  EXPECT_EQ(m.faces.size(), 20480u);
  for (const Vec3& v : m.vertices) ASSERT_NEAR(v.norm(), 0.05, 1e-12);
  const MeshTopology t = mesh_topology(m);
  EXPECT_TRUE(t.watertight());
  EXPECT_TRUE(t.oriented());
  EXPECT_EQ(t.euler_characteristic(), 2);
  // Inscribed polyhedron: volume slightly below the ball's, positive (outward faces).
  const double ball = 4.0 / 3.0 * M_PI * std::pow(0.05, 3);
  EXPECT_LT(signed_volume(m), ball);
  EXPECT_GT(signed_volume(m), 0.999 * ball);
}

TEST(RevolvedProfile, CylinderIsClosedAndMatchesAnalyticVolume) {
  const double r = 0.033, h = 0.12;
  const std::vector<Vec2> profile{{0, 0}, {r, 0}, {r, h}, {0, h}};
  EXPECT_NEAR(revolved_profile_volume(profile), M_PI * r * r * h, 1e-15);
  EXPECT_NEAR(revolved_profile_area(profile), 2 * M_PI * r * h + 2 * M_PI * r * r, 1e-15);
  const Mesh m = make_revolved_profile(profile, 96);
  const MeshTopology t = mesh_topology(m);
  EXPECT_TRUE(t.watertight());
  EXPECT_TRUE(t.oriented());
  EXPECT_EQ(t.euler_characteristic(), 2);
  // Inscribed 96-gon: volume ratio 96 sin(2π/96) / 2π.
  EXPECT_NEAR(signed_volume(m), M_PI * r * r * h * 96 * std::sin(2 * M_PI / 96) / (2 * M_PI), 1e-12);
}

TEST(RevolvedProfile, HollowTubeIsATorusTopologically) {
  const std::vector<Vec2> profile{{0.02, 0}, {0.055, 0}, {0.055, 0.1}, {0.02, 0.1}};
  const Mesh m = make_revolved_profile(profile, 64);
  const MeshTopology t = mesh_topology(m);
  EXPECT_TRUE(t.watertight());
  EXPECT_EQ(t.euler_characteristic(), 0);  // genus 1
  EXPECT_GT(signed_volume(m), 0.0);
}

TEST(ExtrudedPolygon, NonConvexPrismIsClosedWithExactVolume) {
  // An L-shape (non-convex) exercises the ear clipping.
  const std::vector<Vec2> poly{{0, 0}, {0.1, 0}, {0.1, 0.03}, {0.03, 0.03}, {0.03, 0.08}, {0, 0.08}};
  const double area = 0.1 * 0.03 + 0.03 * 0.05;
  EXPECT_NEAR(polygon_area(poly), area, 1e-15);
  const Mesh m = make_extruded_polygon(poly, 0.2);
  const MeshTopology t = mesh_topology(m);
  EXPECT_TRUE(t.watertight());
  EXPECT_TRUE(t.oriented());
  EXPECT_NEAR(signed_volume(m), area * 0.2, 1e-15);
  EXPECT_NEAR(surface_area(m), 2 * area + polygon_perimeter(poly) * 0.2, 1e-15);
}

TEST(Weld, MergesSeamDuplicatesAndRestoresWatertightness) {
  Mesh m = make_extruded_polygon({{0, 0}, {0.05, 0}, {0.05, 0.05}, {0, 0.05}}, 0.05);
  // Split every face's vertices apart, as an importer does along UV seams.
  Mesh split;
  for (const auto& f : m.faces) {
    const int base = int(split.vertices.size());
    for (int k = 0; k < 3; ++k) split.vertices.push_back(m.vertices[f[k]]);
    split.faces.emplace_back(base, base + 1, base + 2);
  }
  EXPECT_FALSE(mesh_topology(split).watertight());
  EXPECT_EQ(weld_vertices(split, 0.0), split.faces.size() * 3 - 8);
  EXPECT_TRUE(mesh_topology(split).watertight());
  EXPECT_EQ(split.vertices.size(), 8u);
}

TEST(MinHorizontalWidth, BoxIsItsShortSide) {
  const Mesh m = make_extruded_polygon({{0, 0}, {0.09, 0}, {0.09, 0.035}, {0, 0.035}}, 0.11);
  EXPECT_NEAR(min_horizontal_width(m), 0.035, 1e-12);
}

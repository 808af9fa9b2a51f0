// Embree 3: a one-quad scene, single rays and a 16-ray packet (docs/BUILDING.md, pitfall 8: packets are
// the fast path for depth images, so both entry points must work here).
#include <embree3/rtcore.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// Device and scene with one quad at z = 1 spanning [-1, 1]², as two triangles; released on exit.
class EmbreeQuad : public ::testing::Test {
 protected:
  void SetUp() override {
    device_ = rtcNewDevice("threads=1");
    ASSERT_NE(device_, nullptr) << "rtcNewDevice failed: error " << rtcGetDeviceError(nullptr);
    scene_ = rtcNewScene(device_);
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 4));
    const float corners[4][3] = {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = corners[i][k];
    auto* f = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), 2));
    const unsigned tris[6] = {0, 1, 2, 0, 2, 3};
    for (int i = 0; i < 6; ++i) f[i] = tris[i];
    rtcCommitGeometry(geom);
    geom_id_ = rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene_);
    ASSERT_EQ(rtcGetDeviceError(device_), RTC_ERROR_NONE);
  }
  void TearDown() override {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
  }

  RTCRayHit cast(float dx, float dy, float dz) const {
    RTCRayHit rh{};
    rh.ray.org_x = rh.ray.org_y = rh.ray.org_z = 0.0f;
    rh.ray.dir_x = dx;
    rh.ray.dir_y = dy;
    rh.ray.dir_z = dz;
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = kInf;
    rh.ray.mask = static_cast<unsigned>(-1);
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(scene_, &context, &rh);
    return rh;
  }

  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  unsigned geom_id_ = RTC_INVALID_GEOMETRY_ID;
};

TEST_F(EmbreeQuad, SingleRayHitsQuadAtDistanceOne) {
  const RTCRayHit up = cast(0.0f, 0.0f, 1.0f);
  EXPECT_EQ(up.hit.geomID, geom_id_);
  EXPECT_NEAR(up.ray.tfar, 1.0f, 1e-6f);
  // Geometric normal of a face in the z = 1 plane is along ±z.
  EXPECT_NEAR(std::abs(up.hit.Ng_z), std::hypot(up.hit.Ng_x, up.hit.Ng_y, up.hit.Ng_z), 1e-6f);
}

TEST_F(EmbreeQuad, SingleRayAwayFromQuadMisses) {
  const RTCRayHit down = cast(0.0f, 0.0f, -1.0f);
  EXPECT_EQ(down.hit.geomID, RTC_INVALID_GEOMETRY_ID);
  EXPECT_EQ(down.ray.tfar, kInf);
}

TEST_F(EmbreeQuad, SixteenRayPacketHitsAtDistanceOne) {
  // A 4x4 tile of parallel rays along +z from z = 0, spread over the quad (coherent packet).
  RTCRayHit16 packet;  // 64-byte aligned by RTC_ALIGN on its members
  alignas(64) int valid[16];
  for (int i = 0; i < 16; ++i) {
    valid[i] = -1;
    packet.ray.org_x[i] = -0.75f + 0.5f * static_cast<float>(i % 4);
    packet.ray.org_y[i] = -0.75f + 0.5f * static_cast<float>(i / 4);
    packet.ray.org_z[i] = 0.0f;
    packet.ray.dir_x[i] = 0.0f;
    packet.ray.dir_y[i] = 0.0f;
    packet.ray.dir_z[i] = 1.0f;
    packet.ray.tnear[i] = 0.0f;
    packet.ray.tfar[i] = kInf;
    packet.ray.time[i] = 0.0f;
    packet.ray.mask[i] = static_cast<unsigned>(-1);
    packet.ray.id[i] = static_cast<unsigned>(i);
    packet.ray.flags[i] = 0;
    packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect16(valid, scene_, &context, &packet);
  ASSERT_EQ(rtcGetDeviceError(device_), RTC_ERROR_NONE);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(packet.hit.geomID[i], geom_id_) << "ray " << i;
    EXPECT_NEAR(packet.ray.tfar[i], 1.0f, 1e-6f) << "ray " << i;
  }
}

}  // namespace

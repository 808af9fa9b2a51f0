// Embree 3 ray casting of a scene: coherent 4 × 4 packets (rtcIntersect16), measured ≈ 4.7×
// faster than single rays here (docs/BUILDING.md, pitfall 8), rows of tiles over TBB threads.
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <stdexcept>

#include "sim/sim.hpp"

namespace symgrasp::sim {

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

void attach_mesh(RTCDevice device, RTCScene scene, const Mesh& mesh, unsigned id) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertices.size()));
  auto* f = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                           3 * sizeof(unsigned), mesh.faces.size()));
  if (!v || !f) throw std::runtime_error("Embree: cannot allocate geometry buffers");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = float(mesh.vertices[i][k]);
  for (std::size_t i = 0; i < mesh.faces.size(); ++i)
    for (int k = 0; k < 3; ++k) f[3 * i + k] = unsigned(mesh.faces[i][k]);
  rtcCommitGeometry(g);
  rtcAttachGeometryByID(scene, g, id);
  rtcReleaseGeometry(g);
}

}  // namespace

RayCaster::RayCaster(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("Embree: rtcNewDevice failed");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  if (scene.has_table) attach_mesh(impl_->device, impl_->scene, scene.table.mesh(), 0);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    if (o.mesh.empty()) continue;
    attach_mesh(impl_->device, impl_->scene, transformed(o.mesh, o.world_T_object), unsigned(i + 1));
  }
  rtcCommitScene(impl_->scene);
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

Render RayCaster::render(const Intrinsics& K, const Pose& world_T_camera) const {
  Render out;
  out.depth = Image<float>(K.width, K.height, 0.0f);
  out.normal = Image<Eigen::Vector3f>(K.width, K.height, Eigen::Vector3f::Zero());
  out.object_id = Image<int>(K.width, K.height, -1);
  const Eigen::Matrix3f R = world_T_camera.linear().cast<float>();
  const Eigen::Vector3f origin = world_T_camera.translation().cast<float>();
  const int tiles_x = (K.width + 3) / 4, tiles_y = (K.height + 3) / 4;
  RTCScene scene = impl_->scene;
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_y), [&](const tbb::blocked_range<int>& rows) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    for (int ty = rows.begin(); ty < rows.end(); ++ty)
      for (int tx = 0; tx < tiles_x; ++tx) {
        for (int i = 0; i < 16; ++i) {
          const int u = tx * 4 + (i & 3), v = ty * 4 + (i >> 2);
          valid[i] = (u < K.width && v < K.height) ? -1 : 0;
          // Through the pixel centre, at image coordinates (u, v) (OpenCV). Unnormalized direction
          // with camera-frame z = 1: the hit distance t is the depth.
          const Eigen::Vector3f d = R * Eigen::Vector3f(float((u - K.cx) / K.fx), float((v - K.cy) / K.fy), 1.0f);
          rh.ray.org_x[i] = origin.x();
          rh.ray.org_y[i] = origin.y();
          rh.ray.org_z[i] = origin.z();
          rh.ray.dir_x[i] = d.x();
          rh.ray.dir_y[i] = d.y();
          rh.ray.dir_z[i] = d.z();
          rh.ray.tnear[i] = 0.0f;
          rh.ray.tfar[i] = std::numeric_limits<float>::infinity();
          rh.ray.time[i] = 0.0f;
          rh.ray.mask[i] = 0xFFFFFFFFu;
          rh.ray.id[i] = unsigned(i);
          rh.ray.flags[i] = 0;
          rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, scene, &context, &rh);
        for (int i = 0; i < 16; ++i) {
          if (!valid[i] || rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
          const int u = tx * 4 + (i & 3), v = ty * 4 + (i >> 2);
          Eigen::Vector3f n(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]);
          const Eigen::Vector3f d(rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i]);
          if (n.dot(d) > 0) n = -n;  // the side the camera sees
          out.depth.at(u, v) = rh.ray.tfar[i];
          out.normal.at(u, v) = n.normalized();
          out.object_id.at(u, v) = int(rh.hit.geomID[i]);
        }
      }
  });
  return out;
}

std::vector<char> RayCaster::occluded(const std::vector<Vec3>& from, const std::vector<Vec3>& to, double epsilon) const {
  if (from.size() != to.size()) throw std::invalid_argument("RayCaster::occluded: from and to differ in size");
  std::vector<char> blocked(from.size(), 0);
  const std::size_t packets = (from.size() + 15) / 16;
  RTCScene scene = impl_->scene;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, packets, 64), [&](const tbb::blocked_range<std::size_t>& r) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    alignas(64) RTCRay16 ray;
    alignas(64) int valid[16];
    for (std::size_t p = r.begin(); p < r.end(); ++p) {
      for (int i = 0; i < 16; ++i) {
        const std::size_t k = p * 16 + std::size_t(i);
        valid[i] = 0;
        if (k >= from.size()) continue;
        const Vec3 d = to[k] - from[k];
        const double len = d.norm();
        if (!(len > 2 * epsilon)) continue;
        valid[i] = -1;
        ray.org_x[i] = float(from[k].x());
        ray.org_y[i] = float(from[k].y());
        ray.org_z[i] = float(from[k].z());
        ray.dir_x[i] = float(d.x());
        ray.dir_y[i] = float(d.y());
        ray.dir_z[i] = float(d.z());
        ray.tnear[i] = float(epsilon / len);
        ray.tfar[i] = float(1.0 - epsilon / len);
        ray.time[i] = 0.0f;
        ray.mask[i] = 0xFFFFFFFFu;
        ray.id[i] = unsigned(i);
        ray.flags[i] = 0;
      }
      rtcOccluded16(valid, scene, &context, &ray);
      for (int i = 0; i < 16; ++i) {
        const std::size_t k = p * 16 + std::size_t(i);
        if (valid[i] && ray.tfar[i] == -std::numeric_limits<float>::infinity()) blocked[k] = 1;
      }
    }
  });
  return blocked;
}

}  // namespace symgrasp::sim

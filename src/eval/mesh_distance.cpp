// Distance from points to a triangle mesh: Embree's BVH point queries (Wald et al., "Embree: a
// kernel framework for efficient CPU ray tracing", 2014) find the candidate faces, and each
// candidate's closest point is computed in double (Ericson, "Real-Time Collision Detection",
// 2005, §5.1.5). Embree keeps the BVH in single precision, so the query radius carries a margin
// that covers float rounding of the points and of the box bounds: no face nearer than the
// answer is culled, and the answer is the exact double distance to the nearest face.
#include "eval/eval.hpp"
#include "eval/mesh_triangles.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace symgrasp::eval {
namespace {

/// Squared distance from p to the triangle (a, b, c): the Voronoi-region walk of Ericson §5.1.5.
double squared_distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.squaredNorm();  // vertex a
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.squaredNorm();  // vertex b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (ap - (d1 / (d1 - d3)) * ab).squaredNorm();  // edge ab
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.squaredNorm();  // vertex c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (ap - (d2 / (d2 - d6)) * ac).squaredNorm();  // edge ac
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)  // edge bc
    return (bp - ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b)).squaredNorm();
  const double denom = 1.0 / (va + vb + vc);  // inside the face
  return (ap - (vb * denom) * ab - (vc * denom) * ac).squaredNorm();
}

/// One query's state, handed to the callback through Embree's user pointer.
struct Query {
  Vec3 p;                                   // the query point, double
  const std::vector<detail::Triangle>* triangles;
  double best2 = std::numeric_limits<double>::infinity();  // squared distance of the nearest face so far
  double margin = 0.0;                      // m, covers float rounding of the BVH and of p
};

bool visit_face(RTCPointQueryFunctionArguments* args) {
  Query& q = *static_cast<Query*>(args->userPtr);
  const detail::Triangle& t = (*q.triangles)[args->primID];
  const double d2 = squared_distance_to_triangle(q.p, t.a, t.b, t.c);
  if (!(d2 < q.best2)) return false;
  q.best2 = d2;
  // Shrink only (Embree forbids growing the radius).
  const float radius = static_cast<float>(std::sqrt(d2) + q.margin);
  if (!(radius < args->query->radius)) return false;
  args->query->radius = radius;
  return true;
}

}  // namespace

struct MeshDistance::Impl {
  std::vector<detail::Triangle> triangles;
  double max_abs = 0.0;  // largest |coordinate| of any vertex (m)
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  explicit Impl(const Mesh& mesh) : triangles(detail::nondegenerate_triangles(mesh, "MeshDistance")) {
    device = rtcNewDevice(nullptr);
    if (!device) throw std::runtime_error("MeshDistance: Embree's rtcNewDevice failed");
    scene = rtcNewScene(device);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * triangles.size()));
    auto* faces = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles.size()));
    // Three vertices per face, so that primID indexes `triangles` directly.
    for (std::size_t f = 0; f < triangles.size(); ++f) {
      const Vec3* corners[3] = {&triangles[f].a, &triangles[f].b, &triangles[f].c};
      for (int k = 0; k < 3; ++k) {
        for (int i = 0; i < 3; ++i) {
          vertices[9 * f + 3 * k + i] = static_cast<float>((*corners[k])[i]);
          max_abs = std::max(max_abs, std::abs((*corners[k])[i]));
        }
        faces[3 * f + k] = static_cast<unsigned>(3 * f + k);
      }
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
  }
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

MeshDistance::MeshDistance(const Mesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}
MeshDistance::~MeshDistance() = default;
MeshDistance::MeshDistance(MeshDistance&&) noexcept = default;
MeshDistance& MeshDistance::operator=(MeshDistance&&) noexcept = default;

double MeshDistance::distance(const Vec3& p) const {
  Query q;
  q.p = p;
  q.triangles = &impl_->triangles;
  // Float rounding of p and of the BVH's bounds: a few float ulps of the largest coordinate.
  q.margin = 8.0 * FLT_EPSILON * (std::max(impl_->max_abs, p.cwiseAbs().maxCoeff()) + 1.0);
  RTCPointQuery query;
  query.x = static_cast<float>(p.x());
  query.y = static_cast<float>(p.y());
  query.z = static_cast<float>(p.z());
  query.time = 0.0f;
  query.radius = std::numeric_limits<float>::infinity();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(impl_->scene, &query, &context, visit_face, &q);
  return std::sqrt(q.best2);
}

std::vector<double> MeshDistance::distances(const std::vector<Vec3>& points) const {
  // Each entry computed on its own, so the thread count never changes a result.
  std::vector<double> d(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size()),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) d[i] = distance(points[i]);
                    });
  return d;
}

}  // namespace symgrasp::eval

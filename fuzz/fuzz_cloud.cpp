// libFuzzer target: untrusted cloud bytes -> io::parse_cloud (the reader behind read_cloud).
//
// The first byte picks the format ('p' PLY, 'c' PCD, 'x' text; other bytes by value), the rest is
// the file. Properties checked: the reader ends in a cloud or an InputError naming the source; a
// cloud has points, all finite, within kMaxCloudExtent, and normals that are absent or one unit
// vector per point.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/io.hpp"

namespace {

using namespace symgrasp;

const char* extension(std::uint8_t b) {
  switch (b) {
    case 'p': return ".ply";
    case 'c': return ".pcd";
    case 'x': return ".xyz";
    default: break;
  }
  static const char* all[] = {".ply", ".pcd", ".xyz"};
  return all[b % 3];
}

void require(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string ext = extension(data[0]);
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  std::vector<std::string> warnings;
  Cloud cloud;
  try {
    cloud = io::parse_cloud(bytes, ext, "fuzz" + ext, &warnings);
  } catch (const InputError& e) {
    require(std::string(e.what()).find("fuzz" + ext) != std::string::npos);
    return 0;
  }
  require(!cloud.points.empty());
  for (const Vec3& p : cloud.points) require(p.allFinite());
  require(bounding_box(cloud.points).extents().maxCoeff() <= io::kMaxCloudExtent);
  require(cloud.normals.empty() || cloud.normals.size() == cloud.points.size());
  for (const Vec3& n : cloud.normals) require(std::abs(n.norm() - 1.0) < 1e-9);
  return 0;
}

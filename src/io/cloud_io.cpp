// Point clouds to PLY (binary little endian, readable by PCL, CloudCompare, MeshLab, Open3D).
#include <fmt/format.h>

#include <cstring>

#include "io/io.hpp"

namespace symgrasp::io {

void write_cloud_ply(const Cloud& cloud, const fs::path& path) {
  const bool normals = cloud.has_normals();
  std::string out = fmt::format("ply\nformat binary_little_endian 1.0\ncomment symgrasp cloud, metres\n"
                                "element vertex {}\nproperty float x\nproperty float y\nproperty float z\n",
                                cloud.size());
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  out += "end_header\n";
  const std::size_t header = out.size();
  const std::size_t stride = (normals ? 6 : 3) * sizeof(float);
  out.resize(header + cloud.size() * stride);
  char* p = out.data() + header;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    float v[6];
    for (int k = 0; k < 3; ++k) v[k] = float(cloud.points[i][k]);
    if (normals)
      for (int k = 0; k < 3; ++k) v[3 + k] = float(cloud.normals[i][k]);
    std::memcpy(p, v, stride);  // x86-64 is little endian
    p += stride;
  }
  write_file_atomic(path.string(), out);
}

}  // namespace symgrasp::io

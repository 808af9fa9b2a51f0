// Measurements of triangle meshes: area, volume, topology, welding, footprint width.
#include "core/core.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace symgrasp {

std::vector<Vec3> evenly_spaced(const std::vector<Vec3>& points, std::size_t count) {
  if (points.size() <= count) return points;
  std::vector<Vec3> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) out.push_back(points[i * points.size() / count]);
  return out;
}

Box3 bounding_box(const std::vector<Vec3>& points) {
  Box3 box;
  for (const Vec3& p : points) box.extend(p);
  return box;
}

double surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (const auto& f : mesh.faces) {
    const Vec3& a = mesh.vertices[f[0]];
    area += 0.5 * (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a).norm();
  }
  return area;
}

double signed_volume(const Mesh& mesh) {
  // Sum of signed tetrahedra against a reference point inside the box: exact for closed meshes,
  // and better conditioned than the origin for meshes far from it.
  const Vec3 ref = bounding_box(mesh.vertices).center();
  double six_v = 0.0;
  for (const auto& f : mesh.faces) {
    const Vec3 a = mesh.vertices[f[0]] - ref, b = mesh.vertices[f[1]] - ref,
               c = mesh.vertices[f[2]] - ref;
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

Mesh transformed(const Mesh& mesh, const Pose& T) {
  Mesh out = mesh;
  for (Vec3& v : out.vertices) v = T * v;
  return out;
}

MeshTopology mesh_topology(const Mesh& mesh) {
  MeshTopology t;
  t.faces = mesh.faces.size();
  // Undirected edge -> (count, orientation sum): +1 when traversed low->high, -1 otherwise.
  std::unordered_map<std::uint64_t, std::pair<int, int>> edges;
  edges.reserve(mesh.faces.size() * 2);
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const auto& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      used[a] = 1;
      const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
      auto& e = edges[(lo << 32) | hi];
      e.first += 1;
      e.second += (a < b) ? 1 : -1;
    }
  }
  t.vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  t.edges = edges.size();
  for (const auto& [key, e] : edges) {
    if (e.first == 1) ++t.boundary_edges;
    else if (e.first > 2) ++t.non_manifold_edges;
    else if (e.second != 0) ++t.misoriented_edges;
  }
  return t;
}

std::size_t weld_vertices(Mesh& mesh, double tolerance) {
  const std::size_t n = mesh.vertices.size();
  // Vertices joined by an edge are never merged, even where they coincide: importers split
  // vertices along UV seams into copies that share no face, whereas two distinct vertices at one
  // position joined by an edge are the scan's own topology (merging them would collapse faces
  // and open a closed surface).
  std::vector<std::vector<int>> neighbours(n);
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      neighbours[f[k]].push_back(f[(k + 1) % 3]);
      neighbours[f[k]].push_back(f[(k + 2) % 3]);
    }
  for (auto& nb : neighbours) {
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  std::vector<int> remap(n, -1);
  std::vector<Vec3> kept;
  std::vector<std::vector<int>> members;  // original vertices merged into each kept vertex
  kept.reserve(n);
  auto compatible = [&](int kept_index, int vertex) {
    for (int m : members[kept_index])
      if (std::binary_search(neighbours[vertex].begin(), neighbours[vertex].end(), m)) return false;
    return true;
  };
  auto keep = [&](int vertex) {
    kept.push_back(mesh.vertices[vertex]);
    members.push_back({vertex});
    return int(kept.size()) - 1;
  };
  if (tolerance <= 0.0) {
    std::map<std::array<double, 3>, std::vector<int>> index;  // position -> kept vertices there
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& v = mesh.vertices[i];
      auto& here = index[{v.x(), v.y(), v.z()}];
      int found = -1;
      for (int j : here)
        if (compatible(j, int(i))) { found = j; break; }
      if (found < 0) here.push_back(found = keep(int(i)));
      else members[found].push_back(int(i));
      remap[i] = found;
    }
  } else {
    // Grid hash with cell = tolerance; a vertex merges with the first compatible kept vertex
    // within tolerance in its own or the 26 neighbouring cells.
    auto cell_of = [&](const Vec3& v) {
      return std::array<long long, 3>{static_cast<long long>(std::floor(v.x() / tolerance)),
                                      static_cast<long long>(std::floor(v.y() / tolerance)),
                                      static_cast<long long>(std::floor(v.z() / tolerance))};
    };
    std::map<std::array<long long, 3>, std::vector<int>> grid;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& v = mesh.vertices[i];
      const auto c = cell_of(v);
      int found = -1;
      for (int dx = -1; dx <= 1 && found < 0; ++dx)
        for (int dy = -1; dy <= 1 && found < 0; ++dy)
          for (int dz = -1; dz <= 1 && found < 0; ++dz) {
            auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (int j : it->second)
              if ((kept[j] - v).norm() <= tolerance && compatible(j, int(i))) { found = j; break; }
          }
      if (found < 0) grid[c].push_back(found = keep(int(i)));
      else members[found].push_back(int(i));
      remap[i] = found;
    }
  }
  std::vector<Eigen::Vector3i> faces;
  faces.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3i g(remap[f[0]], remap[f[1]], remap[f[2]]);
    if (g[0] != g[1] && g[1] != g[2] && g[0] != g[2]) faces.push_back(g);
  }
  // Drop vertices no face uses, keeping order.
  std::vector<int> compact(kept.size(), -1);
  std::vector<Vec3> vertices;
  for (auto& f : faces)
    for (int k = 0; k < 3; ++k) {
      if (compact[f[k]] < 0) { compact[f[k]] = int(vertices.size()); vertices.push_back(kept[f[k]]); }
      f[k] = compact[f[k]];
    }
  const std::size_t merged = n - kept.size();
  mesh.vertices = std::move(vertices);
  mesh.faces = std::move(faces);
  return merged;
}

double min_horizontal_width(const Mesh& mesh, int directions) {
  if (mesh.vertices.empty()) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < directions; ++i) {
    const double a = kPi * i / directions;
    const double c = std::cos(a), s = std::sin(a);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec3& v : mesh.vertices) {
      const double t = c * v.x() + s * v.y();
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    best = std::min(best, hi - lo);
  }
  return best;
}

}  // namespace symgrasp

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

namespace {

/// Each vertex's neighbours along the faces' edges, sorted, without repeats.
std::vector<std::vector<int>> edge_neighbours(const Mesh& mesh) {
  std::vector<std::vector<int>> neighbours(mesh.vertices.size());
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      neighbours[f[k]].push_back(f[(k + 1) % 3]);
      neighbours[f[k]].push_back(f[(k + 2) % 3]);
    }
  for (auto& nb : neighbours) {
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  return neighbours;
}

/// A weld in progress: the kept vertices, the original vertices merged into each, and where each
/// original vertex went.
struct Weld {
  explicit Weld(const Mesh& m) : mesh(m), neighbours(edge_neighbours(m)), remap(m.vertices.size(), -1) {
    kept.reserve(m.vertices.size());
  }
  const Mesh& mesh;
  std::vector<std::vector<int>> neighbours;
  std::vector<int> remap;
  std::vector<Vec3> kept;
  std::vector<std::vector<int>> members;

  /// Whether `vertex` may merge into kept vertex `kept_index`: it shares an edge with none of its members.
  bool compatible(int kept_index, int vertex) const {
    for (int m : members[kept_index])
      if (std::binary_search(neighbours[vertex].begin(), neighbours[vertex].end(), m)) return false;
    return true;
  }
  /// Keeps `vertex` as a new vertex. \return its index among the kept ones.
  int keep(int vertex) {
    kept.push_back(mesh.vertices[vertex]);
    members.push_back({vertex});
    return int(kept.size()) - 1;
  }
};

/// Tolerance 0: a vertex merges with the first compatible kept vertex at exactly its position.
void weld_exact(Weld& w) {
  std::map<std::array<double, 3>, std::vector<int>> index;  // position -> kept vertices there
  for (std::size_t i = 0; i < w.mesh.vertices.size(); ++i) {
    const Vec3& v = w.mesh.vertices[i];
    auto& here = index[{v.x(), v.y(), v.z()}];
    int found = -1;
    for (int j : here)
      if (w.compatible(j, int(i))) { found = j; break; }
    if (found < 0) here.push_back(found = w.keep(int(i)));
    else w.members[found].push_back(int(i));
    w.remap[i] = found;
  }
}

/// Tolerance > 0: a grid hash with cell = tolerance; a vertex merges with the first compatible kept
/// vertex within tolerance in its own or the 26 neighbouring cells.
void weld_within(Weld& w, double tolerance) {
  auto cell_of = [&](const Vec3& v) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(v.x() / tolerance)),
                                    static_cast<long long>(std::floor(v.y() / tolerance)),
                                    static_cast<long long>(std::floor(v.z() / tolerance))};
  };
  std::map<std::array<long long, 3>, std::vector<int>> grid;
  for (std::size_t i = 0; i < w.mesh.vertices.size(); ++i) {
    const Vec3& v = w.mesh.vertices[i];
    const auto c = cell_of(v);
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int j : it->second)
            if ((w.kept[j] - v).norm() <= tolerance && w.compatible(j, int(i))) { found = j; break; }
        }
    if (found < 0) grid[c].push_back(found = w.keep(int(i)));
    else w.members[found].push_back(int(i));
    w.remap[i] = found;
  }
}

/// The welded mesh: faces on the kept vertices without the collapsed ones, and only the vertices
/// a face uses, in order of first use.
Mesh welded_mesh(const Mesh& mesh, const Weld& w) {
  Mesh out;
  out.faces.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3i g(w.remap[f[0]], w.remap[f[1]], w.remap[f[2]]);
    if (g[0] != g[1] && g[1] != g[2] && g[0] != g[2]) out.faces.push_back(g);
  }
  std::vector<int> compact(w.kept.size(), -1);
  for (auto& f : out.faces)
    for (int k = 0; k < 3; ++k) {
      if (compact[f[k]] < 0) { compact[f[k]] = int(out.vertices.size()); out.vertices.push_back(w.kept[f[k]]); }
      f[k] = compact[f[k]];
    }
  return out;
}

}  // namespace

std::size_t weld_vertices(Mesh& mesh, double tolerance) {
  // Vertices joined by an edge are never merged, even where they coincide: importers split
  // vertices along UV seams into copies that share no face, whereas two distinct vertices at one
  // position joined by an edge are the scan's own topology (merging them would collapse faces
  // and open a closed surface).
  Weld w(mesh);
  if (tolerance <= 0.0) weld_exact(w);
  else weld_within(w, tolerance);
  Mesh welded = welded_mesh(mesh, w);
  const std::size_t merged = mesh.vertices.size() - w.kept.size();
  mesh.vertices = std::move(welded.vertices);
  mesh.faces = std::move(welded.faces);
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

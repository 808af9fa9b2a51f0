// Mesh measurements (mesh_measures.cpp): boxes, topology, volume, welding.
#pragma once

#include "core/geometry.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace symgrasp {

Box3 bounding_box(const std::vector<Vec3>& points);
/// `count` of `points` at evenly spaced indices (⌊i·n/count⌋), in order: a cloud thinned keeping
/// its own density; all of them when n <= count.
std::vector<Vec3> evenly_spaced(const std::vector<Vec3>& points, std::size_t count);
double surface_area(const Mesh& mesh);  ///< m²
/// Signed volume by the divergence theorem, m³; positive for a closed outward-oriented mesh.
double signed_volume(const Mesh& mesh);
/// Applies `T` to every vertex.
Mesh transformed(const Mesh& mesh, const Pose& T);

/// Edge topology of a mesh: how many edges are shared by 1, 2 or more faces and whether the
/// two faces of every shared edge traverse it in opposite directions (consistent orientation).
struct MeshTopology {
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::size_t boundary_edges = 0;      ///< edges used by one face
  std::size_t non_manifold_edges = 0;  ///< edges used by three or more faces
  std::size_t misoriented_edges = 0;   ///< two-face edges traversed the same way by both faces
  bool watertight() const { return faces > 0 && boundary_edges == 0 && non_manifold_edges == 0; }
  bool oriented() const { return misoriented_edges == 0; }
  long euler_characteristic() const {
    return static_cast<long>(vertices) - static_cast<long>(edges) + static_cast<long>(faces);
  }
};
/// Topology over the vertices that faces use. Weld first (weld_vertices) for scanned meshes.
MeshTopology mesh_topology(const Mesh& mesh);

/// Merges vertices closer than `tolerance` (metres; 0 merges bit-identical positions only) unless
/// an edge joins them, drops faces that became degenerate and vertices no face uses. Importers
/// split vertices along UV seams; topology tests are meaningless before this. Returns the number
/// of vertices merged.
std::size_t weld_vertices(Mesh& mesh, double tolerance);

/// Smallest width of the mesh's footprint over horizontal directions (the minimum caliper width
/// of the projection onto the x-y plane), metres: the jaw opening a side grasp across the body
/// needs. `directions` is the number of headings tried over 180°.
double min_horizontal_width(const Mesh& mesh, int directions = 360);

}  // namespace symgrasp

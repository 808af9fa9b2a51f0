// Procedural shapes (shapes.cpp). Closed, outward-oriented meshes with exactly known geometry.
#pragma once

#include "core/geometry.hpp"

#include <utility>
#include <vector>

namespace symgrasp {

/// Icosphere of `radius` metres centred at the origin; 20·4^subdivisions faces, vertices on the
/// sphere (so facets lie inside it).
Mesh make_icosphere(double radius, int subdivisions);

/// Solid of revolution about +z of a closed profile polygon in the (r, z) half-plane, r >= 0.
/// Vertices with r = 0 are poles. The polygon is traversed counter-clockwise in (r, z) (outer
/// wall upward), and may include inner walls (a mug, a hollow roll). `segments` around the axis.
Mesh make_revolved_profile(const std::vector<Vec2>& profile_rz, int segments);

/// Prism: a simple polygon in the (u, v) plane, counter-clockwise, extruded along +w from 0 to
/// `length`; (u, v, w) = (x, y, z).
Mesh make_extruded_polygon(const std::vector<Vec2>& polygon_uv, double length);

/// Exact volume of the solid of revolution of a closed (r, z) polygon (Pappus), m³.
double revolved_profile_volume(const std::vector<Vec2>& profile_rz);
/// Exact lateral + cap area of that solid (sum of frustum bands), m².
double revolved_profile_area(const std::vector<Vec2>& profile_rz);
/// Signed area of a 2-D polygon (positive when counter-clockwise), m².
double polygon_area(const std::vector<Vec2>& polygon);
double polygon_perimeter(const std::vector<Vec2>& polygon);

}  // namespace symgrasp

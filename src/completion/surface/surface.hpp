// symgrasp completion/surface: meshes of completed shapes. Paper §III-B: "Given the completed
// point cloud, we reconstructed the meshes using Poisson surface reconstruction". poisson_mesh()
// does that for any oriented cloud; lathe_mesh() and extrusion_mesh() build the exact mesh of a
// rotational or linear (extruded) completion directly from its fitted profile, which needs no
// reconstruction at all (used as the reference the Poisson mesh of such a shape is compared to,
// and as the cheap alternative when the profile is known).
//
// Units: metres and radians in and out; meshing criteria in degrees and multiples of the cloud's
// average spacing, as CGAL defines them. CGAL (and the -frounding-math it carries) stays behind
// this header: poisson.cpp is the module's only CGAL translation unit.
//
// References
//  - M. Kazhdan, M. Bolitho and H. Hoppe, "Poisson surface reconstruction", Eurographics
//    Symposium on Geometry Processing (SGP) 2006: the indicator function whose gradient matches
//    the oriented normals, solved as a Poisson equation; the surface is an iso-level of it.
//  - CGAL 5.5, "Poisson Surface Reconstruction" (P. Alliez, L. Saboret, G. Guennebaud; function
//    poisson_surface_reconstruction_delaunay by S. Giraudot): the implicit function is solved on a
//    refined 3-D Delaunay triangulation and contoured with CGAL's surface mesher (Boissonnat &
//    Oudot 2005) at the median of the function's values at the input points.
//  - CGAL 5.5, "Point Set Processing" (compute_average_spacing): the size parameter.
#pragma once

#include "core/core.hpp"

#include <cstdint>
#include <vector>

namespace symgrasp::completion {

/// \brief Settings of poisson_mesh(); the defaults are CGAL 5.5's (the values of its
/// poisson_surface_reconstruction_delaunay and of its Poisson example).
struct PoissonOptions {
  /// k of CGAL's compute_average_spacing: the spacing s is the mean, over the input points, of the
  /// average distance to their k nearest neighbours (metres). Rounded to the nearest integer;
  /// must be ≥ 1. Default 6.
  double spacing_neighbours = 6;
  /// Surface mesher: lower bound on the facets' smallest angle, degrees, in (0, 30] (beyond 30°
  /// Delaunay refinement is not guaranteed to terminate). Default 20°.
  double sm_angle = 20.0;
  /// Surface mesher: upper bound on the radius of the facets' surface Delaunay balls, in multiples
  /// of the average spacing s, > 0. Default 30 (so 30·s).
  double sm_radius = 30.0;
  /// Surface mesher: upper bound on the distance between a facet's circumcentre and the centre of
  /// its surface Delaunay ball (the approximation error), in multiples of s, > 0. Default 0.375.
  double sm_distance = 0.375;
};

/// \brief Poisson surface reconstruction (Kazhdan, Bolitho & Hoppe 2006) of an oriented cloud,
/// with CGAL's poisson_surface_reconstruction_delaunay.
///
/// Computes the average spacing s (options.spacing_neighbours neighbours, sequential), solves the
/// Poisson implicit function and meshes its iso-surface with the options' criteria (angle in
/// degrees, radius and distance × s) and CGAL's Manifold_with_boundary_tag. CGAL's default random
/// generator (thread-local; the surface mesher's initial points come from it) is reseeded from
/// `seed` for the call and restored afterwards (docs/CONVENTIONS.md §5), and the output is put in
/// a canonical order (vertices sorted by position, faces sorted; CGAL's own output order follows
/// heap addresses), so the same cloud, options and seed give the identical mesh, bit for bit, in
/// any process. CGAL's generator is thread-local, so concurrent calls on different threads do not
/// disturb each other. The output is oriented so that its signed volume is positive (outward
/// normals). For a cloud of a closed surface the mesh is closed
/// (mesh_topology().watertight()); the surface is smooth, so sharp edges (a can's rims) are
/// rounded over about a spacing or two. Mesh resolution follows the criteria, not the point count
/// (a 10k-point can gives ≈ 1.4k faces).
/// \param oriented_cloud points (metres) with one normal per point, pointing out of the object;
///        normals are normalised here, so their length does not matter (but must be > 0).
/// \param options meshing criteria, see PoissonOptions.
/// \param seed reseeds CGAL's default random generator (folded to 32 bits); take it from the
///        trial's RandomStream.
/// \return a triangle mesh in the cloud's frame, metres; vertices are only those faces use.
/// \throws std::invalid_argument if the cloud has no normals (or not one per point), fewer than 20
///         points, a non-finite point or normal, a zero normal, or the options are out of range.
/// \throws std::runtime_error "Poisson reconstruction failed: ..." if CGAL cannot solve the
///         implicit function or the mesher produces no surface.
/// Time (one core, Release): ≈ 0.25 s for 3k points, ≈ 1.1 s for 10k (a 33 × 120 mm can).
Mesh poisson_mesh(const Cloud& oriented_cloud, const PoissonOptions& options, std::uint64_t seed);

/// \brief The polygon without the defects lathe_mesh and extrusion_mesh refuse: repeated
/// consecutive points, spikes (an edge folding back onto its neighbour) and loops between two
/// non-adjacent edges that meet (the polygon is cut at the meeting point and the larger of the two
/// loops, in the polygon's own sense of rotation, is kept). A simple polygon comes back unchanged.
/// Noise in a profile's height bins makes such small loops; each cut removes at least one vertex,
/// so the result is simple (or has fewer than 3 points). O(n³) at worst: profiles are small.
std::vector<Vec2> simple_polygon(const std::vector<Vec2>& polygon);

/// \brief Solid of revolution of a closed (r, h) profile polygon about `axis`: the mesh of a
/// rotational completion.
///
/// h is measured along axis.direction from axis.point, r from the axis. The profile is revolved
/// with core's make_revolved_profile in the axis frame (z = axis direction, origin = axis.point;
/// the frame's x axis is an arbitrary but fixed perpendicular, so the mesh's seam lies at some
/// azimuth) and mapped into the world. Vertices with r = 0 become poles; inner walls (a mug's, a
/// hollow roll's) are allowed. The mesh is closed and outward-oriented (positive signed volume,
/// close to revolved_profile_volume(profile_rh)) when the profile is a simple polygon; its
/// vertices lie exactly on the revolved profile, so the facets lie inside it (chord error
/// r·(1 − cos(π/segments)), 0.03 mm for r = 33 mm and 72 segments). Time: well under 1 ms.
/// \param axis symmetry axis, world frame; the direction need not be unit (it is normalised)
///        but must be finite and non-zero.
/// \param profile_rh closed polygon (last point joined to the first), metres, ≥ 3 points,
///        counter-clockwise in (r, h) (outer wall traversed upward), every r ≥ 0.
/// \param segments facets around the axis, ≥ 3. Default 72 (5°).
/// \return the mesh in the world frame, metres.
/// \throws std::invalid_argument on fewer than 3 points, a negative or non-finite coordinate, a
///         clockwise, zero-area or non-simple profile (repeated consecutive points, crossing or
///         touching edges, an edge folding back), segments < 3, or a zero / non-finite axis.
Mesh lathe_mesh(const Line& axis, const std::vector<Vec2>& profile_rh, int segments = 72);

/// \brief Prism of a (u, v) polygon extruded along its frame's +z (w) from `w_min` to `w_max`: the
/// mesh of a linear (extruded) completion.
///
/// Built with core's make_extruded_polygon (caps ear-clipped, two triangles per side) in the
/// profile frame, where (u, v, w) = (x, y, z), shifted to w_min and mapped into the world. Closed
/// and outward-oriented; its volume is polygon_area(polygon_uv)·(w_max − w_min) exactly (up to
/// rounding).
/// \param world_T_profile profile frame -> world; its z axis is the extrusion direction.
/// \param polygon_uv simple polygon, metres, ≥ 3 points, counter-clockwise in (u, v).
/// \param w_min start of the extrusion along the frame's z, metres.
/// \param w_max end, metres, > w_min.
/// \return the mesh in the world frame, metres.
/// \throws std::invalid_argument on fewer than 3 points, a non-finite coordinate or pose, a
///         clockwise or non-simple polygon (as for lathe_mesh), or w_max ≤ w_min (or either not
///         finite).
Mesh extrusion_mesh(const Pose& world_T_profile, const std::vector<Vec2>& polygon_uv, double w_min,
                    double w_max);

}  // namespace symgrasp::completion

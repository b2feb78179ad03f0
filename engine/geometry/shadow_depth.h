// How deep a shadow volume can be (issue 19): the most layers of one volume a point
// can lie in, which the stencil's count must hold, and the connected shells a mesh's
// volume can be split into when it holds too many.
//
// A volume is a sum of prisms, each a cap swept away from the light to infinity, all
// wound the same way: its winding number is never negative, and at a point it is the
// number of caps the light's ray to that point crosses. The most layers any point lies
// in is the most caps one ray from the light crosses: that is what is bounded here.
#pragma once

#include "geometry/mesh.h"
#include "geometry/silhouette.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace lanterne {

// An upper bound on the winding number of the volume append_shadow_volume builds from
// (adjacency, mesh) for `light` (homogeneous, as there): 0 for an empty volume, 1 for a
// convex closed shell or a flat sheet, n for n plates stacked in one mesh, wherever the
// light is (but in the plane of a face, which may add that face: see below).
//
// How: a ray's count changes only where the ray crosses the volume's side of a
// silhouette edge. Seen from a point light, each side is an arc on the sphere of
// directions; along a meridian (a half great circle between two poles) the count
// starts at the pole's count and ends at the antipode's, changing by one at each arc
// it crosses, so it never exceeds (arcs crossed + count at the pole + count at the
// antipode) / 2. The bound is that for the meridian crossing the most arcs (a sweep
// over the arcs' longitude intervals), with the poles' counts from two rays cast
// against the caps. A directional light's rays are parallel: lines across the plane
// normal to the light play the meridians, and count zero at both ends. Never more
// than the number of caps. Conservative at the limits of double precision: an arc
// whose great circle passes through a pole within rounding counts on every meridian,
// intervals are widened by more than rounding can move their ends, and a cap the
// pole's ray grazes within rounding counts as crossed.
std::uint32_t shadow_depth_bound(const EdgeAdjacency& adjacency, const Mesh& mesh,
                                 const glm::vec4& light);

// Whether the mesh is one closed convex shell, within 1e-6 of its size (a float's
// rounding of a face split in two): every edge convex, and the centroid of its
// vertices behind every face, the faces' solid angles from it summing to one sphere,
// so that they wrap around it once. A ray then crosses it at most twice, leaving it
// once: its volume is one layer deep from any light (shadow_depth_bound's answer,
// known at load for nothing per frame).
bool convex_closed_shell(const EdgeAdjacency& adjacency, const Mesh& mesh);

// A mesh's triangles in connected shells: triangles that share a paired edge (see
// EdgeAdjacency) are in the same shell. Triangles that are degenerate once welded,
// which no volume uses, are in none. Each shell of a closed mesh is closed.
struct MeshShells {
    std::vector<std::uint32_t> first;     // per shell, into `triangles`; one more at the end
    std::vector<std::uint32_t> triangles; // the mesh's, shell by shell, in mesh order in each
    std::size_t count() const { return first.empty() ? 0 : first.size() - 1; }
};
MeshShells mesh_shells(const EdgeAdjacency& adjacency, const Mesh& mesh);

// The triangles of one shell as a mesh of their own: positions only, the vertices it
// uses in the order it first uses them, one submesh.
Mesh shell_mesh(const Mesh& mesh, const MeshShells& shells, std::size_t shell);

} // namespace lanterne

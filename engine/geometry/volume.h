// The shadow volume of one mesh as a point light sees it (issue 12): closed, oriented
// out of the volume, with the vertices the vertex program extrudes to infinity marked
// w = 0. Built on the CPU per light and caster (the silhouette depends on where the
// light is), extruded on the GPU.
#pragma once

#include "geometry/silhouette.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace lanterne {

// Which volume a mesh gets. A closed mesh's volume starts at the triangles facing away
// from the light: its lit surfaces never coincide with a cap, so only surfaces that
// face away (and get no light) share a depth with the volume. A mesh with open edges
// is a two-sided sheet: every triangle blocks the light, from whichever side it comes,
// so every triangle is a cap, turned away from the light.
enum class VolumeShape { Closed, Sheet };
VolumeShape volume_shape(const EdgeAdjacency& adjacency);

struct ShadowVolumeCounts {
    std::uint32_t cap_triangles = 0;  // near and far caps together
    std::uint32_t side_triangles = 0; // two per silhouette edge (per sheet layer)
};

// Appends the volume's triangles to `out`, three vertices each, in object space, the
// caps first, then the sides:
// w = 1 for a point on the mesh, w = 0 for the point at infinity in the direction away
// from `light` (the vertex program computes it: p - light). Every triangle faces out
// of the volume (counter-clockwise seen from outside). `caps`: false leaves both caps
// out, for the depth-pass test, which never counts them (see the renderer).
// `light` is homogeneous, as for faces_light: for a directional light (w = 0) the
// w = 0 vertices stand for the point at infinity along the light's travel (the
// directional vertex program sends them there).
ShadowVolumeCounts append_shadow_volume(const EdgeAdjacency& adjacency, const Mesh& mesh,
                                        const glm::vec4& light, bool caps,
                                        std::vector<glm::vec4>& out);
inline ShadowVolumeCounts append_shadow_volume(const EdgeAdjacency& adjacency, const Mesh& mesh,
                                               const glm::vec3& light, bool caps,
                                               std::vector<glm::vec4>& out) {
    return append_shadow_volume(adjacency, mesh, glm::vec4(light, 1.0f), caps, out);
}

} // namespace lanterne

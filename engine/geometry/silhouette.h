// The edges a shadow volume is extruded from (issue 12): built once per mesh at load,
// then, per light, the silhouette as the light sees it. Context-free: the front end
// fills the volume's draw from it and the reference needs none of it.
#pragma once

#include "geometry/mesh.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace lanterne {

// Each edge of a mesh's triangles once, with the triangles on either side. Vertices
// are welded by position, so UV seams and split normals do not open the mesh.
struct EdgeAdjacency {
    static constexpr std::uint32_t kOpen = 0xFFFFFFFFu;
    struct Edge {
        // Welded vertex indices, as the edge runs in `left`'s winding.
        std::uint32_t a = 0, b = 0;
        std::uint32_t left = 0;      // the triangle in whose winding a -> b runs
        std::uint32_t right = kOpen; // the triangle across it (b -> a), or kOpen
    };
    std::vector<glm::vec3> positions;  // one per welded vertex
    std::vector<std::uint32_t> welded; // per mesh vertex: its welded index
    std::vector<Edge> edges;
    // Edges with one triangle, and edges a third or later triangle shares (a
    // non-manifold mesh): both are silhouette edges whatever the light, so that
    // every volume stays closed.
    std::size_t open_edges = 0;
};

EdgeAdjacency build_edge_adjacency(const Mesh& mesh);

// Whether triangle `t` faces a light (object space): the light is on the side its
// counter-clockwise winding's normal points to. `light` is homogeneous: (position, 1)
// for a point light, (direction toward the light, 0) for a directional one.
bool faces_light(const EdgeAdjacency& adjacency, const Mesh& mesh, std::size_t t,
                 const glm::vec4& light);
inline bool faces_light(const EdgeAdjacency& adjacency, const Mesh& mesh, std::size_t t,
                        const glm::vec3& light) {
    return faces_light(adjacency, mesh, t, glm::vec4(light, 1.0f));
}

// faces_light of every triangle.
std::vector<char> triangles_facing(const EdgeAdjacency& adjacency, const Mesh& mesh,
                                   const glm::vec4& light);

// A silhouette edge as the volume extrudes it: from `a` to `b` in the winding of the
// triangle that faces the light, so that every extruded quad faces out of the volume.
struct SilhouetteEdge {
    glm::vec3 a, b;
    bool open = false; // one triangle (or a non-manifold edge's third): see EdgeAdjacency
};

// The edges between a triangle that faces `light` and one that does not, and every
// open edge (oriented by the triangle it has, flipped when that one faces away).
// An open edge of a triangle facing away closes a volume only if that triangle is
// capped too, flipped toward the light (a one-sided quad lit from behind still casts
// a shadow): the volume builder caps every triangle beside such an edge that way.
// `light` homogeneous, as for faces_light.
std::vector<SilhouetteEdge> silhouette(const EdgeAdjacency& adjacency, const Mesh& mesh,
                                       const glm::vec4& light);
// The same from triangles_facing's answer, for a caller that needs it too.
std::vector<SilhouetteEdge> silhouette(const EdgeAdjacency& adjacency,
                                       const std::vector<char>& facing);
inline std::vector<SilhouetteEdge> silhouette(const EdgeAdjacency& adjacency, const Mesh& mesh,
                                              const glm::vec3& light) {
    return silhouette(adjacency, mesh, glm::vec4(light, 1.0f));
}

} // namespace lanterne

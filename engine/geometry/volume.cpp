#include "geometry/volume.h"

namespace lanterne {

VolumeShape volume_shape(const EdgeAdjacency& adjacency) {
    return adjacency.open_edges == 0 ? VolumeShape::Closed : VolumeShape::Sheet;
}

ShadowVolumeCounts append_shadow_volume(const EdgeAdjacency& adjacency, const Mesh& mesh,
                                        const glm::vec4& light, bool caps,
                                        std::vector<glm::vec4>& out) {
    ShadowVolumeCounts counts;
    const VolumeShape shape = volume_shape(adjacency);
    const std::size_t triangles = mesh.triangle_count();
    const std::vector<char> facing = triangles_facing(adjacency, mesh, light);
    auto near = [](const glm::vec3& p) { return glm::vec4(p, 1.0f); };
    auto far = [](const glm::vec3& p) { return glm::vec4(p, 0.0f); };

    if (caps) {
        for (std::size_t t = 0; t < triangles; ++t) {
            if (shape == VolumeShape::Closed && facing[t])
                continue;
            glm::vec3 p[3];
            for (int k = 0; k < 3; ++k)
                p[k] = adjacency.positions[adjacency.welded[mesh.indices[3 * t + k]]];
            if (p[0] == p[1] || p[1] == p[2] || p[2] == p[0])
                continue; // degenerate once welded, as the adjacency left it out
            // Wound so its normal points away from the light: a facing triangle of a
            // sheet is turned over.
            if (facing[t])
                std::swap(p[1], p[2]);
            // The near cap faces the light (out of the volume, which lies beyond it);
            // the far cap, the same triangle at infinity, faces away.
            out.insert(out.end(), {near(p[0]), near(p[2]), near(p[1])});
            out.insert(out.end(), {far(p[0]), far(p[1]), far(p[2])});
            counts.cap_triangles += 2;
        }
    }

    // A side for an edge a -> b as it runs in the winding turned away from the light:
    // the quad swept from it away from the light, facing out.
    auto side = [&](const glm::vec3& a, const glm::vec3& b) {
        out.insert(out.end(), {near(a), near(b), far(b)});
        out.insert(out.end(), {near(a), far(b), far(a)});
        counts.side_triangles += 2;
    };
    // A silhouette edge runs in the winding of the triangle facing the light; turned
    // away from it, the other way. Across a silhouette edge the two triangles agree on
    // that direction; where both face the same way they disagree, so a sheet's two
    // sides cancel there and silhouette() leaves the edge out.
    for (const SilhouetteEdge& e : silhouette(adjacency, facing)) {
        // A sheet's fold: both layers meet here and each needs the side.
        const int layers = shape == VolumeShape::Sheet && !e.open ? 2 : 1;
        for (int layer = 0; layer < layers; ++layer)
            side(e.b, e.a);
    }
    return counts;
}

} // namespace lanterne

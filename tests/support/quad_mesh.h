// Small meshes of the unit tests. The quad: [-1, 1]^2 in z = 0, UVs 0..1, counter-clockwise seen
// from +Z (facing +Z): two triangles, one flat cluster.
#pragma once

#include "geometry/mesh.h"

#include <cstdint>
#include <vector>

namespace lanterne::test {

inline Mesh quad_mesh() {
    Mesh mesh;
    const glm::vec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const glm::vec2& c : corners) {
        Vertex v;
        v.position = glm::vec3(c, 0.0f);
        v.uv = (c + 1.0f) * 0.5f;
        mesh.vertices.push_back(v);
    }
    mesh.indices = {0, 1, 2, 0, 2, 3};
    mesh.submeshes.push_back({0, 6, -1});
    mesh.bounds_min = {-1.0f, -1.0f, 0.0f};
    mesh.bounds_max = {1.0f, 1.0f, 0.0f};
    return mesh;
}

// A mesh of bare positions (no UVs, normals +Z) and triangle indices, one submesh.
inline Mesh mesh_of(const std::vector<glm::vec3>& positions,
                    const std::vector<std::uint32_t>& indices) {
    Mesh mesh;
    for (const glm::vec3& p : positions) {
        Vertex v;
        v.position = p;
        mesh.vertices.push_back(v);
    }
    mesh.indices = indices;
    mesh.submeshes.push_back({0, std::uint32_t(indices.size()), -1});
    compute_bounds(mesh);
    return mesh;
}

} // namespace lanterne::test

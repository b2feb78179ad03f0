// The unit tests' quad: [-1, 1]^2 in z = 0, UVs 0..1, counter-clockwise seen
// from +Z (facing +Z): two triangles, one flat cluster.
#pragma once

#include "geometry/mesh.h"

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

} // namespace lanterne::test

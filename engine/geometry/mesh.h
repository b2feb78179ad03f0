// Triangle meshes as the engine holds them, and the geometry the lighting needs from
// them: normals, tangent frames, bounds. No file, no GL.
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lanterne {

struct Vertex {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    glm::vec2 uv{0.0f};
    // xyz: unit tangent orthogonal to the normal; w: +1 or -1, the handedness,
    // so that bitangent = w * cross(normal, tangent.xyz).
    glm::vec4 tangent{1.0f, 0.0f, 0.0f, 1.0f};
};

// A run of triangles sharing one material of the OBJ's MTL file.
struct Submesh {
    std::uint32_t first_index = 0;
    std::uint32_t index_count = 0;
    int mtl_material = -1; // index into ObjModel::materials, -1 when none
};

struct Mesh {
    std::vector<Vertex> vertices;
    std::vector<std::uint32_t> indices; // triangles
    std::vector<Submesh> submeshes;
    glm::vec3 bounds_min{0.0f};
    glm::vec3 bounds_max{0.0f};

    std::size_t triangle_count() const { return indices.size() / 3; }
};

// Smooth, area-weighted vertex normals from the triangles (replaces existing ones).
void generate_normals(Mesh& mesh);
// Per-vertex tangent frames from UVs: accumulated per triangle, Gram-Schmidt
// orthogonalized against the normal, handedness in w. A vertex shared by
// triangles of opposite handedness (a mirrored-UV seam) is duplicated so that
// each side keeps its own frame: the vertex count may grow and index values
// change, but not the index count or order. Degenerate UVs or zero-area
// triangles still yield a valid unit frame, never NaN.
void compute_tangents(Mesh& mesh);
void compute_bounds(Mesh& mesh);

} // namespace lanterne

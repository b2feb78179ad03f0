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
    // Per-vertex colours (OBJ `v x y z r g b`), multiplied into the diffuse colour;
    // empty when the file has none, else one per vertex, linear, in 0..1 (the scene
    // load decodes them from sRGB when its textures are sRGB). A mesh without them
    // draws with the same programs as before they existed.
    std::vector<glm::vec3> colors;
    glm::vec3 bounds_min{0.0f};
    glm::vec3 bounds_max{0.0f};

    std::size_t triangle_count() const { return indices.size() / 3; }
    bool has_colors() const { return !colors.empty(); }
};

// Smooth, area-weighted vertex normals from the triangles (replaces existing ones).
void generate_normals(Mesh& mesh);
// Per-vertex tangent frames from UVs: accumulated per triangle, Gram-Schmidt
// orthogonalized against the normal, handedness in w. A vertex shared by
// triangles of opposite handedness (a mirrored-UV seam) is duplicated so that
// each side keeps its own frame: the vertex count may grow and index values
// change, but not the index count or order. Degenerate UVs or zero-area
// triangles still yield a valid unit frame, never NaN. Where the UVs give no frame
// (every triangle at a vertex has zero UV area) or are broken for the whole mesh
// (fewer than half its triangles have UV area), the frame comes from the normal
// alone, the same smooth field at every such vertex (see tangents.cpp); the count of
// triangles without UV area and whether the mesh fell back are in the result.
struct TangentStats {
    std::size_t triangles = 0;
    std::size_t without_uv_area = 0; // zero-area UVs (or zero-area triangles)
    bool from_normals = false;       // the whole mesh's frames derived from normals
};
TangentStats compute_tangents(Mesh& mesh);
void compute_bounds(Mesh& mesh);

} // namespace lanterne

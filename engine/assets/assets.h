// Asset loading: images (stb_image) and OBJ meshes (tinyobjloader) into plain
// CPU-side structs, plus the geometry processing the lighting needs (normals,
// tangent frames). No GL here.
#pragma once

#include "core/diagnostics.h"
#include "core/files.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace lanterne {

// Always 8-bit RGBA, rows top to bottom as in the file.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba; // width * height * 4

    bool empty() const { return rgba.empty(); }
    glm::vec4 texel(int x, int y) const; // [0,1] per channel, coordinates clamped
};

// Loads PNG/JPEG/TGA/BMP. On failure (missing, unreadable, unsupported, truncated,
// outside `confinement`, more than `max_pixels` pixels by its header) reports to `diag`
// under `file`/`json_path` and returns an empty image.
Image load_image(const std::string& path, const std::string& file, const std::string& json_path,
                 Diagnostics& diag, const Confinement& confinement = {},
                 long long max_pixels = kMaxImagePixels);
// Flips the green channel (DirectX-convention normal maps to OpenGL convention).
void flip_green(Image& image);
// 255 - v in red, green and blue (a depth map, white deep, to a height map).
void invert_colors(Image& image);
// A tangent-space normal map derived from a height map (red channel as height),
// by central differences with wrap-around; `strength` scales the slopes.
Image normal_map_from_height(const Image& height, float strength = 2.0f);
// The image box-filtered by halves until neither side exceeds `max_side` (a
// GPU's GL_MAX_TEXTURE_SIZE); the image itself when it already fits.
Image downscaled_to_fit(const Image& image, int max_side);
// Writes a PNG atomically (core/files.h: a temporary beside it, renamed over
// `path`, removed on failure). Returns false and sets `error` on failure.
bool write_png_atomic(const std::string& path, int width, int height, int channels,
                      const std::uint8_t* pixels, std::string* error);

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

// One texture statement of an MTL file, e.g. `map_Kd -clamp on -s 2 2 wood.png`.
struct MtlMap {
    std::string path;     // resolved relative to the OBJ; empty when the material has none
    std::string key;      // as written: "map_bump" or "bump", "norm" or "map_Kn", ...
    std::string name;     // the file name as written
    std::string mtl_file; // the MTL file (as opened) and the statement's line
    int line = 0;
    bool clamp = false;           // -clamp on
    float bump_multiplier = 1.0f; // -bm
    glm::vec2 uv_scale{1.0f};     // -s u v
    glm::vec2 uv_offset{0.0f};    // -o u v
    bool empty() const { return path.empty(); }
};

// What an MTL material says, texture paths already resolved relative to the OBJ.
struct MtlMaterial {
    std::string name;
    glm::vec3 diffuse{0.8f};  // Kd
    glm::vec3 specular{0.0f}; // Ks
    glm::vec3 emissive{0.0f}; // Ke
    float shininess = 8.0f;   // Ns
    MtlMap diffuse_map;       // map_Kd
    MtlMap normal_map;        // norm or map_Kn: a tangent-space normal map
    // bump or map_bump: a height map per the MTL spec; phase 2 reads it as a normal
    // map instead when its image looks like one (see the README, "OBJ and MTL").
    MtlMap bump_map;
    MtlMap specular_map; // map_Ks
    MtlMap emissive_map; // map_Ke
    MtlMap height_map;   // disp
    // The -s / -o of the material's maps (the diffuse map's when they disagree);
    // apply_mtl_uv_transforms bakes them into a mesh's UVs.
    glm::vec2 uv_scale{1.0f};
    glm::vec2 uv_offset{0.0f};
};

struct ObjModel {
    Mesh mesh;
    std::vector<MtlMaterial> materials;
    // Every MTL file its mtllib lines name, as opened, readable or not: the player
    // watches them (a missing one may be written later).
    std::vector<std::string> material_libraries;
    // What the MTL files say that Lanterne does not use (Ka, d, illum, PBR keys, ...):
    // one note per key per MTL file, at its first line, with the count in the message.
    // Not problems: `lanterne check` lists them.
    std::vector<Diagnostic> notes;
};

// The mean of each channel over the image, in [0, 1]; zero for an empty image.
glm::vec4 mean_color(const Image& image);

// Loads an OBJ (polygons triangulated by ear clipping in their own winding, all
// shapes and groups merged into one mesh, split into submeshes by material),
// generates normals where the file has none (smoothing groups, else a 60-degree
// crease), and computes tangent frames. MTL -s/-o are not applied: they belong to the
// MTL materials, and an object with a material of its own draws the mesh without them. Errors go to
// `diag` under `file`/`json_path`, or at the OBJ's line where one is to blame; returns false on
// failure. A missing MTL file, an unknown texture option or disagreeing -s/-o are warnings.
// The OBJ, its MTL files and the images they name must be inside `confinement`'s folder:
// an mtllib or map outside it is an error at its line, and is never opened. A mesh of
// more than `max_triangles` triangles (after triangulation) is an error; the parameter
// lets tests use a small limit.
bool load_obj(const std::string& path, const std::string& file, const std::string& json_path,
              ObjModel& out, Diagnostics& diag, const Confinement& confinement = {},
              std::size_t max_triangles = kMaxMeshTriangles);
// The MTL materials' -s / -o baked into the UVs of the submeshes that use them, so
// that sampling pays nothing for them; a vertex shared by submeshes with different
// transforms is duplicated, and tangent frames are recomputed. False, and the mesh
// unchanged, when no material transforms its UVs.
bool apply_mtl_uv_transforms(const std::vector<MtlMaterial>& materials, Mesh& mesh);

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

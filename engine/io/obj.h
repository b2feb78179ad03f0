// OBJ and MTL files (tinyobjloader, with Lanterne's own checks) into plain meshes and
// the materials their MTL files describe. No GL here.
#pragma once

#include "base/diagnostics.h"
#include "base/files.h"
#include "geometry/mesh.h"

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace lanterne {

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

// What a load of an OBJ cost, counted (the tests check how each count grows with the
// input, never a time). Each count covers one stage whose cost once grew faster than
// the file (issue 20).
struct ObjLoadStats {
    std::size_t mended_bytes = 0; // bytes copied or scanned while joining `\` lines
    std::size_t ear_work = 0;     // corners and grid cells the ear tests visited
    std::size_t normal_work = 0;  // faces (and direction cells) visited for normals
    std::size_t parsed_bytes = 0; // bytes of text tinyobj read (none when refused before)
};

// Loads an OBJ (polygons triangulated by ear clipping in their own winding, all
// shapes and groups merged into one mesh, split into submeshes by material),
// generates normals where the file has none (smoothing groups, else a 60-degree
// crease), and computes tangent frames. MTL -s/-o are not applied: they belong to the
// MTL materials, and an object with a material of its own draws the mesh without them. Errors go to
// `diag` under `file`/`json_path`, or at the OBJ's line where one is to blame; returns false on
// failure. A missing MTL file, an unknown texture option or disagreeing -s/-o are warnings.
// The OBJ, its MTL files and the images they name must be inside `confinement`'s folder:
// an mtllib or map outside it is an error at its line, and is never opened. A mesh of
// more than `max_triangles` triangles (n - 2 per face of n corners, counted in a scan
// of the text before tinyobj parses it) is an error; the parameter lets tests use a
// small limit. `stats`, when given, receives what the load cost.
bool load_obj(const std::string& path, const std::string& file, const std::string& json_path,
              ObjModel& out, Diagnostics& diag, const Confinement& confinement = {},
              std::size_t max_triangles = kMaxMeshTriangles, ObjLoadStats* stats = nullptr);
// The MTL materials' -s / -o baked into the UVs of the submeshes that use them, so
// that sampling pays nothing for them; a vertex shared by submeshes with different
// transforms is duplicated, and tangent frames are recomputed. False, and the mesh
// unchanged, when no material transforms its UVs.
bool apply_mtl_uv_transforms(const std::vector<MtlMaterial>& materials, Mesh& mesh);

} // namespace lanterne

// The scene: plain structs, loaded in two phases.
//   1. parse_scene: JSON to structs, every key validated, names resolved
//      (an undefined material is an error). No other file is opened.
//   2. load_scene_assets: OBJ meshes, MTL materials, images, custom ARB program
//      text, all relative to the scene file.
// Both phases report every error of the input to `diag` before returning;
// the caller fails once. The renderer takes the result as `const Scene&`.
#pragma once

#include "base/diagnostics.h"
#include "base/files.h"
#include "geometry/mesh.h"
#include "scene/animation.h"
#include "scene/image.h"

#include <glm/glm.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace lanterne {

// Where the scene names an entity, as pbrt-v4's FileLoc with the JSON pointer
// added: an error found after parsing (an image that does not decode, a mesh or a
// texture the GPU refuses) is reported there. The JSON reader keeps no positions of
// values, so entities of a scene file carry its name and a pointer, line 0.
// Empty for what a scene built in code holds.
struct Provenance {
    std::string file;
    int line = 0;        // 1-based; 0: none
    int column = 0;      // 1-based; 0: none
    std::string pointer; // "/objects/2/mesh"
};

// The clip planes of a camera that gives none and has no bounds to fit them to.
constexpr double camera_default_near = 0.05, camera_default_far = 100.0;

struct Camera {
    glm::dvec3 position{0.0, 1.6, 4.0};
    glm::dvec3 target{0.0, 1.0, 0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    double fov_y_deg = 60.0;
    // The clip planes as the scene gives them. Not given, each is fitted at every
    // frame to `bounds` from where the camera is then (camera_at: fit_depth_range);
    // without bounds (a scene built in code) it is camera_default_near / _far.
    std::optional<double> near, far;
    // The scene's world bounds (objects do not move), set by phase 2 for the planes
    // not given; empty (min above max) until then.
    glm::dvec3 bounds_min{HUGE_VAL}, bounds_max{-HUGE_VAL};
    Motion motion; // camera "animation": orbit (center defaults to target) or path
};

// A texture loaded once however many materials use it.
struct Texture {
    std::string path;         // resolved, relative to the working directory
    bool flip_green = false;  // DirectX-convention normal map
    bool from_height = false; // normal map derived from the height map at `path`
    bool depth = false;       // the file is a depth map (white is deep): inverted at load
    // Color data stored sRGB-encoded (decoded to linear by the texture unit, before
    // filtering); false for linear data, and always for normal and height maps.
    bool srgb = false;
    bool clamp = false; // UVs clamp to the edge instead of repeating (MTL -clamp on)
    // Slope scale of a normal map derived from a height map (MTL -bm); 2 is the default.
    float height_strength = 2.0f;
    // Where the scene first names it ("/materials/stone/diffuse"); for a texture an
    // OBJ's MTL file names, where the scene names the OBJ ("/objects/2/mesh").
    Provenance where;
    Image image; // filled by phase 2
};

// A material slot: absent, a texture, or a constant linear-RGB color.
struct Slot {
    enum class Kind { None, Texture, Constant };
    Kind kind = Kind::None;
    int texture = -1; // index into Scene::textures when Kind::Texture
    glm::vec3 constant{0.0f};

    bool present() const { return kind != Kind::None; }
    bool is_texture() const { return kind == Kind::Texture; }
};

struct CustomProgram {
    std::string vertex_path, fragment_path;     // resolved
    std::string vertex_source, fragment_source; // filled by phase 2
};

struct Material {
    std::string name;
    Provenance where; // "/materials/<name>"; for an MTL file's, where its OBJ is named
    Slot diffuse, normal, height, gloss, emissive;
    float specular_power = 8.0f;
    float parallax_scale = 0.04f;
    float parallax_bias = -0.02f;
    bool has_program = false;
    CustomProgram program;
    // A decal: drawn a little toward the eye in every pass (Doom 3's polygonOffset),
    // so that it shows over the surface whose plane it lies in instead of fighting it
    // pixel by pixel; the reference gives it the same lead on depth ties.
    bool polygon_offset = false;
};

struct Object {
    std::string name;                   // the mesh file's stem when the JSON gives none
    Provenance where;                   // "/objects/<index>"
    std::string mesh_path;              // resolved
    int mesh = -1;                      // index into Scene::meshes (meshes are shared)
    int material = -1;                  // -1: per-submesh materials from the OBJ's MTL file
    std::vector<int> submesh_materials; // phase 2: material of each submesh (index into materials)
    glm::dvec3 position{0.0};
    glm::dvec3 rotation_deg{0.0}; // Euler XYZ: x applied first
    glm::dvec3 scale{1.0};
    glm::vec2 uv_scale{1.0f};
    // Blocks the light of shadowed lights. Off for what should not darken the room
    // (a light's own fixture, a glass pane).
    bool cast_shadows = true;
};

const std::vector<std::string>& light_type_names(); // "point", "spot", "directional"
// A spot's field of view and aspect: wide enough that the projection stays well
// inside single precision, narrow enough that tan(fov / 2) stays below 12.
constexpr double spot_fov_min_deg = 1.0, spot_fov_max_deg = 170.0;
constexpr double spot_aspect_min = 0.01, spot_aspect_max = 100.0;

// A point light shines all around within its radius; a spot, through a pyramid
// from its position toward its target, with a projected image and a falloff along
// its axis; a directional light, along one direction everywhere (the sun).
enum class LightType { Point, Spot, Directional };

struct Light {
    std::string name;
    Provenance where; // "/lights/<index>"; empty for the default light
    LightType type = LightType::Point;
    glm::dvec3 position{0.0};
    // Spot: the point it aims at (the axis is target - position), moved by
    // target_motion ("animation": {"target": {"orbit" or "path"}}) as the position is
    // by `motion`.
    glm::dvec3 target{0.0, -1.0, 0.0};
    Motion target_motion;
    double fov_deg = 45.0; // spot: the pyramid's full vertical angle
    double aspect = 1.0;   // spot: its width over its height
    // Spot: index into Scene::textures of the projected image (clamped to its edge,
    // black outside the pyramid); -1: white.
    int texture = -1;
    // Directional: the direction the light travels (not normalized; never zero).
    glm::dvec3 direction{0.0, -1.0, 0.0};
    glm::dvec3 color{1.0};
    double intensity = 1.0;
    double radius = 5.0; // world units, whatever the scale of the lit object
    // Objects that cast shadows block it (stencil shadow volumes). Off by default: the
    // tutorial's light passes through walls, and a scene without shadows pays nothing.
    bool shadows = false;
    Motion motion;
    std::optional<Pulse> pulse;
    std::optional<Path> color_path; // "animation": {"color": {"keys": [[t, r, g, b], ...]}}
};

// How exactly the pipeline computes the equation, and what that costs.
// Every tier normalizes its vectors per fragment. They differ in what costs time
// (docs/quality.md: Quality tiers, with the measurements):
//   fast (default): attenuation computed in the program, textures sampled
//             bilinearly without mipmaps unless --mipmaps says otherwise, 8-bit
//             accumulation in the framebuffer;
//   tutorial: the tutorial's method: attenuation from a 3D texture, mipmaps,
//             8-bit accumulation in the framebuffer;
//   precise:  attenuation computed in the program, mipmaps, textures filtered from
//             16 bits a channel, accumulation in a 32-bit float target resolved to
//             8 bits once.
enum class Quality { Fast, Tutorial, Precise };
// Whether the tier's own programs compute a point light's 1 - (d/r)^2 rather than
// read it from the 3D attenuation texture (which custom programs read in every tier).
inline bool computes_attenuation(Quality quality) {
    return quality != Quality::Tutorial;
}
const std::vector<std::string>& quality_names(); // "fast", "tutorial", "precise"
const char* quality_name(Quality quality);
bool parse_quality(const std::string& name, Quality* quality);

// The range of the attenuation texture's side (scene "attenuation_size", the
// --attenuation-size option), checked where either is read; a byte per texel,
// so the largest is 2 MiB.
constexpr int attenuation_size_min = 16;
constexpr int attenuation_size_max = 128;

// Multisampling (scene "antialias", the --antialias option): samples per pixel,
// 1 (none: no multisampled target at all), 2, 4 or 8.
constexpr int antialias_max = 8;
inline bool valid_antialias(int samples) {
    return samples == 1 || samples == 2 || samples == 4 || samples == 8;
}

// The scene's color pipeline (top-level "color"): how color textures are encoded,
// how the output is encoded, the exposure and the curve that maps the linear sum of
// the lights to the displayable range. The defaults are the tutorial's: everything
// linear, a hard clamp.
enum class ColorEncoding { Linear, Srgb };
enum class ToneCurve { Clamp, Reinhard, Aces };
struct ColorPipeline {
    ColorEncoding textures = ColorEncoding::Linear; // diffuse, gloss and emissive maps
    ColorEncoding output = ColorEncoding::Linear;
    double exposure_ev = 0.0; // the linear result is scaled by 2^exposure_ev
    ToneCurve tone = ToneCurve::Clamp;
};

// A framed scene's background: photographic middle grey (18% reflectance, linear), on
// which a black material and a white one both stand out.
constexpr float framed_background = 0.18f;

struct Scene {
    std::string file; // the scene file as named by the user
    std::string directory;
    Camera camera;
    // True when the scene had no lights and phase 2 added one at the camera: the
    // player makes it a headlight, moving it with the user's camera.
    bool default_light = false;
    ColorPipeline color;
    glm::vec3 ambient{0.08f, 0.08f, 0.1f};
    // Top-level "background" (or --background): the linear RGB of pixels no object
    // covers, in the frame's sum, so that exposure, tone curve and output encoding treat
    // it as a lit pixel (the reference too). Black unless given; a framed scene (no
    // "camera") that gives none gets framed_background.
    glm::vec3 background{0.0f};
    Quality quality = Quality::Fast;
    int attenuation_size = 0; // 0: the tier's default (64)
    int antialias = 1;        // samples per pixel: valid_antialias
    std::vector<Material> materials;
    std::vector<Object> objects;
    std::vector<Light> lights;
    std::vector<Texture> textures; // phase 2 fills Texture::image
    std::vector<std::string> mesh_paths;
    // Parallel to mesh_paths: where the scene first names each ("/objects/2/mesh"),
    // so phase 2 reports a failing OBJ there; empty for meshes built in code.
    std::vector<Provenance> mesh_sources;
    std::vector<Mesh> meshes; // phase 2, parallel to mesh_paths
};

// Where an error about mesh `m` or texture `t` goes: where the scene names it, or,
// for a scene built in code, the mesh's or the image's own file.
inline Provenance mesh_source(const Scene& scene, std::size_t m) {
    if (m < scene.mesh_sources.size() && !scene.mesh_sources[m].file.empty())
        return scene.mesh_sources[m];
    return {m < scene.mesh_paths.size() ? scene.mesh_paths[m] : scene.file, 0, 0, ""};
}
inline Provenance texture_source(const Texture& texture) {
    return texture.where.file.empty() ? Provenance{texture.path, 0, 0, ""} : texture.where;
}
// Reports `message` as an error at `where`: its JSON pointer when it has one, else
// its line and column.
inline void report_at(Diagnostics& diag, const Provenance& where, std::string message) {
    if (!where.pointer.empty() || where.line == 0)
        diag.error(where.file, where.pointer, std::move(message));
    else
        diag.error(FileLocation{where.file, where.line, where.column}, std::move(message));
}

} // namespace lanterne

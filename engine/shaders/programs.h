// The engine's ARB programs, generated per feature set so a material pays only
// for what it uses: no height map, no parallax instructions; no gloss, no
// specular; constants are program parameters, not texture fetches.
#pragma once

#include "scene/scene.h"

#include <string>
#include <tuple>

namespace lanterne {

// The surfaces lit, or instead each vertex's tangent frame in world space as the
// color 0.5 + 0.5 * v (Doom 3's r_showTangentSpace): a seam, a flipped or a
// missing frame shows at a glance, where the lit image only looks wrong.
enum class SurfaceView { Lit, Normals, Tangents, Bitangents };
// "lit", "normals", "tangents", "bitangents".
const char* surface_view_name(SurfaceView view);

enum class Source { None, Texture, Constant };

struct LightFeatures {
    Source normal = Source::None;
    Source diffuse = Source::Constant;
    Source height = Source::None;
    Source gloss = Source::None;
    bool attenuation = true;
    // Spot: the projected image, the pyramid's mask and the falloff along the axis in
    // place of the radial attenuation; directional: a constant light vector, no falloff.
    LightType light = LightType::Point;
    // fast and precise: attenuation computed instead of read from the texture
    // (computes_attenuation); precise: ARB_precision_hint_nicest.
    Quality quality = Quality::Fast;
    // The mesh's vertex colours multiply the diffuse colour (interpolant_color, which
    // the light vertex program of the same flag writes). Off: the programs as before.
    bool vertex_colors = false;

    auto key() const {
        return std::make_tuple(quality, normal, diffuse, height, gloss, attenuation, light,
                               vertex_colors);
    }
    bool operator<(const LightFeatures& o) const { return key() < o.key(); }
    bool operator==(const LightFeatures& o) const { return key() == o.key(); }
    // "normal=texture diffuse=texture height=texture gloss=constant attenuation"
    std::string describe() const;
    // Whether the variant lights in tangent space: only a normal map (or constant
    // normal) and parallax need the frame. Without them the vectors and the normal
    // are handed over in world space, so a frame that twists across a triangle (the
    // tangents of a mesh without UVs turn about its poles) cannot bend the lighting.
    bool tangent_space() const { return normal != Source::None || height != Source::None; }
};

struct AmbientFeatures {
    Source diffuse = Source::Constant;
    Source emissive = Source::None;
    bool vertex_colors = false; // as LightFeatures::vertex_colors

    bool operator<(const AmbientFeatures& o) const {
        return std::tie(diffuse, emissive, vertex_colors) <
               std::tie(o.diffuse, o.emissive, o.vertex_colors);
    }
    std::string describe() const;
};

// `vertex_colors`: also hands the mesh's colour (texcoord_color) to interpolant_color.
// `tangent_space` false: the light and eye vectors in world space and the normal in
// interpolant_normal, for the variants whose LightFeatures::tangent_space() is false.
std::string light_vertex_program(Quality quality, LightType light = LightType::Point,
                                 bool vertex_colors = false, bool tangent_space = true);
std::string light_fragment_program(const LightFeatures& features);
std::string ambient_vertex_program(bool vertex_colors = false);
std::string ambient_fragment_program(const AmbientFeatures& features);
// Kills the fragments a light cannot reach or does not face, for counting the
// useful ones with an occlusion query (uses the light vertex program's outputs).
std::string useful_fragment_program(LightType type = LightType::Point);
// The resolve of the float accumulation target into the output when the
// scene's tone curve or output encoding needs a program (a full-screen quad in
// clip space; the target bound on unit 0).
std::string resolve_vertex_program();
std::string resolve_fragment_program(ToneCurve tone, ColorEncoding output,
                                     bool keep_non_finite = false);
// Shadow volumes: a vertex with w = 1 is transformed as is; one with w = 0 goes to
// the point at infinity away from the light (program.env[vp_shadow_light], object
// space). Depth clamping keeps that point from the far plane's clipping.
// `directional`: w = 0 goes to the point at infinity along the light's travel,
// -program.env[vp_shadow_light] (the direction toward the light), the same for every
// vertex, where a point light's volume spreads out from it.
std::string shadow_volume_vertex_program(bool directional = false);
// Fixed-color points for the light markers.
std::string marker_vertex_program();
std::string marker_fragment_program();
// The debug view of the tangent frames: the chosen vector of each vertex in world
// space (following a mirrored uv_scale, as the light pass does) as the color
// 0.5 + 0.5 * v, for the marker fragment program.
std::string surface_view_vertex_program(SurfaceView view);

} // namespace lanterne

// Every texture unit, vertex array and program parameter slot the lighting
// passes use, in one place. The program text is generated from these numbers,
// so the C++ side and the ARB side cannot disagree.
#pragma once

namespace lanterne::binding {

// Texture units: the tutorial's binding, which custom programs rely on.
constexpr int unit_normal = 0;
constexpr int unit_diffuse = 1;
constexpr int unit_height = 2;
constexpr int unit_gloss = 3;
constexpr int unit_attenuation = 4;
constexpr int unit_emissive = 5; // ambient pass only
constexpr int unit_spot = 6;     // a spot light's projected image (white when it has none)
constexpr int unit_scratch = 7;  // for creating textures without disturbing the others

// Conventional vertex arrays, read as vertex.texcoord[n].
constexpr int texcoord_uv = 0;
constexpr int texcoord_light =
    1; // constant per draw: light position (object space), w = 0.5 / radius
constexpr int texcoord_tangent = 2;
constexpr int texcoord_bitangent = 3;
constexpr int texcoord_normal = 4;
// A mesh's vertex colours (linear RGB), bound only for meshes that have them and read
// only by the "vertex-colors" program variants.
constexpr int texcoord_color = 5;

// Interpolants: what the light vertex program hands the fragment programs
// (result.texcoord[n] there, fragment.texcoord[n] here); the ambient pass uses uv.
constexpr int interpolant_uv = 0;          // UV times uv_scale
constexpr int interpolant_eye = 1;         // vertex to eye, tangent space
constexpr int interpolant_light = 2;       // vertex to light, tangent space
constexpr int interpolant_attenuation = 3; // 0.5 + (light - p) * 0.5 / r
constexpr int interpolant_normal = 4;      // world-space variants: the vertex normal
// Spots: (s, t, depth / radius, q), the image at (s / q, t / q), inside the pyramid
// where 0 <= s, t <= q.
constexpr int interpolant_spot = 5;
// The vertex colour, in the "vertex-colors" variants (ambient and light passes).
constexpr int interpolant_color = 6;

// Environment parameters of the engine's vertex programs (program.env[n]).
// Positions are camera-relative (subtracted in double on the CPU), so a scene
// far from the origin keeps its precision (stability: "far from the origin").
constexpr int vp_model_row = 0;     // 0..2: object-to-world rows, translation minus the eye
constexpr int vp_normal_row = 3;    // 3..5: inverse transpose, scaled to a largest element of 1
constexpr int vp_light = 6;         // camera-relative position, w = 0.5 / radius
constexpr int vp_uv_scale = 7;      // xy scale, zw its signs (which flip the tangent frame)
constexpr int vp_direction_row = 8; // 8..10: the model's 3x3 scaled to a largest element of 1
// Shadow volumes: the light in the caster's space; for a directional light, the
// direction toward it.
constexpr int vp_shadow_light = 11;
// 12..15: spots: camera-relative world position to the spot interpolant's (s, t, r, q).
// For a directional light vp_light holds the direction toward it and 0.5 / far in w,
// the scale of the eye vector.
constexpr int vp_spot_row = 12;
// x: the factor of the vertex-to-light vector, y: of the vertex-to-eye vector, each
// the reciprocal of a length of the scene's own scale (the radius, or the farthest
// reach of the scene's bounds when the radius is larger), so that the fragment
// program normalizes vectors near unit length however large the radius or far plane.
constexpr int vp_vector_scale = 16;

// Environment parameters of the engine's fragment programs.
constexpr int fp_light_color = 0; // color * intensity
constexpr int fp_ambient = 1;
// x: 2^exposure_ev. Light colors, ambient and constant emissive colors come
// already exposed; only an emissive texture is scaled in the program, by a MAD
// where the unexposed program had an ADD.
constexpr int fp_exposure = 2;

// Local parameters of the engine's fragment programs: per-material constants.
constexpr int fp_material = 0; // x specular power, y parallax scale, z parallax bias
constexpr int fp_diffuse = 1;  // constant diffuse color
constexpr int fp_gloss = 2;    // constant gloss color
constexpr int fp_emissive = 3; // constant emissive color
constexpr int fp_normal = 4;   // constant tangent-space normal
constexpr int fp_height = 5;   // x: constant height

} // namespace lanterne::binding

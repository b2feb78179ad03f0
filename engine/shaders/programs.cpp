#include "shaders/programs.h"

#include "scene/color.h"

#include "shaders/bindings.h"

#include <sstream>

namespace lanterne {

const char* surface_view_name(SurfaceView view) {
    switch (view) {
    case SurfaceView::Lit:
        return "lit";
    case SurfaceView::Normals:
        return "normals";
    case SurfaceView::Tangents:
        return "tangents";
    case SurfaceView::Bitangents:
        return "bitangents";
    }
    return "lit";
}

namespace {

const char* source_name(Source s) {
    switch (s) {
    case Source::None:
        return "none";
    case Source::Texture:
        return "texture";
    case Source::Constant:
        return "constant";
    }
    return "?";
}

std::string env(int slot) {
    return "program.env[" + std::to_string(slot) + "]";
}
std::string local(int slot) {
    return "program.local[" + std::to_string(slot) + "]";
}
std::string texcoord(int set) {
    return "vertex.texcoord[" + std::to_string(set) + "]";
}
// Interpolants (bindings.h): written by the vertex program, read by the fragment one.
std::string out(int slot) {
    return "result.texcoord[" + std::to_string(slot) + "]";
}
std::string in(int slot) {
    return "fragment.texcoord[" + std::to_string(slot) + "]";
}
std::string texture(int unit) {
    return "texture[" + std::to_string(unit) + "]";
}

// dst.xyz = normalize(src.xyz). The MAX keeps a zero vector at zero instead of
// turning it into NaN (0 * inf), whatever the geometry (a light on a surface).
// The vertex program hands over vectors in light radii and frame rows scaled to
// a largest element of 1, so the floor is relative to the scene's own scale
// (uniform scale over 24 orders of magnitude) rather than to meters.
void normalize(std::ostringstream& p, const std::string& dst, const std::string& src) {
    p << "DP3 len.x, " << src << ", " << src << ";\n"
      << "MAX len.x, len.x, 1e-30;\n"
      << "RSQ len.x, len.x;\n"
      << "MUL " << dst << ".xyz, " << src << ", len.x;\n";
}

// t and b of the light vertex program: the tangent frame's other two axes in world
// space, unit length, signed as the scaled UVs (negative uv_scale mirrors them).
void tangent_and_bitangent(std::ostringstream& p) {
    for (const char* axis : {"t", "b"}) {
        const int attribute =
            axis[0] == 't' ? binding::texcoord_tangent : binding::texcoord_bitangent;
        for (int row = 0; row < 3; ++row)
            p << "DP3 " << axis << "."
              << "xyz"[row] << ", direction[" << row << "], " << texcoord(attribute) << ";\n";
        normalize(p, axis, axis);
    }
    p << "MUL t.xyz, t, uvScale.z;\n"
         "MUL b.xyz, b, uvScale.w;\n";
}

} // namespace

std::string LightFeatures::describe() const {
    std::string s = std::string(quality_name(quality)) + " normal=" + source_name(normal) +
                    " diffuse=" + source_name(diffuse) + " height=" + source_name(height) +
                    " gloss=" + source_name(gloss);
    if (attenuation)
        s += " attenuation";
    if (light == LightType::Spot)
        s += " spot";
    else if (light == LightType::Directional)
        s += " directional";
    if (vertex_colors)
        s += " vertex-colors";
    return s;
}

std::string AmbientFeatures::describe() const {
    return std::string("ambient diffuse=") + source_name(diffuse) +
           " emissive=" + source_name(emissive) + (vertex_colors ? " vertex-colors" : "");
}

// Outputs, the interpolants of bindings.h: uv, vertex-to-eye and vertex-to-light
// in tangent space, the attenuation texture coordinate 0.5 + (light - p) * 0.5 / r.
// The vectors are built in world space so the radius stays in world units on a
// scaled object; the tangent frame is normalized per vertex. The vectors are left
// unnormalized, so they interpolate linearly and the fragment program normalizes
// them exactly, in every tier: normalized here, they shorten between vertices and
// dimmed a room of big triangles to 16 dB (the old fast tier), for the DP3, RSQ and
// MUL per vector that cost nothing measurable per fragment.
//
// Guards, each named after the stiff case that needs it:
// - far from the origin: every position is camera-relative (the CPU subtracts
//   the eye in double), so a scene 1e7 m out keeps float's precision near the eye;
// - uniform scale: the frame's rows are scaled to a largest element of 1 and the
//   light and eye vectors are measured in lengths of the scene's own scale
//   (vp_vector_scale: half the light's radius, or of the scene's farthest reach from
//   the light or the eye when the radius is larger), so the fragment program sees
//   the same magnitudes at any scale and its normalization guard is relative, not
//   absolute;
// - a radius or far plane of 1e16 in a 10 m scene: that farthest reach keeps the
//   vectors' squared length far above the guard (1e-30), where in radii it fell
//   under it and the light went black;
// - negative uv_scale: mirroring a texture axis mirrors the tangent frame.
std::string light_vertex_program(Quality quality, LightType type, bool vertex_colors,
                                 bool tangent_space) {
    using namespace binding;
    const bool directional = type == LightType::Directional;
    std::ostringstream p;
    p << "!!ARBvp1.0\n"
         "OPTION ARB_position_invariant;\n"
      << "# " << quality_name(quality)
      << (type == LightType::Spot ? " spot"
          : directional           ? " directional"
                                  : "")
      << (tangent_space ? "" : " world-space") << "\n"
      << "PARAM model[3] = { program.env[" << vp_model_row << ".." << vp_model_row + 2 << "] };\n"
      << "PARAM direction[3] = { program.env[" << vp_direction_row << ".." << vp_direction_row + 2
      << "] };\n"
      << "PARAM normalToWorld[3] = { program.env[" << vp_normal_row << ".." << vp_normal_row + 2
      << "] };\n"
      << "PARAM light = " << env(vp_light) << ";\n"
      << "PARAM uvScale = " << env(vp_uv_scale) << ";\n"
      << "PARAM vectorScale = " << env(vp_vector_scale) << ";\n"
      << "TEMP world, t, b, n, toLight, toEye, lightTs, eyeTs, len;\n"
      << "DP4 world.x, model[0], vertex.position;\n"
         "DP4 world.y, model[1], vertex.position;\n"
         "DP4 world.z, model[2], vertex.position;\n"
      << "DP3 n.x, normalToWorld[0], " << texcoord(texcoord_normal) << ";\n"
      << "DP3 n.y, normalToWorld[1], " << texcoord(texcoord_normal) << ";\n"
      << "DP3 n.z, normalToWorld[2], " << texcoord(texcoord_normal) << ";\n";
    normalize(p, "n", "n");
    if (tangent_space)
        tangent_and_bitangent(p);
    if (directional) {
        // The direction toward the light is the same everywhere, already a unit
        // vector; the attenuation interpolant at 0.5 is "no distance" for the
        // useful-fragment count.
        p << "MOV toLight.xyz, light;\n"
             "MOV "
          << out(interpolant_attenuation) << ", 0.5;\n";
    } else {
        p << "SUB toLight.xyz, light, world;\n"
             "MAD "
          << out(interpolant_attenuation)
          << ".xyz, toLight, light.w, 0.5;\n"
             "MOV "
          << out(interpolant_attenuation)
          << ".w, 1;\n"
             // uniform scale: in units of the scene's scale (any positive factor
             // leaves the normalized vectors unchanged).
             "MUL toLight.xyz, toLight, vectorScale.x;\n";
    }
    if (type == LightType::Spot) {
        p << "PARAM spot[4] = { program.env[" << vp_spot_row << ".." << vp_spot_row + 3 << "] };\n"
          << "MOV world.w, 1;\n";
        for (int row = 0; row < 4; ++row)
            p << "DP4 " << out(interpolant_spot) << "."
              << "xyzw"[row] << ", spot[" << row << "], world;\n";
    }
    p << "MUL toEye.xyz, world, -vectorScale.y;\n";
    if (!tangent_space) {
        // No frame: the vectors as they are, and the normal beside them.
        p << "MOV lightTs.xyz, toLight;\n"
             "MOV eyeTs.xyz, toEye;\n"
             "MOV "
          << out(interpolant_normal)
          << ".xyz, n;\n"
             "MOV "
          << out(interpolant_normal) << ".w, 1;\n";
    } else
        p << "DP3 lightTs.x, toLight, t;\n"
             "DP3 lightTs.y, toLight, b;\n"
             "DP3 lightTs.z, toLight, n;\n"
             "DP3 eyeTs.x, toEye, t;\n"
             "DP3 eyeTs.y, toEye, b;\n"
             "DP3 eyeTs.z, toEye, n;\n";
    p << "MOV " << out(interpolant_light)
      << ".xyz, lightTs;\n"
         "MOV "
      << out(interpolant_light)
      << ".w, 1;\n"
         "MOV "
      << out(interpolant_eye)
      << ".xyz, eyeTs;\n"
         "MOV "
      << out(interpolant_eye) << ".w, 1;\n"
      << "MUL " << out(interpolant_uv) << ", " << texcoord(texcoord_uv) << ", uvScale;\n";
    if (vertex_colors)
        p << "MOV " << out(interpolant_color) << ", " << texcoord(texcoord_color) << ";\n";
    p << "END\n";
    return p.str();
}

// light_color * intensity * attenuation * (max(N.L, 0) * diffuse + max(N.H, 0)^power * gloss)
std::string light_fragment_program(const LightFeatures& f) {
    using namespace binding;
    std::ostringstream p;
    p << "!!ARBfp1.0\n"
      << (f.quality == Quality::Precise ? "OPTION ARB_precision_hint_nicest;\n"
                                        : "OPTION ARB_precision_hint_fastest;\n")
      << "# " << f.describe() << "\n"
      << "PARAM lightColor = " << env(fp_light_color) << ";\n"
      << "PARAM material = " << local(fp_material) << ";\n"
      << "TEMP uv, toEye, toLight, n, halfway, len, terms, color, sample;\n";
    bool needs_eye = f.height != Source::None || f.gloss != Source::None;
    normalize(p, "toLight", in(interpolant_light));
    if (needs_eye)
        normalize(p, "toEye", in(interpolant_eye));

    if (f.height == Source::Texture) {
        p << "TEX sample, " << in(interpolant_uv) << ", " << texture(unit_height) << ", 2D;\n"
          << "MAD sample.x, sample.x, material.y, material.z;\n"
          << "MAD uv, sample.x, toEye, " << in(interpolant_uv) << ";\n";
    } else if (f.height == Source::Constant) {
        p << "MAD sample.x, " << local(fp_height) << ".x, material.y, material.z;\n"
          << "MAD uv, sample.x, toEye, " << in(interpolant_uv) << ";\n";
    } else {
        p << "MOV uv, " << in(interpolant_uv) << ";\n";
    }

    if (f.normal == Source::Texture) {
        p << "TEX sample, uv, " << texture(unit_normal) << ", 2D;\n"
          << "MAD sample.xyz, sample, 2, -1;\n";
        normalize(p, "n", "sample");
    } else if (f.normal == Source::Constant) {
        p << "MOV n, " << local(fp_normal) << ";\n";
    } else if (f.tangent_space()) {
        p << "MOV n, {0, 0, 1, 0};\n";
    } else {
        normalize(p, "n", in(interpolant_normal));
    }

    // Specular through a surface: a light behind the surface, by its geometric
    // (interpolated vertex) normal or by the bumped normal, lights none of it,
    // neither diffuse nor specular. The reference applies the same gate, and it
    // is what lets the economy drop the faces a light is behind without a trace.
    p << "DP3 terms.x, n, toLight;\n";
    if (f.tangent_space()) // in world space the two normals are one
        p << "SLT terms.z, 0, toLight.z;\n"
             "SLT terms.w, 0, terms.x;\n"
             "MUL terms.w, terms.w, terms.z;\n";
    else
        p << "SLT terms.w, 0, terms.x;\n";
    p << "MUL terms.x, terms.x, terms.w;\n";
    if (f.diffuse == Source::Texture)
        p << "TEX color, uv, " << texture(unit_diffuse) << ", 2D;\n";
    else
        p << "MOV color, " << local(fp_diffuse) << ";\n";
    if (f.vertex_colors)
        p << "MUL color.xyz, color, " << in(interpolant_color) << ";\n";
    p << "MUL color.xyz, color, terms.x;\n";

    if (f.gloss != Source::None) {
        p << "ADD halfway.xyz, toLight, toEye;\n";
        normalize(p, "halfway", "halfway");
        // Saturated: N.H above 1 by rounding, raised to a power of 1e30, would be Inf.
        p << "DP3_SAT terms.y, n, halfway;\n"
             "POW terms.y, terms.y, material.x;\n"
             "MUL terms.y, terms.y, terms.w;\n";
        if (f.gloss == Source::Texture)
            p << "TEX sample, uv, " << texture(unit_gloss) << ", 2D;\n";
        else
            p << "MOV sample, " << local(fp_gloss) << ";\n";
        p << "MAD color.xyz, sample, terms.y, color;\n";
    }

    p << "MUL color.xyz, color, lightColor;\n";
    if (f.light == LightType::Spot) {
        // The image at (s / q, t / q), clamped to its edge, times the pyramid's
        // mask: 0 <= s <= q and 0 <= t <= q, q > 0 (black outside, as the reference).
        p << "TEMP spot, inside;\n"
          << "MOV spot, " << in(interpolant_spot) << ";\n"
          << "TXP sample, spot, " << texture(unit_spot) << ", 2D;\n"
          << "MUL color.xyz, color, sample;\n"
          << "SGE inside.xy, spot, 0;\n"
             "SGE inside.zw, spot.w, spot.xxxy;\n"
             "MUL inside.xy, inside, inside.zwzw;\n"
             "MUL inside.x, inside.x, inside.y;\n"
             "SLT inside.y, 0, spot.w;\n"
             "MUL inside.x, inside.x, inside.y;\n"
             "MUL color.xyz, color, inside.x;\n";
        // Doom 3's falloff along the axis, 1 - (depth / radius)^2, analytic in every tier.
        if (f.attenuation)
            p << "MAD_SAT inside.y, -spot.z, spot.z, 1;\n"
                 "MUL color.xyz, color, inside.y;\n";
    } else if (f.light == LightType::Directional) {
        // No falloff: the light is as strong everywhere.
    } else if (f.attenuation && computes_attenuation(f.quality)) {
        // (attenuation interpolant - 0.5) * 2 is the light vector in radius units: 1 - (d/r)^2.
        p << "SUB sample.xyz, " << in(interpolant_attenuation)
          << ", 0.5;\n"
             "DP3 sample.x, sample, sample;\n"
             "MAD_SAT sample.x, sample.x, -4, 1;\n"
             "MUL color.xyz, color, sample.x;\n";
    } else if (f.attenuation) {
        p << "TEX sample, " << in(interpolant_attenuation) << ", " << texture(unit_attenuation)
          << ", 3D;\n"
          << "MUL color.xyz, color, sample.x;\n";
    }
    p << "MOV result.color.xyz, color;\n"
         "MOV result.color.w, 1;\n"
         "END\n";
    return p.str();
}

std::string ambient_vertex_program(bool vertex_colors) {
    using namespace binding;
    std::ostringstream p;
    p << "!!ARBvp1.0\n"
         "OPTION ARB_position_invariant;\n"
      << "MUL " << out(interpolant_uv) << ", " << texcoord(texcoord_uv) << ", " << env(vp_uv_scale)
      << ";\n";
    if (vertex_colors)
        p << "MOV " << out(interpolant_color) << ", " << texcoord(texcoord_color) << ";\n";
    p << "END\n";
    return p.str();
}

// ambient * diffuse + emissive
std::string ambient_fragment_program(const AmbientFeatures& f) {
    using namespace binding;
    std::ostringstream p;
    p << "!!ARBfp1.0\n"
      << "# " << f.describe() << "\n"
      << "TEMP color, emissive;\n";
    if (f.diffuse == Source::Texture)
        p << "TEX color, " << in(interpolant_uv) << ", " << texture(unit_diffuse) << ", 2D;\n";
    else
        p << "MOV color, " << local(fp_diffuse) << ";\n";
    if (f.vertex_colors)
        p << "MUL color.xyz, color, " << in(interpolant_color) << ";\n";
    p << "MUL color.xyz, color, " << env(fp_ambient) << ";\n";
    if (f.emissive == Source::Texture) {
        p << "TEX emissive, " << in(interpolant_uv) << ", " << texture(unit_emissive) << ", 2D;\n"
          << "MAD color.xyz, emissive, " << env(fp_exposure) << ".x, color;\n";
    } else if (f.emissive == Source::Constant) {
        p << "ADD color.xyz, color, " << local(fp_emissive) << ";\n";
    }
    p << "MOV result.color.xyz, color;\n"
         "MOV result.color.w, 1;\n"
         "END\n";
    return p.str();
}

std::string resolve_vertex_program() {
    return "!!ARBvp1.0\n"
           "MOV result.position, vertex.position;\n"
           "MOV result.texcoord[0], vertex.texcoord[0];\n"
           "END\n";
}

// The float sum, already exposed, through the tone curve, then encoded. Only
// the curve in use is generated; "clamp" is the saturation of the last MOV.
// `keep_non_finite`, for a float destination (the render that counts NaN and
// Inf): a non-finite input, and a value the curve itself made non-finite, stay
// non-finite in the output, where the clamps would have made them a color. The
// curves clamp their input first (scene/color.h), so a finite input never does.
std::string resolve_fragment_program(ToneCurve tone, ColorEncoding output, bool keep_non_finite) {
    std::ostringstream p;
    p.precision(9); // the curves' constants and 1 / 2.4 to float precision
    p << "!!ARBfp1.0\n"
      << "# resolve: tone " << tone_curve_names()[static_cast<std::size_t>(tone)] << ", output "
      << color_encoding_names()[static_cast<std::size_t>(output)] << "\n"
      << "TEMP c, n, d, e, f, raw;\n"
      << "TEX c, fragment.texcoord[0], texture[0], 2D;\n";
    if (keep_non_finite) // f: 0 where finite, -1 for NaN (every comparison false) and +-Inf
        p << "MOV raw, c;\n"
          << "ABS f.xyz, c;\n"
          << "SLT f.xyz, f, 3.4e38;\n"
          << "SUB f.xyz, f, 1;\n";
    p << "MAX c.xyz, c, 0;\n";
    auto divide = [&p](const char* by) { // c.xyz = n.xyz / by.xyz; RCP is scalar
        for (char axis : {'x', 'y', 'z'})
            p << "RCP d." << axis << ", " << by << "." << axis << ";\n";
        p << "MUL c.xyz, n, d;\n";
    };
    if (tone == ToneCurve::Reinhard) { // x / (1 + x)
        p << "MIN c.xyz, c, " << reinhard_input_limit << ";\n"
          << "MOV n.xyz, c;\n"
          << "ADD e.xyz, c, 1;\n";
        divide("e");
    } else if (tone == ToneCurve::Aces) { // x (a x + b) / (x (c x + d) + e)
        p << "MIN c.xyz, c, " << aces_input_limit << ";\n"
          << "MAD n.xyz, c, " << aces_a << ", " << aces_b << ";\n"
          << "MUL n.xyz, n, c;\n"
          << "MAD e.xyz, c, " << aces_c << ", " << aces_d << ";\n"
          << "MAD e.xyz, e, c, " << aces_e << ";\n";
        divide("e");
    }
    if (output == ColorEncoding::Srgb) {
        // 12.92 x below 0.0031308, else 1.055 x^(1/2.4) - 0.055 (POW is scalar).
        p << "MIN c.xyz, c, 1;\n"
          << "MUL n.xyz, c, 12.92;\n";
        for (char axis : {'x', 'y', 'z'})
            p << "POW e." << axis << ", c." << axis << ", {" << 1.0 / 2.4 << "}.x;\n";
        p << "MAD e.xyz, e, 1.055, -0.055;\n"
          << "SUB d.xyz, c, 0.0031308;\n"
          << "CMP c.xyz, d, n, e;\n";
    }
    if (keep_non_finite) // what the resolve made non-finite stays so too
        p << "ABS e.xyz, c;\n"
          << "SLT e.xyz, e, 3.4e38;\n"
          << "SUB e.xyz, e, 1;\n"
          << "MOV_SAT d.xyz, c;\n"
          << "CMP c.xyz, e, c, d;\n"
          << "CMP result.color.xyz, f, raw, c;\n";
    else
        p << "MOV_SAT result.color.xyz, c;\n";
    p << "MOV result.color.w, c.w;\n"
      << "END\n";
    return p.str();
}

std::string useful_fragment_program(LightType type) {
    using namespace binding;
    if (type != LightType::Point) {
        // Facing the light (the light interpolant's z, along the surface normal) and,
        // for a spot, inside its pyramid (0 <= s, t <= q, q > 0), short of its falloff's
        // end (r = depth / radius below 1) and where its image is not black.
        std::ostringstream p;
        p << "!!ARBfp1.0\n"
             "TEMP t;\n"
             "MOV t.y, "
          << in(interpolant_light) << ".z;\n";
        if (type == LightType::Spot)
            p << "TEMP spot, sample;\n"
                 "MOV spot, "
              << in(interpolant_spot)
              << ";\n"
                 "KIL spot.xyww;\n"
                 "SUB t.zw, spot.w, spot.xxxy;\n"
                 "KIL t.zwww;\n"
                 "MAD t.x, -spot.z, spot.z, 1;\n"
                 "TXP sample, spot, "
              << texture(unit_spot)
              << ", 2D;\n"
                 "MAX sample.x, sample.x, sample.y;\n"
                 "MAX t.z, sample.x, sample.z;\n"
                 "SUB t.xyz, t, 1e-6;\n"
                 "KIL t.xyzz;\n";
        else
            p << "SUB t.y, t.y, 1e-6;\n"
                 "KIL t.yyyy;\n";
        p << "MOV result.color, 0;\n"
             "END\n";
        return p.str();
    }
    // The attenuation interpolant minus 0.5 is half the light vector in radius
    // units; the light interpolant's z, the light vector along the surface normal.
    return "!!ARBfp1.0\n"
           "TEMP t;\n"
           "SUB t.xyz, " +
           in(interpolant_attenuation) +
           ", 0.5;\n"
           "DP3 t.x, t, t;\n"
           "MAD t.x, t.x, -4, 1;\n"
           "MOV t.y, " +
           in(interpolant_light) +
           ".z;\n"
           "SUB t.xy, t, 1e-6;\n"
           "KIL t.xyyy;\n"
           "MOV result.color, 0;\n"
           "END\n";
}

std::string shadow_volume_vertex_program(bool directional) {
    std::ostringstream p;
    p << "!!ARBvp1.0\n"
      << (directional ? "# shadow volume: w = 0 extrudes along the light's direction\n"
                      : "# shadow volume: w = 0 extrudes away from the light\n")
      << "PARAM mvp[4] = { state.matrix.mvp };\n"
      << "PARAM light = " << env(binding::vp_shadow_light) << ";\n"
      << "TEMP p, far;\n"
         // 1 - w is 0 for a point on the mesh, which keeps it exactly: p + (-light) * 0.
         "SUB far.x, 1, vertex.position.w;\n";
    if (directional) // every far vertex is the one point at infinity, -light
        p << "MUL p.xyz, vertex.position, vertex.position.w;\n"
             "MAD p.xyz, -light, far.x, p;\n";
    else
        p << "MAD p.xyz, -light, far.x, vertex.position;\n";
    p << "MOV p.w, vertex.position.w;\n"
         "DP4 result.position.x, mvp[0], p;\n"
         "DP4 result.position.y, mvp[1], p;\n"
         "DP4 result.position.z, mvp[2], p;\n"
         "DP4 result.position.w, mvp[3], p;\n"
         "END\n";
    return p.str();
}

std::string marker_vertex_program() {
    return "!!ARBvp1.0\n"
           "OPTION ARB_position_invariant;\n"
           "MOV result.color, vertex.color;\n"
           "END\n";
}

std::string marker_fragment_program() {
    return "!!ARBfp1.0\n"
           "MOV result.color, fragment.color;\n"
           "END\n";
}

std::string surface_view_vertex_program(SurfaceView view) {
    using namespace binding;
    // A normal transforms by the inverse transpose, the tangent and bitangent by
    // the model's 3x3, as in the light vertex program.
    const bool normal = view == SurfaceView::Normals;
    const int rows = normal ? vp_normal_row : vp_direction_row;
    const int set = normal                          ? texcoord_normal
                    : view == SurfaceView::Tangents ? texcoord_tangent
                                                    : texcoord_bitangent;
    std::ostringstream p;
    p << "!!ARBvp1.0\n"
         "OPTION ARB_position_invariant;\n"
      << "# " << surface_view_name(view) << "\n"
      << "PARAM rows[3] = { program.env[" << rows << ".." << rows + 2 << "] };\n"
      << "PARAM uvScale = " << env(vp_uv_scale) << ";\n"
      << "TEMP v, len;\n"
      << "DP3 v.x, rows[0], " << texcoord(set) << ";\n"
      << "DP3 v.y, rows[1], " << texcoord(set) << ";\n"
      << "DP3 v.z, rows[2], " << texcoord(set) << ";\n";
    normalize(p, "v", "v");
    if (view == SurfaceView::Tangents)
        p << "MUL v.xyz, v, uvScale.z;\n";
    else if (view == SurfaceView::Bitangents)
        p << "MUL v.xyz, v, uvScale.w;\n";
    p << "MAD result.color.xyz, v, 0.5, 0.5;\n"
         "MOV result.color.w, 1;\n"
         "END\n";
    return p.str();
}

} // namespace lanterne

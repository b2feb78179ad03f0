// Content users bring (issue 21): OBJ vertex colours drawn in the ambient and light
// passes (a program variant only meshes with colours pay for) and in the reference,
// and a model whose UVs cannot give a tangent frame shaded like its normals.
#include "support/gl_support.h"

#include "backend/backend.h"
#include "reference/reference.h"
#include "renderer/renderer.h"
#include "scene/state.h"

#include <cstdio>
#include <map>
#include <memory>
#include <string>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;
const Quality kTiers[] = {Quality::Fast, Quality::Tutorial, Quality::Precise};

std::string content(const std::string& name) {
    return data_path("content/" + name);
}

FrameView view_of(const Scene& scene) {
    return {camera_at(scene.camera, 0.0), W, H, 0.0};
}

// The flat quads by the ambient pass alone (ambient 1, a white material): every pixel
// of the left quad is its vertex colour (0.8, 0.4, 0.2), 204 102 51 in 8 bits, in a
// linear scene and in an sRGB one (decoded at load, encoded by the output: the same
// bytes). Before issue 21 the colours were dropped: 255 255 255.
TEST(VertexColors, TheAmbientPassShowsEachVertexColour) {
    for (const char* encoding : {"linear", "srgb"}) {
        Scene scene = load(content("colored_flat.json"));
        if (std::string(encoding) == "srgb") {
            // The same scene with sRGB colour textures and output.
            scene = load(content("colored_flat_srgb.json"));
        }
        for (Quality q : kTiers) {
            SCOPED_TRACE(std::string(encoding) + " " + quality_name(q));
            const Picture frame = render_frame(scene, tier(q), view_of(scene));
            std::size_t left = 0;
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W / 2; ++x) {
                    if (frame.at(x, y, 0) == 0 && frame.at(x, y, 1) == 0 && frame.at(x, y, 2) == 0)
                        continue; // the background
                    ++left;
                    // 1 level: the float interpolant and the sRGB round trip's rounding.
                    ASSERT_NEAR(frame.at(x, y, 0), 204, 1) << x << "," << y;
                    ASSERT_NEAR(frame.at(x, y, 1), 102, 1) << x << "," << y;
                    ASSERT_NEAR(frame.at(x, y, 2), 51, 1) << x << "," << y;
                }
            EXPECT_GT(left, std::size_t(W * H / 20)) << "the left quad covers a good part";
        }
    }
}

struct Bounds {
    const char* scene;
    // Lowest PSNR (dB) per tier (fast, tutorial, precise): about 3 dB under the value
    // measured on llvmpipe (Mesa 22.3.6, x86-64), written beside it with the value
    // before issue 21.
    double bound[3];
};

// Each tier against the reference, which interpolates the same colours.
void expect_within_bounds(const Bounds& b) {
    const Scene scene = load(content(b.scene));
    const FrameView view = view_of(scene);
    const ReferenceImage reference = render_reference(scene, view.camera, 0.0, W, H);
    for (int t = 0; t < 3; ++t) {
        SCOPED_TRACE(quality_name(kTiers[t]));
        const RenderSettings settings = tier(kTiers[t]);
        const std::vector<float> unclamped = render_frame_float(scene, settings, view);
        const Picture frame = render_frame(scene, settings, view);
        const ErrorReport e = compare_with_reference(frame.rgba, unclamped, reference);
        std::printf("%-18s %-8s %6.2f dB (bound %.1f)\n", b.scene, quality_name(kTiers[t]), e.psnr,
                    b.bound[t]);
        EXPECT_TRUE(e.valid()) << e.invalid_reason;
        EXPECT_EQ(e.black_mismatch_pixels, 0u);
        EXPECT_TRUE(within_bounds(e, b.bound[t])) << e.psnr;
        if (!within_bounds(e, b.bound[t]))
            save(frame, std::string("content_") + b.scene + "_" + quality_name(kTiers[t]));
    }
}

// The lit quads (sRGB, a gloss): the colours in the ambient and the light pass, the
// reference interpolating the same decoded colours. Measured: 37.26 / 63.95 / 67.07 dB
// (fast: the highlight lit per vertex on two-triangle quads, as on every big face).
// Before issue 21 both sides dropped the colours (white quads); with the GPU's colours
// and a reference without them in the light term (a planted fault): 16.73 / 17.35 /
// 17.36 dB.
TEST(VertexColors, EveryTierMatchesTheReference) {
    expect_within_bounds({"colored_lit.json", {63.0, 61.0, 64.0}}); // fast 66.42 since issue 22
}

// The knot with broken UVs (every vt 0 or 0.1). Before: 35.56 / 34.51 / 34.51 dB,
// lumpy (frames 90 degrees apart on neighbouring vertices). Measured: 33.26 / 49.65 /
// 49.79; the same knot with good UVs gives 33.84 / 49.6 in fast / tutorial: the fast
// tier's figure is its per-vertex lighting of an 8-sided tube, not the frames.
TEST(BrokenUVs, TheKnotShadesLikeItsNormalsInEveryTier) {
    // 33.3 / 49.1 / 49.2 dB before issue 22 (tangents derived from the normals twist
    // across the tube's triangles, and lighting in that frame bent the shading), 63.39
    // / 62.52 / 66.60 lit in world space.
    expect_within_bounds({"knot.json", {60.0, 59.5, 63.5}});
}

// What each scene's reported programs cost, summed: a scene without vertex colours pays
// nothing for them. The counts are those of the build before issue 21 (the capture
// report's native_instructions, llvmpipe); they depend on the driver, so this runs
// only where it is the one they were taken on.
int total_instructions(const Scene& scene, Quality q, std::map<std::string, int>* by_features) {
    Diagnostics diag;
    RenderSettings settings = tier(q);
    std::unique_ptr<Renderer> renderer = Renderer::create(scene, settings, diag);
    EXPECT_TRUE(renderer) << diag.to_string();
    if (!renderer)
        return 0;
    int sum = 0;
    for (const ProgramReport& p : renderer->programs()) {
        sum += p.native_instructions;
        if (by_features)
            (*by_features)[p.name + "|" + p.features] = p.native_instructions;
    }
    return sum;
}

TEST(VertexColors, ScenesWithoutThemPayNothing) {
    const std::string renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    if (renderer.find("llvmpipe") == std::string::npos)
        GTEST_SKIP() << "counts taken on llvmpipe, this is " << renderer;
    struct Expected {
        std::string scene;
        // fast, tutorial, precise, as before issue 21, but for issue 22: fast is the
        // tutorial's programs with precise's computed attenuation, and materials
        // without a normal map or parallax light in world space (a vertex program
        // of their own beside the tangent-space one)
        int instructions[3];
    };
    const Expected expected[] = {{source_path("configs/gold.json"), {133, 129, 133}},
                                 {content("knot.json"), {111, 109, 111}}};
    for (const Expected& e : expected)
        for (int t = 0; t < 3; ++t) {
            SCOPED_TRACE(e.scene + " " + quality_name(kTiers[t]));
            std::map<std::string, int> programs;
            EXPECT_EQ(total_instructions(load(e.scene), kTiers[t], &programs), e.instructions[t]);
            for (const auto& [name, count] : programs)
                EXPECT_EQ(name.find("vertex-colors"), std::string::npos) << name;
        }
    // With colours: each variant that reads them costs one instruction more than the
    // same variant without (the MUL in the fragment program, the MOV in the vertex one).
    for (Quality q : kTiers) {
        SCOPED_TRACE(quality_name(q));
        std::map<std::string, int> programs;
        total_instructions(load(content("colored_lit.json")), q, &programs);
        int colored = 0;
        for (const auto& [name, count] : programs) {
            const std::size_t at = name.find("vertex-colors");
            if (at == std::string::npos)
                continue;
            ++colored;
            // "light fragment|tutorial ... vertex-colors", "ambient vertex|vertex-colors"
            std::string plain = name.substr(0, at);
            if (plain.back() == ' ')
                plain.pop_back();
            ASSERT_TRUE(programs.count(plain)) << name << " without colours: " << plain;
            EXPECT_EQ(count, programs[plain] + 1) << name;
        }
        EXPECT_EQ(colored, 4) << "light and ambient, vertex and fragment";
    }
}

} // namespace
} // namespace lanterne::test

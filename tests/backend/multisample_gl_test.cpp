// Multisampling (issue 21: edges without stairs): the multisampled target and its
// sample positions, no such target at one sample, the stencil passes (shadow volumes,
// light volumes) per sample against the reference supersampled at the GL's positions,
// and an invariance: a frame without edges is the same with and without samples.
#include "support/gl_support.h"

#include "backend/backend.h"
#include "gl/gl.h"
#include "reference/reference.h"
#include "renderer/renderer.h"
#include "scene/color.h"
#include "scene/state.h"
#include "support/quad_scene.h"

#include <cmath>
#include <cstdio>
#include <memory>

namespace lanterne::test {
namespace {

constexpr int W = 160, H = 120;

struct Frame {
    Picture picture;
    std::vector<float> floats;         // the same frame into a float target
    std::vector<glm::dvec2> positions; // the reference's, from the renderer's target
    int multisample_targets = 0;
    int samples = 0; // as the GL gave them; 0 without a multisampled target
};

// One frame into an 8-bit target (sRGB for sRGB output) and into a float one, with
// the sample positions the renderer's multisampled target reports.
Frame render_aa(const Scene& scene, RenderSettings settings, int antialias, int width = W,
                int height = H) {
    settings.antialias = antialias;
    Frame f;
    Diagnostics diag;
    std::unique_ptr<Renderer> renderer = Renderer::create(scene, settings, diag);
    EXPECT_TRUE(renderer) << diag.to_string();
    if (!renderer)
        return f;
    const FrameView view{camera_at(scene.camera, 0.0), width, height, 0.0};
    gl::RenderTarget target, floats;
    std::string error;
    EXPECT_TRUE(target.create(
        width, height, gl::output_color_format(scene.color.output == ColorEncoding::Srgb), &error))
        << error;
    EXPECT_TRUE(floats.create(width, height, GL_RGBA32F, &error)) << error;
    target.bind();
    renderer->render(view);
    f.picture = {width, height, target.read_rgba8()};
    const gl::MultisampleTarget& samples = renderer->back_end().multisample_target();
    f.samples = samples ? samples.samples() : 0;
    f.positions = sample_positions_for(samples ? samples.samples() : 1,
                                       samples ? samples.sample_positions() : std::vector<float>{});
    floats.bind();
    renderer->render(view);
    f.floats = floats.read_rgba32f();
    f.multisample_targets = renderer->back_end().multisample_targets();
    EXPECT_EQ(gl::take_error(), GLenum(GL_NO_ERROR));
    gl::RenderTarget::bind_default();
    return f;
}

// The frame against the reference at its sample positions; `flipped`, when given,
// receives the figures with the silhouettes' exclusion the other way (for the
// measurements in the report, not for bounds).
ErrorReport against_reference(const Scene& scene, const Frame& f, ErrorReport* flipped = nullptr,
                              int width = W, int height = H) {
    ReferenceOptions options;
    options.sample_positions = f.positions;
    ReferenceImage reference =
        render_reference(scene, camera_at(scene.camera, 0.0), 0.0, width, height, options);
    const ErrorReport e = compare_with_reference(f.picture.rgba, f.floats, reference);
    if (flipped) {
        reference.exclude_silhouettes = !reference.exclude_silhouettes;
        *flipped = compare_with_reference(f.picture.rgba, f.floats, reference);
    }
    return e;
}

const Quality tiers[] = {Quality::Fast, Quality::Tutorial, Quality::Precise};

} // namespace

TEST(MultisampleGl, SamplePositionsAreTheStandardTable) {
    for (int n : {2, 4, 8}) {
        if (gl::supported_samples(n) != n)
            continue; // beyond GL_MAX_SAMPLES
        gl::MultisampleTarget target;
        std::string error;
        ASSERT_TRUE(target.create(8, 8, n, GL_RGBA8, &error)) << error;
        if (target.samples() != n)
            continue; // a driver free to give more: its positions are used as given
        ASSERT_EQ(target.sample_positions().size(), std::size_t(2 * n));
        const std::vector<glm::dvec2> table = standard_sample_positions(n);
        for (int s = 0; s < n; ++s) {
            EXPECT_FLOAT_EQ(target.sample_positions()[2 * s], float(table[s].x)) << n << " " << s;
            EXPECT_FLOAT_EQ(target.sample_positions()[2 * s + 1], float(table[s].y))
                << n << " " << s;
        }
        EXPECT_EQ(sample_positions_for(n, target.sample_positions()), table);
    }
}

TEST(MultisampleGl, OneSampleMakesNoMultisampledTarget) {
    const Scene scene = load(data_path("gl/shadow.json"));
    for (Quality q : tiers) {
        const Frame one = render_aa(scene, tier(q), 1);
        EXPECT_EQ(one.multisample_targets, 0) << quality_name(q);
        EXPECT_TRUE(one.positions.empty());
        if (gl::max_samples() < 4)
            continue;
        const Frame four = render_aa(scene, tier(q), 4);
        // One for the 8-bit target, one for the float one: an 8-bit tier draws into
        // either's format; the precise tier always sums in floats.
        EXPECT_EQ(four.multisample_targets, q == Quality::Precise ? 1 : 2) << quality_name(q);
        EXPECT_GE(four.samples, 4);
        EXPECT_EQ(four.positions.size(), std::size_t(four.samples));
    }
}

TEST(MultisampleGl, MoreSamplesThanTheGlHasAreLoweredWithAWarning) {
    const Scene scene = load(data_path("gl/shadow.json"));
    RenderSettings settings = tier(Quality::Tutorial);
    settings.antialias = 8;
    Diagnostics diag;
    std::unique_ptr<Renderer> renderer = Renderer::create(scene, settings, diag);
    ASSERT_TRUE(renderer);
    EXPECT_EQ(renderer->settings().antialias, gl::supported_samples(8));
    const std::vector<Diagnostic> warnings = diag.warnings();
    if (gl::max_samples() >= 8) {
        EXPECT_TRUE(warnings.empty()) << diag.warnings_to_string();
        return;
    }
    ASSERT_EQ(warnings.size(), 1u) << diag.warnings_to_string();
    EXPECT_EQ(warnings[0].path, "/antialias");
    EXPECT_NE(warnings[0].message.find("antialias 8 is more samples than this GL "
                                       "multisamples (GL_MAX_SAMPLES "),
              std::string::npos)
        << warnings[0].message;
}

// The stencil per sample: shadow volumes count and light volumes mark each sample,
// so the shadowed slab at 4 samples matches the reference supersampled at the same
// positions, silhouettes and shadow edges compared, in every tier and both output
// encodings, with the light volumes forced on.
TEST(MultisampleGl, ShadowsAndLightVolumesPerSampleMatchTheSupersampledReference) {
    if (gl::max_samples() < 4)
        GTEST_SKIP() << "GL_MAX_SAMPLES " << gl::max_samples();
    Scene scene = load(data_path("gl/shadow.json"));
    // Lowest PSNR (dB) per output encoding and tier, about 3 dB under the value
    // measured on llvmpipe (Mesa 22.3.6, 4 samples) when set. Measured, linear:
    // 29.69 / 59.94 / 61.81 (fast lights per vertex: 29.30 at one sample); sRGB:
    // 27.53 / 60.62 / 62.38. Constant materials: the shading point and the
    // resolve's space are the next tests'; this one holds the stencil passes.
    // Fast since issue 22 (per fragment): 59.70 linear, 62.18 sRGB at 4 samples.
    const double bounds[2][3] = {{56.5, 56.9, 58.8}, {59.0, 57.5, 59.3}};
    for (int t = 0; t < 6; ++t) {
        const bool srgb = t >= 3;
        const Quality q = tiers[t % 3];
        scene.color.output = srgb ? ColorEncoding::Srgb : ColorEncoding::Linear;
        RenderSettings settings = tier(q);
        settings.light_volumes = RenderSettings::LightVolumes::On;
        const Frame one = render_aa(scene, settings, 1);
        const Frame four = render_aa(scene, settings, 4);
        ErrorReport e1_in, e4_out;
        const ErrorReport e1 = against_reference(scene, one, &e1_in);
        const ErrorReport e4 = against_reference(scene, four, &e4_out);
        std::printf("%s %s: aa1 %.2f dB (silhouettes out, %zu px excluded), %.2f (in); "
                    "aa4 %.2f dB (in, %zu px excluded), %.2f (out)\n",
                    quality_name(q), srgb ? "srgb" : "linear", e1.psnr, e1.excluded_pixels,
                    e1_in.psnr, e4.psnr, e4.excluded_pixels, e4_out.psnr);
        EXPECT_TRUE(within_bounds(e4, bounds[srgb][t % 3]))
            << quality_name(q) << (srgb ? " srgb: " : ": ") << e4.psnr << " dB "
            << e4.invalid_reason;
        // Only the shadow's edge band is left out with samples: no silhouette.
        EXPECT_EQ(e4.excluded_pixels, e4.shadow_boundary_pixels);
    }
}

// Multisampling shades once per pixel and triangle, at the pixel's center: the
// reference shades each sample's surface there too, so on textured and bump-mapped
// walls (tutorial.json, minified without mipmaps) the error still measures the
// lighting. Measured on llvmpipe, 4 samples: 52.12 dB; the reference
// shading each sample at its own point (true supersampling) gave 27.42.
TEST(MultisampleGl, TexturedSurfacesAreShadedAtThePixelCenterAsTheGlShadesThem) {
    if (gl::max_samples() < 4)
        GTEST_SKIP() << "GL_MAX_SAMPLES " << gl::max_samples();
    const Scene scene = load(source_path("configs/tutorial.json"));
    const Frame four = render_aa(scene, tier(Quality::Tutorial), 4);
    const ErrorReport e = against_reference(scene, four);
    std::printf("tutorial.json tutorial aa4 at %dx%d: %.2f dB\n", W, H, e.psnr);
    EXPECT_TRUE(within_bounds(e, 49.0)) << e.psnr << " dB " << e.invalid_reason;
}

// A white quad lit by an ambient of 1 on black, sRGB output: in a 5x5 frame from
// z = 2 with 90 degrees of view its right edge crosses column 3 at x = 0.75.
Scene white_quad_srgb() {
    return test::ambient_quad_scene(1.0f, ColorEncoding::Srgb);
}

// The resolve averages linear values, as the reference: an edge pixel 3/4 covered
// by white is srgb(0.75) = 225, not 3/4 of 255 (191, the average of encoded bytes),
// in the tiers that write the sRGB target directly (GL_FRAMEBUFFER_SRGB on for the
// blit) and in the precise one (the float sum resolved, then encoded).
TEST(MultisampleGl, TheSrgbResolveAveragesLinearValues) {
    if (gl::max_samples() < 4)
        GTEST_SKIP() << "GL_MAX_SAMPLES " << gl::max_samples();
    const Scene scene = white_quad_srgb();
    for (Quality q : tiers) {
        RenderSettings settings = tier(q);
        settings.antialias = 4;
        const Picture p = render_frame(scene, settings, {camera_at(scene.camera, 0.0), 5, 5, 0.0});
        ASSERT_EQ(p.width, 5);
        const int expected = int(std::lround(255.0 * linear_to_srgb(0.75)));
        // One level: 8-bit rounding of each sample and of the mean.
        EXPECT_NEAR(p.at(3, 2, 0), expected, 1) << quality_name(q);
        EXPECT_EQ(p.at(2, 2, 0), 255) << quality_name(q);
    }
}

// A frame without edges: the floor filling the view, lit through a light volume.
// Every sample of a pixel sees the same surface, so the resolve of 4 samples is the
// one-sample frame up to rounding, in every tier and in both output encodings.
TEST(MultisampleGl, AFrameWithoutEdgesIsTheSameWithSamples) {
    if (gl::max_samples() < 4)
        GTEST_SKIP() << "GL_MAX_SAMPLES " << gl::max_samples();
    Scene scene = load(data_path("gl/floor.json"));
    scene.camera.position = {0.0, 4.0, 0.0}; // the 10 m floor fills the view
    for (ColorEncoding output : {ColorEncoding::Linear, ColorEncoding::Srgb}) {
        scene.color.output = output;
        for (Quality q : tiers) {
            RenderSettings settings = tier(q);
            settings.light_volumes = RenderSettings::LightVolumes::On;
            const Picture one = render_aa(scene, settings, 1).picture;
            const Picture four = render_aa(scene, settings, 4).picture;
            const Difference d = compare(one, four, 1);
            // Rounding: a sample's interpolants differ from the center's in the last
            // float bits, which moves a channel by one 8-bit level at most.
            EXPECT_LE(d.max, 1) << quality_name(q)
                                << (output == ColorEncoding::Srgb ? " srgb" : "");
        }
    }
}

// Not a test: the report's figures for configs/tutorial.json at 320x240 (run with
// --gtest_also_run_disabled_tests): PSNR per tier and sample count, silhouettes in
// and out of the comparison.
TEST(MultisampleGl, DISABLED_MeasureTutorial) {
    const Scene scene = load(source_path("configs/tutorial.json"));
    for (Quality q : tiers)
        for (int n : {1, 2, 4, 8}) {
            if (gl::supported_samples(n) < n)
                continue;
            const Frame f = render_aa(scene, tier(q), n, 320, 240);
            ErrorReport flipped;
            const ErrorReport e = against_reference(scene, f, &flipped, 320, 240);
            std::printf("tutorial.json %s aa%d (%d samples): %.2f dB silhouettes %s (%zu px "
                        "excluded), %.2f dB %s\n",
                        quality_name(q), n, f.samples, e.psnr, n > 1 ? "in" : "out",
                        e.excluded_pixels, flipped.psnr, n > 1 ? "out" : "in");
        }
}

} // namespace lanterne::test

// The depth range at its edges (issue 19, classes 5 and 6): the camera exactly on a
// caster's vertex or edge, and a near / far of 1e-6 / 1e9, each in every tier
// against the double-precision reference and against its clean base scene (the
// camera 1e-3 off the caster; near 0.05 and far 100), and the invariances a
// comparison with the reference cannot see: the economy on against off, reversed
// depth against standard where both separate the depths.
#include "support/gl_support.h"
#include "support/scene_edits.h"

#include "backend/back_end.h"
#include "frontend/plan.h"
#include "reference/reference.h"
#include "renderer/renderer.h"
#include "scene/state.h"

#include <cstdio>
#include <functional>
#include <string>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;

std::string stability(const std::string& name) {
    return data_path("stability/" + name);
}

const Quality all_tiers[] = {Quality::Fast, Quality::Tutorial, Quality::Precise};

// ---- the scenes ----

// caster_vertex.json: a 12-triangle box above a floor, a shadowed lamp above it; the
// camera on the box's top corner, looking across the box at its shadow (depth-fail:
// the near plane is in the volume).
Scene on_vertex() {
    return load(stability("caster_vertex.json"));
}
// The same camera on the middle of the box's vertical edge below that corner.
Scene on_edge() {
    Scene scene = on_vertex();
    scene.camera.position = {0.5, 1.5, 0.5};
    return scene;
}
// The same camera in the middle of the box's face x = 0.5, looking out of it.
Scene on_a_face() {
    Scene scene = on_vertex();
    scene.camera.position = {0.5, 1.5, 0.0};
    scene.camera.target = {2.0, 0.0, -1.0};
    return scene;
}
// The camera moved 1e-3 away from the box, out of its corner (or edge, or face): no
// longer on a vertex or in the plane of any volume's triangle, it sees the same
// picture to a tenth of a pixel, but for the box's faces next to it, which it now
// sees from outside at a grazing angle (silhouettes, left out of the comparison).
Scene off_the_caster(Scene scene) {
    scene.camera.position += glm::dvec3(1e-3, 1e-3, 1e-3);
    return scene;
}
// Moved 1e-3 into the box instead: the box's faces around it are turned away and
// culled, so it sees what the camera on the corner sees.
Scene inside_the_caster(Scene scene) {
    scene.camera.position -= glm::dvec3(1e-3, 1e-3, 1e-3);
    return scene;
}

// deep_range.json: room.json with both lights shadowed, near 1e-6 and far 1e9.
Scene deep_range(bool shadows = true) {
    Scene scene = load(stability("deep_range.json"));
    for (Light& light : scene.lights)
        light.shadows = shadows;
    return scene;
}
Scene clean_range(Scene scene) {
    scene.camera.near = 0.05;
    scene.camera.far = 100.0;
    return scene;
}

struct Case {
    const char* name;
    std::function<Scene()> make, base;
    RenderSettings::LightVolumes light_volumes;
    // Lowest PSNR (dB) each tier may reach, fast, tutorial, precise: about 3 dB under
    // the value measured on llvmpipe (Mesa 22.3.6, x86-64), written beside it with
    // the value before the fix and the clean base's. Whatever the bound, a case must
    // stay within 8 dB of its base (issue 19's rule).
    double bound[3];
};

using LV = RenderSettings::LightVolumes;

// Fast bounds: about 3 dB under the fast tier's figures since issue 22, when it
// became per-fragment (the first figure of the comments below, where there is one, is
// the per-vertex tier's before it, whose bounds were loose by design).
const Case cases[] = {
    // Before: 18.64 / 33.54 / 33.55 dB, two lines of false shadow across the lit floor
    // (the volume drawn with depth clamping, which turns near clipping off: its vertex
    // at the eye reached the rasterizer with w = 0). Measured: 18.75 / 58.60 / 60.23;
    // base 18.80 / 58.64 / 60.26. Fast is the floor's two 10 m triangles lit per
    // vertex, as on every big floor (see the README's tiers).
    {"on_a_vertex",
     on_vertex,
     [] { return off_the_caster(on_vertex()); },
     LV::Auto,
     {55.0, 55.5, 57.0}},
    // Before: 19.36 / 31.04 / 31.04 dB; with near clipping alone 19.53 / 51.77 / 52.00,
    // two pixels counted by the slivers of the faces edge-on to the eye.
    // Measured: 19.53 / 59.16 / 60.61; base 19.62 / 59.24 / 60.66.
    {"on_an_edge", on_edge, [] { return off_the_caster(on_edge()); }, LV::Auto, {55.5, 56.0, 57.5}},
    // Before: 17.46 / 38.02 / 38.03 dB. Measured: 17.49 / 58.14 / 60.07; base 17.52 /
    // 58.14 / 60.07.
    {"on_a_face",
     on_a_face,
     [] { return off_the_caster(on_a_face()); },
     LV::Auto,
     {54.5, 55.0, 57.0}},
    // Before (and with near clipping alone): 18.62 / 31.33 / 31.33 dB, the box's faces
    // beside the eye, caps seen almost edge-on, pushed behind the floor by the slope
    // term of the caps' polygon offset. Measured: 18.75 / 58.58 / 60.23; base (1e-3
    // outside) 18.80 / 58.64 / 60.26.
    {"inside_the_corner",
     [] { return inside_the_caster(on_vertex()); },
     [] { return off_the_caster(on_vertex()); },
     LV::Auto,
     {55.0, 55.5, 57.0}},
    // Before: 20.65 / 21.03 / 21.03 dB, the back wall missing (light volumes marking
    // through the 24-bit depth) and the shadows in streaks. Measured: 31.44 / 53.48 /
    // 55.99, its base's to the hundredth.
    {"deep_range",
     [] { return deep_range(); },
     [] { return clean_range(deep_range()); },
     LV::Auto,
     {51.0, 50.5, 53.0}},
    // Before: 28.04 / 30.64 / 30.64 dB (the streaks alone). Measured: 31.43 / 53.48 /
    // 55.99, as its base.
    {"deep_range_light_volumes_off",
     [] { return deep_range(); },
     [] { return clean_range(deep_range()); },
     LV::Off,
     {51.0, 50.5, 53.0}},
    // Before: 20.65 / 21.03 / 21.03 dB. Measured: 31.44 / 53.48 / 55.99, as its base.
    {"deep_range_light_volumes_on",
     [] { return deep_range(); },
     [] { return clean_range(deep_range()); },
     LV::On,
     {51.0, 50.5, 53.0}},
    // Before: 21.03 / 21.44 / 21.44 dB. Measured: 31.44 / 53.37 / 55.92, as its base.
    {"deep_range_unshadowed",
     [] { return deep_range(false); },
     [] { return clean_range(deep_range(false)); },
     LV::Auto,
     {51.0, 50.5, 53.0}},
    // Before: 30.87 / 39.20 / 39.27 dB. Measured: 31.43 / 53.37 / 55.92, as its base.
    {"deep_range_unshadowed_light_volumes_off",
     [] { return deep_range(false); },
     [] { return clean_range(deep_range(false)); },
     LV::Off,
     {51.0, 50.5, 53.0}},
};

void PrintTo(const Case& c, std::ostream* out) {
    *out << c.name;
}

struct Measured {
    ErrorReport error;
    Picture frame;
};

Measured measure(const Scene& scene, const RenderSettings& settings) {
    const FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    const ReferenceImage reference = render_reference(scene, view.camera, 0.0, W, H);
    // NaN and Inf are counted on a float render of the same frame (the 8-bit one
    // cannot hold them), and in the reference, by the comparison.
    const std::vector<float> unclamped = render_frame_float(scene, settings, view);
    Measured m;
    m.frame = render_frame(scene, settings, view);
    m.error = compare_with_reference(m.frame.rgba, unclamped, reference);
    return m;
}

class DepthCase : public ::testing::TestWithParam<Case> {};

TEST_P(DepthCase, EveryTierIsFiniteWithinItsBoundAndNearItsCleanBase) {
    const Case& c = GetParam();
    const Scene scene = c.make(), base = c.base();
    for (int t = 0; t < 3; ++t) {
        SCOPED_TRACE(quality_name(all_tiers[t]));
        RenderSettings settings = tier(all_tiers[t]);
        settings.light_volumes = c.light_volumes;
        const Measured m = measure(scene, settings);
        const ErrorReport& e = m.error;
        const ErrorReport clean = measure(base, settings).error;
        std::printf("%-40s %-8s %6.2f dB (bound %.1f, base %.2f), %zu black mismatches\n", c.name,
                    quality_name(all_tiers[t]), e.psnr, c.bound[t], clean.psnr,
                    e.black_mismatch_pixels);
        EXPECT_TRUE(e.valid()) << e.invalid_reason;
        EXPECT_EQ(e.nan_count + e.inf_count, 0u) << "the frame";
        EXPECT_EQ(e.reference_nan_count + e.reference_inf_count, 0u);
        EXPECT_EQ(e.black_mismatch_pixels, 0u);
        EXPECT_TRUE(within_bounds(e, c.bound[t])) << e.psnr;
        EXPECT_TRUE(within_bounds(e, clean.psnr - 8.0)) << e.psnr << " against " << clean.psnr;
        if (!within_bounds(e, c.bound[t]))
            save(m.frame, std::string("depth_") + c.name + "_" + quality_name(all_tiers[t]));
    }
}

INSTANTIATE_TEST_SUITE_P(DepthRange, DepthCase, ::testing::ValuesIn(cases),
                         [](const ::testing::TestParamInfo<Case>& info) {
                             return std::string(info.param.name);
                         });

// ---- invariances ----

Picture render_tier(const Scene& scene, RenderSettings settings) {
    return render_frame(scene, settings, {camera_at(scene.camera, 0.0), W, H, 0.0});
}

// expect_same (gl_support.h), printing how many pixels differ.
void expect_same_printed(const Picture& a, const Picture& b, const std::string& what) {
    const Difference d = compare(a, b);
    std::printf("%-44s %zu pixels differ, %.4f%% by more than 8 levels\n", what.c_str(),
                d.pixels_changed, 100.0 * d.fraction_over);
    expect_same(a, b, what);
}

// Before: 34% of the pixels differed by more than 8 levels, in every tier, shadowed or
// not (19,669 to 21,853 pixels changed): the light volumes and the depth-pass volumes
// of the economy against the naive depth-fail volumes, each missing other surfaces.
// Measured: at most 0.012% beyond 8 levels (2,401 pixels changed in the fast tier,
// 672 in the precise one: rounding, as at any range).
TEST(DepthRangeInvariance, EconomyOnAgainstOffAtNear1e_6AndFar1e9) {
    for (bool shadows : {true, false}) {
        const Scene scene = deep_range(shadows);
        for (Quality q : all_tiers) {
            RenderSettings economy = tier(q), naive = tier(q);
            naive.economy = false;
            expect_same_printed(render_tier(scene, economy), render_tier(scene, naive),
                                std::string("economy_") + (shadows ? "shadowed_" : "unshadowed_") +
                                    quality_name(q));
        }
    }
}

// The camera on the caster's corner sees what it sees 1e-3 inside the caster (whose
// faces there are culled). Before: 0.86% of the pixels beyond 8 levels, two lines of
// false shadow across the lit floor in each, not the same ones. Measured: 0.029%.
// The golden thresholds but the largest difference: the move shifts the shadow's
// outline by a fraction of a pixel, and a pixel on it turns from lit to shadowed.
TEST(DepthRangeInvariance, OnTheCastersCornerAgainst1e_3InsideIt) {
    for (Quality q : all_tiers) {
        const std::string what = std::string("corner_") + quality_name(q);
        const Picture on = render_tier(on_vertex(), tier(q));
        const Picture inside = render_tier(inside_the_caster(on_vertex()), tier(q));
        const Difference d = compare(on, inside);
        std::printf("%-44s %zu pixels differ, %.4f%% by more than 8 levels\n", what.c_str(),
                    d.pixels_changed, 100.0 * d.fraction_over);
        EXPECT_LT(d.mean, golden_max_mean) << what;
        EXPECT_LT(d.fraction_over, golden_max_fraction_over_8) << what;
        if (d.fraction_over >= golden_max_fraction_over_8)
            save(difference_image(on, inside), what + "_diff");
    }
}

// Where 24 bits separate the depths, reversed depth (its float depth buffer, its
// mirrored tests, its negated polygon offset and its own target) renders what
// standard depth does: with shadows, light volumes on and the caps' offset at work.
TEST(DepthRangeInvariance, ReversedDepthAgainstStandardAtAnOrdinaryRange) {
    using RD = RenderSettings::ReversedDepth;
    Scene srgb = clean_range(deep_range()); // drawn with GL_FRAMEBUFFER_SRGB, its copy too
    srgb.color.output = ColorEncoding::Srgb;
    // A sheet lit from above, whose caps lie on the surface the camera sees, and
    // turned over; the two rooms of the doorway, a depth-fail volume among them.
    const Scene square = load(data_path("gl/shadow_square.json"));
    Scene turned = square;
    turned.objects[1].rotation_deg.x = 180.0;
    const Scene doorway = load(source_path("configs/doorway.json"));
    for (const Scene& scene :
         {clean_range(deep_range()), on_vertex(), srgb, square, turned, doorway})
        for (Quality q : all_tiers) {
            RenderSettings reversed = tier(q), standard = tier(q);
            reversed.reversed_depth = RD::On;
            reversed.light_volumes = standard.light_volumes = LV::On;
            standard.reversed_depth = RD::Off;
            expect_same_printed(render_tier(scene, reversed), render_tier(scene, standard),
                                std::string("reversed_") + quality_name(q));
        }
}

// ---- the far plane, kept by the depth clear ----

// The passes' projection has no far plane: the depth the buffer is cleared to keeps
// the scene's. shadow.json's camera is 10 m above the floor, looking straight down, the
// slab's top 8.95 m from it: with far 9.5 the floor is beyond the far plane everywhere
// and the reference sees only the slab, in either depth range (a floor drawn there
// would be a black mismatch).
TEST(DepthRangeFarPlane, WhatLiesBeyondTheFarPlaneIsNotDrawn) {
    Scene scene = load(data_path("gl/shadow.json"));
    scene.camera.far = 9.5;
    using RD = RenderSettings::ReversedDepth;
    // About 3 dB under the measured 63.39 / 74.07 / 75.40 dB (the same in either range).
    const double bound[3] = {60.0, 71.0, 72.0};
    for (RD range : {RD::Off, RD::On})
        for (int t = 0; t < 3; ++t) {
            const Quality q = all_tiers[t];
            SCOPED_TRACE(std::string(quality_name(q)) + (range == RD::On ? " reversed" : ""));
            RenderSettings settings = tier(q);
            settings.reversed_depth = range;
            const Measured m = measure(scene, settings);
            std::printf("far plane %-8s %-8s %6.2f dB, %zu black mismatches\n", quality_name(q),
                        range == RD::On ? "reversed" : "standard", m.error.psnr,
                        m.error.black_mismatch_pixels);
            EXPECT_EQ(m.error.black_mismatch_pixels, 0u);
            // The corner of the frame sees only the floor, beyond the far plane.
            EXPECT_EQ(m.frame.at(2, 2, 0), 0);
            EXPECT_TRUE(within_bounds(m.error, bound[t])) << m.error.psnr;
        }
}

// ---- the choice, and the warning where there is none ----

TEST(DepthRangeChoice, TheFrameLaysReversedDepthOnlyWhereTheRatioNeedsIt) {
    const Scene deep = deep_range();
    const Scene clean = clean_range(deep);
    for (const Scene* scene : {&deep, &clean}) {
        Diagnostics diag;
        std::unique_ptr<Renderer> renderer = Renderer::create(*scene, tier(Quality::Fast), diag);
        ASSERT_TRUE(renderer) << diag.to_string();
        // llvmpipe has clip control: no warning, and the choice is the ratio's.
        ASSERT_TRUE(has_reversed_depth());
        EXPECT_TRUE(diag.empty()) << diag.to_string();
        const FramePlan plan =
            renderer->front_end().plan({camera_at(scene->camera, 0.0), W, H, 0.0});
        const bool needed = scene == &deep;
        EXPECT_EQ(plan.depth.range, needed ? DepthRange::Reversed : DepthRange::Standard);
        // A window cannot get a float depth buffer: such a frame is drawn into the back
        // end's copy of the target, in the target's format, and blitted there.
        EXPECT_EQ(plan.accumulation, Accumulation::Direct);
        EXPECT_EQ(plan.resolve, needed ? Resolve::Blit : Resolve::None);
    }
}

// Without reversed depth (a GL without clip control, here forced off), a camera
// beyond the ratio is told at load what to set.
TEST(DepthRangeChoice, WithoutReversedDepthTheLoadWarnsWithTheRatioAndWhatToSet) {
    const Scene scene = deep_range();
    RenderSettings settings = tier(Quality::Tutorial);
    settings.reversed_depth = RenderSettings::ReversedDepth::Off;
    Diagnostics diag;
    ASSERT_TRUE(Renderer::create(scene, settings, diag)) << diag.to_string();
    ASSERT_EQ(diag.warnings().size(), 1u) << diag.to_string();
    const std::string w = diag.warnings()[0].to_string();
    EXPECT_NE(w.find("deep_range.json"), std::string::npos) << w;
    EXPECT_NE(w.find("/camera/near"), std::string::npos) << w;
    EXPECT_NE(w.find("far / near is 1e+15"), std::string::npos) << w;
    EXPECT_NE(w.find("set near to at least 6.104e+04, or far to at most 0.01638"),
              std::string::npos)
        << w;
    Diagnostics clean;
    ASSERT_TRUE(Renderer::create(clean_range(scene), settings, clean));
    EXPECT_TRUE(clean.empty()) << clean.to_string();
}

} // namespace
} // namespace lanterne::test

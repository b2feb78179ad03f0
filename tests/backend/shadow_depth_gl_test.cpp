// Deep shadow stacks (issue 19, class 3): more shadow volumes over a pixel than the
// stencil's 7-bit count holds. Before, 128 plates wrapped the count to 0 and lit the
// core of their shadow (27.65 dB in the tutorial tier); now a light whose volumes may
// hold more than 127 layers counts them in batches of at most 63, folding each
// batch's "count != 0" into a bit of its own. tests/support/plate_stack.h builds the
// scenes: plates as separate objects, and as one mesh of as many shells.
#include "support/gl_support.h"
#include "support/plate_stack.h"

#include "reference/reference.h"
#include "renderer/renderer.h"
#include "scene/state.h"

#include <cmath>
#include <cstdio>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;
// 60 degrees of view over 192 rows from 10 m: 10 tan(30) = 5.774 m a half height.
constexpr double kMetersPerPixel = 2.0 * 5.773502691896258 / H;
// The floor in shadow: ambient 0.1 times diffuse 0.5, in 8-bit levels.
constexpr double kAmbientFloor = 255.0 * 0.1 * 0.5;

// The pixel where the camera (over (0.013, 0.007)) sees the floor point (x, 0, z).
int column(double x) {
    return int(std::floor(W / 2.0 + (x - 0.013) / kMetersPerPixel));
}
int row(double z) {
    return int(std::floor(H / 2.0 + (z - 0.007) / kMetersPerPixel));
}

RenderSettings tier(Quality quality) {
    RenderSettings settings;
    settings.quality = quality;
    settings.mipmaps = false; // as the reference samples
    return settings;
}

const Quality all_tiers[] = {Quality::Fast, Quality::Tutorial, Quality::Precise};

struct StackCase {
    int plates;
    Plates kind;
    PlateLight light;
    // Lowest PSNR (dB) each tier may reach: fast, tutorial, precise, about 3 dB under
    // the value measured on llvmpipe (Mesa 22.3.6, x86-64), which is written beside
    // it with the value before the fix.
    const double* bound;
};

void PrintTo(const StackCase& c, std::ostream* out) {
    *out << c.plates << (c.kind == Plates::OneMesh ? " in one mesh" : " objects");
}

std::string name_of(const StackCase& c) {
    return std::to_string(c.plates) + (c.kind == Plates::OneMesh ? "_one_mesh" : "_objects") +
           (c.light == PlateLight::Point ? "" : "_directional");
}

// Measured (fast / tutorial / precise, dB), before the fix -> after. Point light:
//   1 plate 51.42 / 56.60 / 58.93; 126, 127, 129 and 255 plates, either way, 51.39 /
//   56.61 / 58.93 (129: 51.38 fast), before and after;
//   128 plates, either way: 27.74 / 27.65 / 27.67 -> 51.38 / 56.61 / 58.93;
//   256 plates, either way: 28.19 / 28.09 / 28.12 -> 51.39 / 56.62 / 58.93.
// Directional light, every tier: 1 plate 68.59; 128 plates 34.43 -> 68.60; 256
// plates in one mesh 35.39 -> 68.62. 128 and 256 layers wrapped to 0 in 7 bits.
constexpr double kPoint[3] = {48.0, 53.5, 55.5};
constexpr double kDirectional[3] = {65.5, 65.5, 65.5};

const StackCase stack_cases[] = {
    {1, Plates::Objects, PlateLight::Point, kPoint},
    {126, Plates::Objects, PlateLight::Point, kPoint},
    {127, Plates::Objects, PlateLight::Point, kPoint},
    {128, Plates::Objects, PlateLight::Point, kPoint},
    {129, Plates::Objects, PlateLight::Point, kPoint},
    {255, Plates::Objects, PlateLight::Point, kPoint},
    {256, Plates::Objects, PlateLight::Point, kPoint},
    {126, Plates::OneMesh, PlateLight::Point, kPoint},
    {127, Plates::OneMesh, PlateLight::Point, kPoint},
    {128, Plates::OneMesh, PlateLight::Point, kPoint},
    {129, Plates::OneMesh, PlateLight::Point, kPoint},
    {255, Plates::OneMesh, PlateLight::Point, kPoint},
    {256, Plates::OneMesh, PlateLight::Point, kPoint},
    {1, Plates::Objects, PlateLight::Directional, kDirectional},
    {128, Plates::Objects, PlateLight::Directional, kDirectional},
    {256, Plates::OneMesh, PlateLight::Directional, kDirectional},
};

class DeepStack : public ::testing::TestWithParam<StackCase> {};

TEST_P(DeepStack, EveryTierAgainstTheReference) {
    const StackCase& c = GetParam();
    const Scene scene = plate_stack(c.plates, c.kind, c.light);
    const FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    const ReferenceImage reference = render_reference(scene, view.camera, 0.0, W, H);
    // In the core of the shadow, which every plate's shadow holds (plate_stack.h).
    const double core_x = c.light == PlateLight::Point ? 1.5 : 2.1;
    for (int t = 0; t < 3; ++t) {
        const Quality q = all_tiers[t];
        SCOPED_TRACE(quality_name(q));
        const RenderSettings settings = tier(q);
        // NaN and Inf on a float render of the same frame (see stability_gl_test.cpp).
        const std::vector<float> unclamped = render_frame_float(scene, settings, view);
        const Picture frame = render_frame(scene, settings, view);
        const ErrorReport e = compare_with_reference(frame.rgba, unclamped, reference);
        std::printf("%3d %-9s %-11s %-8s %6.2f dB (bound %.1f), %zu black mismatches\n", c.plates,
                    c.kind == Plates::OneMesh ? "one mesh" : "objects",
                    c.light == PlateLight::Point ? "point" : "directional", quality_name(q), e.psnr,
                    c.bound[t], e.black_mismatch_pixels);
        EXPECT_TRUE(e.valid()) << e.invalid_reason;
        EXPECT_EQ(e.nan_count + e.inf_count, 0u);
        EXPECT_EQ(e.reference_nan_count + e.reference_inf_count, 0u);
        EXPECT_EQ(e.black_mismatch_pixels, 0u);
        EXPECT_TRUE(within_bounds(e, c.bound[t])) << e.psnr;
        for (int ch = 0; ch < 3; ++ch) // ambient only; a level for rounding
            EXPECT_NEAR(frame.at(column(core_x), row(0.0), ch), kAmbientFloor, 1.0);
        if (!within_bounds(e, c.bound[t]))
            save(frame, "deep_stack_" + name_of(c) + "_" + quality_name(q));
    }
}

INSTANTIATE_TEST_SUITE_P(ShadowDepth, DeepStack, ::testing::ValuesIn(stack_cases),
                         [](const ::testing::TestParamInfo<StackCase>& info) {
                             return name_of(info.param);
                         });

FrameStats stats_of(const Scene& scene, const RenderSettings& settings = tier(Quality::Tutorial)) {
    FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    view.count_fragments = true;
    FrameStats stats;
    render_frame(scene, settings, view, {}, &stats);
    return stats;
}

TEST(ShadowDepth, VolumesThatFitOneBatchCostWhatTheyAlwaysCost) {
    // 127 plates: one batch, no fold, one volume per plate (per mesh), the passes and
    // draws of any shadowed light.
    for (Plates kind : {Plates::Objects, Plates::OneMesh}) {
        SCOPED_TRACE(kind == Plates::OneMesh ? "one mesh" : "objects");
        const FrameStats stats = stats_of(plate_stack(127, kind));
        ASSERT_EQ(stats.lights.size(), 1u);
        EXPECT_EQ(stats.lights[0].shadow_folds, 0);
        EXPECT_EQ(stats.shadow_folds, 0);
        EXPECT_EQ(stats.lights[0].shadow_volumes, kind == Plates::OneMesh ? 1 : 127);
        EXPECT_EQ(stats.passes, 2);
        EXPECT_EQ(stats.shadow_overflows, 0);
    }
}

TEST(ShadowDepth, DeeperStacksFoldBetweenBatches) {
    const std::uint64_t useful_127 = stats_of(plate_stack(127, Plates::Objects)).fragments_useful;
    for (Plates kind : {Plates::Objects, Plates::OneMesh}) {
        SCOPED_TRACE(kind == Plates::OneMesh ? "one mesh" : "objects");
        const FrameStats stats = stats_of(plate_stack(256, kind));
        // 256 layers in batches of 63: 5 batches, 4 folds; one mesh splits into 5
        // volumes of its shells.
        EXPECT_EQ(stats.lights[0].shadow_folds, 4);
        EXPECT_EQ(stats.lights[0].shadow_volumes, kind == Plates::OneMesh ? 5 : 256);
        EXPECT_EQ(stats.passes, 2);
        EXPECT_EQ(stats.shadow_overflows, 0);
        // Useful fragments are counted through the folded stencil over the whole
        // screen: the fragments shaded (48180), and fewer than under the first 127
        // plates, whose shadow the others' holds (a wrapped count lit the core).
        EXPECT_EQ(stats.lights[0].fragments_useful, stats.lights[0].fragments_shaded);
        EXPECT_LT(stats.fragments_useful, useful_127);
    }
}

TEST(ShadowDepth, BatchedStacksAreTheSameWithoutTheEconomy) {
    // Without the economy every volume is depth-fail, with caps, over the whole screen.
    for (int n : {128, 256}) {
        SCOPED_TRACE(n);
        const Scene scene = plate_stack(n, Plates::OneMesh);
        const FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
        RenderSettings naive = tier(Quality::Tutorial);
        naive.economy = false;
        const Picture economy = render_frame(scene, tier(Quality::Tutorial), view);
        EXPECT_EQ(compare(economy, render_frame(scene, naive, view), 1).fraction_over, 0.0);
    }
}

TEST(ShadowDepth, FoldsStayInTheScissorWithOrWithoutALightVolume) {
    // A light of radius 4 at (-1, 3.3, 0): its scissor leaves out the right of the
    // frame, and it reaches the floor within 2.26 m of (-1, 0, 0), the shadow's core
    // (x from 0.58 m on) to x = 1.26 m.
    Scene scene = plate_stack(256, Plates::OneMesh);
    scene.lights[0].position = {-1.0, 3.3, 0.0};
    scene.lights[0].radius = 4.0;
    const FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    RenderSettings with_volume = tier(Quality::Tutorial);
    with_volume.light_volumes = RenderSettings::LightVolumes::On;
    const FrameStats stats = stats_of(scene, with_volume);
    EXPECT_LT(stats.lights[0].scissor[2], W);
    EXPECT_EQ(stats.lights[0].shadow_folds, 4);
    EXPECT_TRUE(stats.lights[0].light_volume);
    const Picture frame = render_frame(scene, with_volume, view);
    for (int ch = 0; ch < 3; ++ch)
        EXPECT_NEAR(frame.at(column(0.8), row(0.0), ch), kAmbientFloor, 1.0);
    // Without the light volume (StencilMode::Shadows), and without the economy (the
    // whole screen, every volume depth-fail): the same image.
    RenderSettings no_volume = tier(Quality::Tutorial);
    no_volume.light_volumes = RenderSettings::LightVolumes::Off;
    EXPECT_EQ(compare(frame, render_frame(scene, no_volume, view), 1).fraction_over, 0.0);
    RenderSettings naive = tier(Quality::Tutorial);
    naive.economy = false;
    EXPECT_EQ(compare(frame, render_frame(scene, naive, view), 1).fraction_over, 0.0);
}

TEST(ShadowDepth, AShadowTooDeepToCountIsSaid) {
    // One connected sheet folded 140 times: no shell to split off, more layers than a
    // batch holds. The frame's counters and a warning say so.
    const Scene scene = pleated_sheet(140);
    const FrameStats stats = stats_of(scene);
    EXPECT_EQ(stats.shadow_overflows, 1);
    ASSERT_EQ(stats.lights[0].shadow_overflows.size(), 1u);
    EXPECT_EQ(stats.lights[0].shadow_overflows[0].name, "pleats");
    Diagnostics diag;
    shadow_overflow_warnings(scene, stats, diag);
    ASSERT_EQ(diag.warnings().size(), 1u);
    EXPECT_NE(diag.warnings()[0].message.find("light \"lamp\""), std::string::npos);
    // 100 pleats fit the one batch of 127: right, and nothing to say.
    const Scene fits = pleated_sheet(100);
    EXPECT_EQ(stats_of(fits).shadow_overflows, 0);
    const FrameView view{camera_at(fits.camera, 0.0), W, H, 0.0};
    const Picture frame = render_frame(fits, tier(Quality::Tutorial), view);
    EXPECT_NEAR(frame.at(column(1.5), row(0.0), 0), kAmbientFloor, 1.0);
}

} // namespace
} // namespace lanterne::test

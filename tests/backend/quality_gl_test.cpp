// Each quality tier against the double-precision reference. Frames are
// rendered without mipmaps, as the reference samples, so the figures measure
// the lighting pipeline and not a filtering mismatch.
#include "support/gl_support.h"

#include "gl/gl.h"
#include "reference/reference.h"
#include "scene/state.h"

#include <map>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;

ErrorReport error_of(const Scene& gpu_scene, const Scene& reference_scene, Quality quality,
                     double time) {
    RenderSettings settings;
    settings.quality = quality;
    settings.mipmaps = false;
    FrameView view{camera_at(reference_scene.camera, time), W, H, time};
    std::vector<std::uint8_t> pixels = render_frame(gpu_scene, settings, view).rgba;
    ReferenceImage reference = render_reference(reference_scene, view.camera, time, W, H);
    return compare_with_reference(pixels, reference);
}

ErrorReport error_of(const Scene& scene, Quality quality, double time) {
    return error_of(scene, scene, quality, time);
}

struct Bound {
    std::string scene;
    double time;
    // Lowest PSNR (dB) each tier may reach, about 3 dB under the value measured on
    // llvmpipe (Mesa 22.3.6, x86-64) when the bound was set: a floor under every
    // tier, so a tier made darker or noisier fails, not only a worse precise one.
    double fast_psnr, tutorial_psnr, precise_psnr;
};

// Measured fast / tutorial / precise in the comments: the bounds leave ~3 dB for
// other drivers' rounding; an error in the equation costs 10 dB or more (below).
const Bound bounds[] = {
    {"tutorial.json", 2.5, 49.0, 48.5, 55.5},       // 52.35 / 51.89 / 56.81; precise
                                                    // 53.81 with 8-bit texels, so its
                                                    // bound is 1.3 dB under
    {"gold.json", 1.0, 54.5, 54.5, 58.5},           // 57.74 / 57.57 / 61.50
    {"emissive.json", 1.0, 55.0, 55.0, 57.5},       // 58.08 / 57.96 / 60.83
    {"mtl.json", 1.0, 54.5, 53.5, 58.0},            // 57.91 / 56.58 / 61.36
    {"normal_dx.json", 1.0, 51.5, 51.0, 58.5},      // 54.91 / 54.34 / 61.53
    {"height_only.json", 1.0, 55.5, 55.5, 58.0},    // 58.78 / 58.63 / 61.45
    {"orbit_camera.json", 3.0, 50.0, 49.0, 55.0},   // 53.30 / 52.47 / 58.37
    {"nonormals.json", 1.0, 68.0, 68.0, 68.5},      // 71.28 / 71.29 / 71.49
    {"custom_program.json", 2.5, 48.5, 48.5, 52.5}, // 51.89 / 51.89 / 55.57: the custom
                                                    // program keeps its own texture
                                                    // attenuation in every tier
    {"doorway.json", 2.0, 52.5, 52.0, 55.5},        // 55.78 / 55.20 / 58.81 with shadows,
                                                    // against the shadow rays
    {"spot.json", 4.0, 52.0, 52.0, 55.5},           // 55.35 / 55.35 / 58.82: a projected
                                                    // spot and a directional light, both
                                                    // shadowed
    // Big triangles (each wall two): vectors normalized per vertex and interpolated
    // across them dimmed the room to 16.57 dB in the fast tier before issue 22.
    {"big_room.json", 2.5, 48.0, 47.5, 56.0}, // 51.05 / 50.86 / 58.99
};

void PrintTo(const Bound& b, std::ostream* out) {
    *out << b.scene << " at t=" << b.time;
}

class Tiers : public ::testing::TestWithParam<Bound> {};

TEST_P(Tiers, EveryTierIsWithinItsBoundOfTheReference) {
    const Bound& b = GetParam();
    Scene scene = load(source_path("configs/" + b.scene));
    ErrorReport precise = error_of(scene, Quality::Precise, b.time);
    ErrorReport tutorial = error_of(scene, Quality::Tutorial, b.time);
    ErrorReport fast = error_of(scene, Quality::Fast, b.time);
    std::printf("%-22s fast %.2f dB  tutorial %.2f dB  precise %.2f dB (bounds %.1f %.1f %.1f)\n",
                b.scene.c_str(), fast.psnr, tutorial.psnr, precise.psnr, b.fast_psnr,
                b.tutorial_psnr, b.precise_psnr);
    const std::pair<const ErrorReport*, double> tiers[] = {
        {&fast, b.fast_psnr}, {&tutorial, b.tutorial_psnr}, {&precise, b.precise_psnr}};
    for (const auto& [e, bound] : tiers)
        EXPECT_TRUE(within_bounds(*e, bound))
            << e->psnr << " dB (bound " << bound << "), " << e->black_mismatch_pixels
            << " black mismatches " << e->invalid_reason;
    EXPECT_EQ(precise.nan_count + precise.inf_count, 0u);
    // Precise is the closest (within rounding where the scene leaves it nothing to
    // gain). Fast and tutorial are not ordered: fast computes the attenuation the
    // tutorial tier reads from its texture.
    EXPECT_GE(precise.psnr + 0.5, tutorial.psnr);
    EXPECT_GE(precise.psnr + 0.5, fast.psnr);
}

INSTANTIATE_TEST_SUITE_P(ExampleScenes, Tiers, ::testing::ValuesIn(bounds),
                         [](const ::testing::TestParamInfo<Bound>& info) {
                             std::string name =
                                 info.param.scene.substr(0, info.param.scene.find('.'));
                             return name;
                         });

// A broken pipeline is caught: the same bound fails.
TEST(BrokenPipeline, AWrongAttenuationRadiusRisesAboveTheBound) {
    Scene truth = load(source_path("configs/tutorial.json"));
    Scene wrong = truth;
    for (Light& light : wrong.lights)
        light.radius *= 1.2;
    ErrorReport e = error_of(wrong, truth, Quality::Precise, 2.5);
    EXPECT_LT(e.psnr, bounds[0].precise_psnr - 10.0) << e.psnr; // measured 23.93 dB
}

TEST(BrokenPipeline, ADimmerLightRisesAboveTheBound) {
    Scene truth = load(source_path("configs/gold.json"));
    Scene wrong = truth;
    wrong.lights[0].intensity *= 0.9;
    ErrorReport e = error_of(wrong, truth, Quality::Precise, 1.0);
    EXPECT_LT(e.psnr, bounds[1].precise_psnr - 10.0) << e.psnr; // measured 41.26 dB
}

} // namespace
} // namespace lanterne::test

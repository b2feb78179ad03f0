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
    {"tutorial.json", 2.5, 30.0, 49.0, 50.5},       // 33.42 / 51.89 / 53.81
    {"gold.json", 1.0, 41.0, 54.5, 58.5},           // 43.84 / 57.57 / 61.50
    {"emissive.json", 1.0, 41.0, 55.0, 56.5},       // 43.90 / 57.96 / 59.70
    {"mtl.json", 1.0, 40.5, 53.5, 57.5},            // 43.68 / 56.58 / 60.83
    {"normal_dx.json", 1.0, 38.0, 51.5, 53.0},      // 40.96 / 54.35 / 55.98
    {"height_only.json", 1.0, 34.0, 55.5, 57.5},    // 36.98 / 58.63 / 60.70
    {"orbit_camera.json", 3.0, 30.5, 49.5, 51.5},   // 33.82 / 52.47 / 54.61
    {"nonormals.json", 1.0, 49.0, 62.0, 62.0},      // 51.96 / 65.39 / 65.23
    {"custom_program.json", 2.5, 38.0, 49.0, 50.0}, // 40.89 / 51.89 / 53.14: the custom
                                                    // program keeps its own texture
                                                    // attenuation in every tier
    {"doorway.json", 2.0, 32.5, 52.0, 54.0},        // 35.70 / 55.08 / 56.96 with shadows,
                                                    // against the shadow rays
    {"spot.json", 4.0, 47.5, 52.5, 54.5},           // 50.38 / 55.35 / 57.36: a projected
                                                    // spot and a directional light, both
                                                    // shadowed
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
    // The tiers are ordered: each costs less and is further from the answer.
    EXPECT_GE(precise.psnr + 0.5, tutorial.psnr);
    EXPECT_GE(tutorial.psnr + 0.5, fast.psnr);
}

INSTANTIATE_TEST_SUITE_P(ExampleScenes, Tiers, ::testing::ValuesIn(bounds),
                         [](const ::testing::TestParamInfo<Bound>& info) {
                             std::string name =
                                 info.param.scene.substr(0, info.param.scene.find('.'));
                             return name;
                         });

// A broken pipeline is caught: the same bound fails.
TEST(BrokenPipeline, SkippingRenormalizationRisesAboveTheBound) {
    Scene scene = load(source_path("configs/tutorial.json"));
    // The fast tier skips exactly that: the normal map and the vectors are not
    // renormalized per fragment.
    ErrorReport fast = error_of(scene, Quality::Fast, 2.5);
    EXPECT_LT(fast.psnr, bounds[0].precise_psnr - 10.0) << fast.psnr; // measured 33.41 dB
}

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

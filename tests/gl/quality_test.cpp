// Each quality tier against the double-precision reference. Frames are
// rendered without mipmaps, as the reference samples, so the figures measure
// the lighting pipeline and not a filtering mismatch.
#include "support.h"

#include "gl/gl.h"
#include "reference/reference.h"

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
    // Lowest PSNR (dB) the precise tier may reach, a margin of about 3 dB under
    // the value measured on llvmpipe (Mesa 22.3.6, x86-64) when the bound was set.
    double precise_psnr;
};

// Measured precise PSNR in the comments: the bound leaves ~3 dB for other
// drivers' rounding; an error in the equation costs 10 dB or more (below).
const Bound bounds[] = {
    {"tutorial.json", 2.5, 52.5},       // measured 55.59 dB
    {"gold.json", 1.0, 58.5},           // measured 61.49 dB
    {"emissive.json", 1.0, 56.5},       // measured 59.67 dB
    {"mtl.json", 1.0, 57.5},            // measured 60.79 dB
    {"normal_dx.json", 1.0, 53.0},      // measured 55.96 dB
    {"height_only.json", 1.0, 57.5},    // measured 60.73 dB
    {"orbit_camera.json", 3.0, 51.5},   // measured 54.52 dB
    {"nonormals.json", 1.0, 62.0},      // measured 65.34 dB
    {"custom_program.json", 2.5, 51.5}, // measured 54.47 dB: the custom program keeps
                                        // its own texture attenuation in every tier
};

void PrintTo(const Bound& b, std::ostream* out) {
    *out << b.scene << " at t=" << b.time;
}

class Tiers : public ::testing::TestWithParam<Bound> {};

TEST_P(Tiers, PreciseIsWithinItsBoundOfTheReference) {
    const Bound& b = GetParam();
    Scene scene = load(source_path("configs/" + b.scene));
    ErrorReport precise = error_of(scene, Quality::Precise, b.time);
    ErrorReport tutorial = error_of(scene, Quality::Tutorial, b.time);
    ErrorReport fast = error_of(scene, Quality::Fast, b.time);
    std::printf("%-22s fast %.2f dB  tutorial %.2f dB  precise %.2f dB (bound %.1f)\n",
                b.scene.c_str(), fast.psnr, tutorial.psnr, precise.psnr, b.precise_psnr);
    EXPECT_TRUE(within_bounds(precise, b.precise_psnr))
        << precise.psnr << " dB, " << precise.black_mismatch_pixels << " black mismatches "
        << precise.invalid_reason;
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

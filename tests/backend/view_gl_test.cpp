// Issue 21: scenes that passed `check` and rendered black. A model far larger than
// the old default far plane shows; a background color is the same on the GPU as in
// the reference, through every tier's accumulation and resolve.
#include "support/gl_support.h"

#include "reference/reference.h"
#include "scene/state.h"

#include <cstdio>
#include <string>

namespace lanterne::test {
namespace {

constexpr int W = 160, H = 120;

// The mean of R, G and B over the pixels of `mask`, in 8-bit levels.
double mean_level(const Picture& frame, const std::vector<bool>& mask) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t p = 0; p < mask.size(); ++p)
        if (mask[p]) {
            sum += (frame.rgba[p * 4] + frame.rgba[p * 4 + 1] + frame.rgba[p * 4 + 2]) / 3.0;
            ++n;
        }
    return n ? sum / double(n) : 0.0;
}

TEST(View, AModel560AcrossSeenFrom800IsNotClippedToBlack) {
    // No near or far: the planes come from the bounds. With the old 0.05 to 100 the
    // whole box (520 to 1080 deep) lay beyond far and the frame was black.
    const Scene scene = load(data_path("view/big_box.json"));
    const FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    const Picture frame = render_frame(scene, settings_of(scene), view);
    const std::vector<bool> box = object_mask(scene, "box", W, H);
    std::size_t covered = 0;
    for (bool b : box)
        covered += b;
    std::printf("box covers %zu of %d pixels, mean level %.1f\n", covered, W * H,
                mean_level(frame, box));
    // The box's front face fills about a third of the view's height from 520 away.
    EXPECT_GT(covered, std::size_t(W * H) / 10);
    // The sun on a 0.6 grey face: well above black (ambient alone is 0.048, 12 levels).
    EXPECT_GT(mean_level(frame, box), 40.0);
}

struct Pipeline {
    const char* name;
    ColorEncoding output;
    double exposure_ev;
    ToneCurve tone;
    double bound[3]; // dB: fast, tutorial, precise
};

// Every accumulation and resolve a background passes through: linear output (8-bit
// direct in fast and tutorial, float and blit in precise), sRGB output (GL_FRAMEBUFFER
// _SRGB direct, the float resolve program), exposure with a tone curve (float and the
// resolve program in every tier).
// Bounds ~3 dB under the measured (llvmpipe). Measured: linear 50.64 / 54.09 / 54.37,
// srgb 53.23 / 58.35 / 58.58, exposed_reinhard 55.19 / 58.01 / 58.05. Before (the GPU
// clearing to black while the reference shows the background): 5.92 dB (linear), 3.03
// (srgb), 3.12 (exposed_reinhard) in every tier.
const Pipeline pipelines[] = {
    {"linear", ColorEncoding::Linear, 0.0, ToneCurve::Clamp, {47.5, 51.0, 51.0}},
    {"srgb", ColorEncoding::Srgb, 0.0, ToneCurve::Clamp, {50.0, 55.0, 55.5}},
    {"exposed_reinhard", ColorEncoding::Srgb, 1.0, ToneCurve::Reinhard, {52.0, 55.0, 55.0}},
};

TEST(View, ABackgroundColorMatchesTheReferenceInEveryTier) {
    for (const Pipeline& pipeline : pipelines) {
        SCOPED_TRACE(pipeline.name);
        Scene scene = load(data_path("view/background.json"));
        scene.color.output = pipeline.output;
        scene.color.exposure_ev = pipeline.exposure_ev;
        scene.color.tone = pipeline.tone;
        const FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
        const ReferenceImage reference = render_reference(scene, view.camera, 0.0, W, H);
        std::size_t misses = 0;
        for (std::int32_t o : reference.object)
            misses += o < 0;
        ASSERT_GT(misses, std::size_t(W * H) / 2) << "the background is most of the frame";
        const Quality tiers[] = {Quality::Fast, Quality::Tutorial, Quality::Precise};
        for (int t = 0; t < 3; ++t) {
            const Quality quality = tiers[t];
            SCOPED_TRACE(quality_name(quality));
            const RenderSettings settings = tier(quality);
            const std::vector<float> unclamped = render_frame_float(scene, settings, view);
            const Picture frame = render_frame(scene, settings, view);
            const ErrorReport e = compare_with_reference(frame.rgba, unclamped, reference);
            std::printf("background %-16s %-8s %6.2f dB\n", pipeline.name, quality_name(quality),
                        e.psnr);
            EXPECT_TRUE(e.valid()) << e.invalid_reason;
            EXPECT_TRUE(within_bounds(e, pipeline.bound[t])) << e.psnr << " dB";
        }
    }
}

} // namespace
} // namespace lanterne::test

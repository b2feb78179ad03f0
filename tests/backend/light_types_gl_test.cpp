// Spot and directional lights on the GPU against the reference (issue 12), on the
// scenes of tests/support/light_scenes.h: a spot straight down on a floor, white and with
// a projected 2x2 checker, and a directional light at 45 degrees whose box casts a
// stencil shadow. Pixels near the cone's edge, the checker's middle or the shadow's
// edge are left out (a rasterized edge may fall a pixel away from the exact one).
#include "support/gl_support.h"

#include "support/light_scenes.h"

#include "frontend/plan.h"

#include <cmath>

namespace lanterne::test {
namespace {

// Two 8-bit roundings (the ambient pass, then the light pass added to it) and the
// float pipeline: the light and spot vectors are affine on the flat floor, so their
// interpolation is exact up to float rounding.
constexpr double kLevels = 3.0;

struct Both {
    Picture gpu;
    ReferenceImage reference;
    FrameStats stats;
};

Both render_both(const Scene& scene, Quality quality) {
    Both out;
    RenderSettings settings = settings_of(scene);
    settings.quality = quality;
    FrameView view{top_camera(), kSize, kSize, 0.0};
    out.gpu = render_frame(scene, settings, view, {}, &out.stats);
    out.reference = render_reference(scene, top_camera(), 0.0, kSize, kSize);
    return out;
}

// Every pixel `for_floor_pixels` passes, GPU within kLevels of the reference.
int expect_close(const Both& both, int object,
                 const std::function<double(const glm::dvec3&)>& distance_to_edge, double margin) {
    int bad = 0;
    const int checked = for_floor_pixels(
        both.reference, object, distance_to_edge, margin, [&](const glm::dvec3& p, std::size_t i) {
            const int x = int(i % std::size_t(kSize)), y = int(i / std::size_t(kSize));
            for (int c = 0; c < 3; ++c) {
                const double expected = 255.0 * both.reference.rgb[3 * i + std::size_t(c)];
                const double got = both.gpu.at(x, y, c);
                if (std::abs(got - expected) > kLevels && bad++ < 10)
                    ADD_FAILURE() << "pixel " << x << "," << y << " (floor " << p.x << ", " << p.z
                                  << ") channel " << c << ": GPU " << got << ", reference "
                                  << expected;
            }
        });
    EXPECT_EQ(bad, 0);
    return checked;
}

class LightTypesGpu : public ::testing::TestWithParam<Quality> {};

TEST_P(LightTypesGpu, SpotConeMatchesTheReference) {
    const Both both = render_both(floor_scene(down_spot(), false), GetParam());
    EXPECT_GT(expect_close(both, 0, to_cone_edge, 1.5 * footprint()), 5000);
    // The cone's scissor: the pyramid's corners, not the whole viewport.
    ASSERT_EQ(both.stats.lights.size(), 1u);
    const int* scissor = both.stats.lights[0].scissor;
    EXPECT_LT(scissor[2], kSize);
    EXPECT_LT(scissor[3], kSize);
    EXPECT_GT(scissor[2], 0);
}

TEST_P(LightTypesGpu, SpotCheckerMatchesTheReference) {
    Scene scene = floor_scene(down_spot(), false, true);
    const Both both = render_both(scene, GetParam());
    EXPECT_GT(expect_close(both, 0, checker_exact_distance, 1.5 * footprint()), 400);
}

TEST_P(LightTypesGpu, DirectionalShadowMatchesTheReference) {
    const Both both = render_both(floor_scene(sun_at_45(), true), GetParam());
    EXPECT_GT(expect_close(both, 0, to_box_shadow_edge, 2.0 * footprint()), 5000);
    // And inside the shadow itself, by hand: exactly ambient.
    int dark = 0;
    for_floor_pixels(both.reference, 0, to_box_shadow_edge, 2.0 * footprint(),
                     [&](const glm::dvec3& p, std::size_t i) {
                         if (!in_box_shadow(p))
                             return;
                         const int x = int(i % std::size_t(kSize)), y = int(i / std::size_t(kSize));
                         EXPECT_NEAR(both.gpu.at(x, y, 0), 255.0 * kAmbient, 1.0) << x << "," << y;
                         ++dark;
                     });
    EXPECT_GT(dark, 40);
    ASSERT_EQ(both.stats.lights.size(), 1u);
    EXPECT_GT(both.stats.lights[0].shadow_volumes, 0);
}

// Useful fragments are those the light adds to: for a spot straight down, the floor's
// pixels inside its pyramid (the reference lights exactly those above the ambient),
// give or take the square's rim; for a directional light, every floor pixel.
TEST_P(LightTypesGpu, UsefulFragmentsAreWhatTheLightReaches) {
    for (bool spot : {true, false}) {
        SCOPED_TRACE(spot ? "spot" : "directional");
        const Scene scene = floor_scene(spot ? down_spot() : sun_at_45(), false);
        RenderSettings settings = settings_of(scene);
        settings.quality = GetParam();
        FrameView view{top_camera(), kSize, kSize, 0.0};
        view.count_fragments = true;
        FrameStats stats;
        render_frame(scene, settings, view, {}, &stats);
        const ReferenceImage reference = render_reference(scene, top_camera(), 0.0, kSize, kSize);
        long lit = 0;
        for (std::size_t i = 0; i < std::size_t(kSize) * kSize; ++i)
            lit += reference.rgb[3 * i] > kAmbient + 1e-9;
        const double rim = spot ? 4.0 * 2.0 * kHalfWidth / footprint() : 0.0;
        EXPECT_NEAR(double(stats.lights.at(0).fragments_useful), double(lit), rim + 1.0);
        EXPECT_GT(lit, spot ? 2000 : kSize * kSize - 1);
        EXPECT_LE(stats.lights[0].fragments_useful, stats.lights[0].fragments_shaded);
    }
}

INSTANTIATE_TEST_SUITE_P(Tiers, LightTypesGpu,
                         // Every tier: the fast one normalizes per fragment since
                         // issue 22 (per vertex, on a floor of two triangles, it was
                         // far from the reference and left out).
                         ::testing::Values(Quality::Fast, Quality::Tutorial, Quality::Precise),
                         [](const ::testing::TestParamInfo<Quality>& info) {
                             return std::string(quality_name(info.param));
                         });

} // namespace
} // namespace lanterne::test

// --mipmaps auto (the default) against on and off, on the tutorial's own test
// (configs/quad.json): drawn bilinearly where the quad is proven magnified,
// trilinearly where it is seen from far enough to be minified.
#include "scene/state.h"
#include "support/gl_support.h"

namespace lanterne::test {
namespace {

RenderSettings mipmaps(bool on, bool where_minified) {
    RenderSettings settings;
    settings.mipmaps = on;
    settings.mipmaps_where_minified = where_minified;
    settings.mipmaps_chosen = true; // as --mipmaps does, in the fast tier too
    return settings;
}

struct Filterings {
    Picture automatic, trilinear, bilinear;
};

Filterings render_each(const Scene& scene, int width, int height) {
    FrameView view{camera_at(scene.camera, 3.0), width, height, 3.0};
    return {render_frame(scene, mipmaps(true, true), view),
            render_frame(scene, mipmaps(true, false), view),
            render_frame(scene, mipmaps(false, false), view)};
}

TEST(MipmapsAuto, AMagnifiedQuadIsDrawnBilinearlyAndLooksTrilinear) {
    // At 720 rows the quad spans at most 0.97 texels per pixel (the bound).
    Filterings f = render_each(load(source_path("configs/quad.json")), 1280, 720);
    EXPECT_EQ(compare(f.automatic, f.bilinear).pixels_changed, 0u);
    // Trilinear differs only where parallax shifts a lookup across a step of the
    // height map (its derivative, not the surface's, picks a coarser level):
    // within the golden thresholds, so no visible loss.
    Difference d = compare(f.automatic, f.trilinear);
    EXPECT_LE(d.mean, golden_max_mean);
    EXPECT_LE(d.fraction_over, golden_max_fraction_over_8);
    EXPECT_LE(d.max, golden_max_difference);
}

TEST(MipmapsAuto, AMinifiedQuadKeepsTrilinearFiltering) {
    Scene scene = load(source_path("configs/quad.json"));
    scene.camera.position = {0.0, 0.0, 12.0}; // from 1.9 m: about 10 texels a pixel
    Filterings f = render_each(scene, 640, 360);
    EXPECT_EQ(compare(f.automatic, f.trilinear).pixels_changed, 0u);
    // Where it is minified, bilinear filtering aliases: the setting matters there,
    // on a good share of the quad's pixels (the background is black).
    std::size_t quad_pixels = 0;
    for (int y = 0; y < f.trilinear.height; ++y)
        for (int x = 0; x < f.trilinear.width; ++x)
            quad_pixels += f.trilinear.at(x, y, 0) + f.trilinear.at(x, y, 1) > 0;
    ASSERT_GT(quad_pixels, 1000u);
    Difference aliased = compare(f.bilinear, f.trilinear);
    const double pixels = double(f.trilinear.width) * f.trilinear.height;
    EXPECT_GT(aliased.fraction_over * pixels, 0.25 * double(quad_pixels));
}

} // namespace
} // namespace lanterne::test

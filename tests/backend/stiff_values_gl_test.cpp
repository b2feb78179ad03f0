// Stiff values of issue 19 that are not shadow geometry: light radii far beyond
// the scene, a directional light under a far plane of 1e16, tone curves fed
// values whose square overflows float, a camera looking straight down with the
// default up. Each case in every tier against the double-precision reference,
// with the value it measured before its fix beside its bound, and the
// invariances that hold whatever the reference says.
#include "content/content.h"
#include "scene/builder.h"
#include "support/gl_support.h"
#include "support/scene_edits.h"

#include "backend/backend.h"
#include "reference/reference.h"
#include "renderer/renderer.h"
#include "scene/color.h"
#include "scene/state.h"

#include <algorithm>
#include <cstdio>
#include <functional>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;

Scene room() {
    return load(data_path("stability/room.json"));
}

Scene with_radius(Scene scene, double radius) {
    for (Light& l : scene.lights)
        l.radius = radius;
    return scene;
}

// The room lit by one spot from the warm light's place toward the sphere.
Scene spot_room(double radius) {
    Scene scene = room();
    Light spot = scene.lights.at(0);
    spot.type = LightType::Spot;
    spot.target = {0.0, 1.1, -1.0};
    spot.fov_deg = 80.0;
    spot.radius = radius;
    replace_lights(scene, {spot});
    return scene;
}

// The room under a sun, seen through a camera whose far plane is `far`.
Scene sun_room(double far) {
    Scene scene = room();
    Light sun;
    sun.name = "sun";
    sun.type = LightType::Directional;
    sun.direction = {0.4, -1.0, -0.6};
    sun.color = {1.0, 0.9, 0.8};
    replace_lights(scene, {sun});
    scene.camera.far = far;
    return scene;
}

Scene toned(Scene scene, ToneCurve tone, ColorEncoding output, double intensity) {
    scene.color.tone = tone;
    scene.color.output = output;
    for (Light& l : scene.lights)
        l.intensity = intensity;
    return scene;
}

Picture render_tier(const Scene& scene, Quality quality) {
    return render_frame(scene, tier(quality), {camera_at(scene.camera, 0.0), W, H, 0.0});
}

Scene with_specular_power(Scene scene, float power) {
    for (Material& m : scene.materials)
        m.specular_power = power;
    return scene;
}

Scene with_gold_normal(Scene scene, const glm::vec3& normal) {
    for (Material& m : scene.materials)
        if (m.name == "gold") {
            m.normal.kind = Slot::Kind::Constant;
            m.normal.constant = normal;
        }
    return scene;
}

// A 2 m decal (its own vertices, a 3x3 grid) lying in the plane of a 20 m white
// floor (20x20 cells, so that the fast tier's per-vertex vectors held before issue
// 22), listed
// after it, lit from above and seen at a slant; `offset`: its material asks for
// Doom 3's polygonOffset.
Scene decal_scene(bool offset) {
    Scene scene;
    scene.ambient = glm::vec3(0.125f);
    build_onto(scene, [&](SceneBuilder& b) {
        auto add = [&](const char* name, const content::PolyMesh& mesh, const Material& m) {
            Object o;
            o.name = name;
            o.mesh = b.add_mesh(std::string("<") + name + ">", content::to_mesh(mesh));
            o.material = b.add_material(m);
            b.add_object(o);
        };
        Material white;
        white.name = "white";
        white.diffuse.kind = Slot::Kind::Constant;
        white.diffuse.constant = glm::vec3(1.0f);
        content::PolyMesh floor;
        content::add_grid(floor, {-10, 0, 10}, {20, 0, 0}, {0, 0, -20}, 20, 20, {0, 0}, {1, 0},
                          {0, 1});
        add("floor", floor, white);
        Material red = white;
        red.name = "decal";
        red.diffuse.constant = glm::vec3(0.8f, 0.1f, 0.1f);
        red.gloss.kind = Slot::Kind::Constant;
        red.gloss.constant = glm::vec3(0.5f);
        red.polygon_offset = offset;
        content::PolyMesh quad;
        content::add_grid(quad, {-1.3, 0, 1.1}, {2.3, 0, 0}, {0, 0, -2.1}, 3, 3, {0, 0}, {1, 0},
                          {0, 1});
        add("decal", quad, red);
        Light lamp;
        lamp.name = "lamp";
        lamp.position = {0.3, 2.5, 0.2};
        lamp.radius = 8.0;
        b.add_light(lamp);
    });
    scene.camera.position = {0.4, 2.2, 4.5};
    scene.camera.target = {0.0, 0.0, 0.0};
    return scene;
}

const Quality all_tiers[] = {Quality::Fast, Quality::Tutorial, Quality::Precise};

struct Case {
    const char* name;
    std::function<Scene()> make;
    // Lowest PSNR (dB) per tier: fast, tutorial, precise; each about 3 dB under
    // the value measured on llvmpipe (Mesa 22.3.6) when it was set, written beside
    // it with the value before the fix. The fast tier's low figures are its
    // per-vertex vectors over the room's big triangles (README: tiers; issue 22).
    double bound[3];
};

// Fast bounds: about 3 dB under the fast tier's figures since issue 22, when it
// became per-fragment (the first figure of the comments below, where there is one, is
// the per-vertex tier's before it, whose bounds were loose by design).
const Case cases[] = {
    // The bases: the room as the stability tests know it, lit by a spot, by a sun.
    {"room", [] { return room(); }, {51.0, 50.5, 53.0}},            // 31.44 / 53.37 / 55.92
    {"spot_room", [] { return spot_room(8); }, {54.0, 54.0, 55.0}}, // 43.76 / 57.15 / 57.96
    {"sun_room", [] { return sun_room(100); }, {50.0, 50.5, 51.5}}, // 43.64 / 53.34 / 54.33
    // Before: 7.96 / 8.12 / 8.12 dB, nearly black. Measured: 30.38 / 50.42 / 51.71 (the
    // attenuation is 1 everywhere, as at radius 1e3).
    {"point_radius_1e16", [] { return with_radius(room(), 1e16); }, {47.0, 47.5, 48.5}},
    // Before: 18.81 / 18.86 / 18.86 dB. Measured: 43.20 / 56.50 / 57.15.
    {"spot_radius_1e16", [] { return spot_room(1e16); }, {53.5, 53.5, 54.0}},
    // Before: 24.93 / 24.91 / 24.91 dB, no highlights or parallax. Measured: 43.64 / 53.34 / 54.33,
    // as sun_room.
    {"sun_far_1e16", [] { return sun_room(1e16); }, {50.0, 50.5, 51.5}},
    // Tone curves fed 1e20: every lit pixel is white. Their base is the same curve at
    // 1e3, already saturated, where any error of N.L is magnified a thousand times:
    // 24.80 / 26.84 / 46.82.
    {"aces_1e3_linear",
     [] { return toned(room(), ToneCurve::Aces, ColorEncoding::Linear, 1e3); },
     {43.5, 24.0, 44.0}},
    // Before: 1.50 / 1.49 / 1.50 dB, the lit frame black, 31,274 black
    // mismatches and no NaN counted. Measured: 24.94 / 25.81 / 41.14.
    {"aces_1e20_linear",
     [] { return toned(room(), ToneCurve::Aces, ColorEncoding::Linear, 1e20); },
     {38.0, 23.0, 38.0}},
    // Before: 8.11 / 8.20 / 8.24 dB, 695 black mismatches. Measured: 26.63 / 27.50 / 42.83.
    {"aces_1e20_srgb",
     [] { return toned(room(), ToneCurve::Aces, ColorEncoding::Srgb, 1e20); },
     {39.5, 24.5, 40.0}},
    // Before: 24.65 / 23.31 / 26.65 dB, black where
    // 1 + x passed 8.5e37 (a sum of lights beyond the loader's 1e30 each). Measured: 25.00 / 25.86
    // / 41.20.
    {"reinhard_1e38_linear",
     [] { return toned(room(), ToneCurve::Reinhard, ColorEncoding::Linear, 1e38); },
     {38.0, 23.0, 38.0}},
    // Before: Inf in 27 pixels of the fast tier / 54.13 / 57.00 dB. Measured: 39.24 / 54.13
    // / 57.00.
    {"specular_power_1e30", [] { return with_specular_power(room(), 1e30f); }, {51.5, 51.0, 54.0}},
    // The gold sphere's constant normal (1, 1, 1), and the same times 3e38. Before:
    // 28.97 / 32.40 / 32.41 dB, the normal zero. Measured: 31.51 / 53.34 / 55.81 for both.
    // A decal in its surface's plane, with "polygon_offset". Before (no such key), it
    // fought the floor pixel by pixel, in the reference too (double rounding picked
    // one or the other): 22.46 / 22.26 / 22.27 dB. Measured: 43.03 / 54.78 / 60.30.
    {"decal", [] { return decal_scene(true); }, {56.0, 51.5, 57.0}},
    {"constant_normal_1",
     [] { return with_gold_normal(room(), glm::vec3(1.0f)); },
     {50.5, 50.5, 53.0}},
    {"constant_normal_3e38",
     [] { return with_gold_normal(room(), glm::vec3(3e38f)); },
     {50.5, 50.5, 53.0}},
};

void PrintTo(const Case& c, std::ostream* out) {
    *out << c.name;
}

class StiffValue : public ::testing::TestWithParam<Case> {};

TEST_P(StiffValue, EveryTierIsFiniteAndWithinItsBound) {
    const Case& c = GetParam();
    const Scene scene = c.make();
    const FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    const ReferenceImage reference = render_reference(scene, view.camera, 0.0, W, H);
    for (int t = 0; t < 3; ++t) {
        SCOPED_TRACE(quality_name(all_tiers[t]));
        const RenderSettings settings = tier(all_tiers[t]);
        const std::vector<float> unclamped = render_frame_float(scene, settings, view);
        Picture frame = render_frame(scene, settings, view);
        ErrorReport e = compare_with_reference(frame.rgba, unclamped, reference);
        std::printf("%-22s %-8s %6.2f dB (bound %.1f), %zu NaN, %zu Inf, %zu black mismatches\n",
                    c.name, quality_name(all_tiers[t]), e.psnr, c.bound[t], e.nan_count,
                    e.inf_count, e.black_mismatch_pixels);
        EXPECT_EQ(e.nan_count + e.inf_count, 0u) << "the frame";
        EXPECT_TRUE(e.valid()) << e.invalid_reason;
        EXPECT_EQ(e.reference_nan_count + e.reference_inf_count, 0u);
        EXPECT_EQ(e.black_mismatch_pixels, 0u);
        EXPECT_TRUE(within_bounds(e, c.bound[t])) << e.psnr;
        if (!within_bounds(e, c.bound[t]))
            save(frame, std::string("stiff_") + c.name + "_" + quality_name(all_tiers[t]));
    }
}

INSTANTIATE_TEST_SUITE_P(Stability, StiffValue, ::testing::ValuesIn(cases),
                         [](const ::testing::TestParamInfo<Case>& info) {
                             return std::string(info.param.name);
                         });

// ---- invariances ----

// A radius whose reach already covers the scene changes nothing when it grows a
// million times (issue 19: at 1e16 the vectors fell under the normalization guard).
TEST(Invariance, ARadiusCoveringTheSceneCanGrowAMillionTimes) {
    for (Quality q : all_tiers) {
        expect_same(render_tier(with_radius(room(), 1e16), q),
                    render_tier(with_radius(room(), 1e10), q),
                    std::string("radius_") + quality_name(q));
        expect_same(render_tier(spot_room(1e16), q), render_tier(spot_room(1e10), q),
                    std::string("spot_radius_") + quality_name(q));
    }
}

// A directional light's eye vector is not measured against the far plane.
TEST(Invariance, TheFarPlaneDoesNotMoveASunsHighlights) {
    for (Quality q : all_tiers)
        expect_same(render_tier(sun_room(1e16), q), render_tier(sun_room(100), q),
                    std::string("sun_far_") + quality_name(q));
}

// A constant normal is a direction: its length, however large or small, changes
// nothing (issue 19: (3e38, 3e38, 3e38) normalized in float was zero).
TEST(Invariance, AConstantNormalsLengthChangesNothing) {
    auto bumped = [](float length) {
        return with_gold_normal(room(), glm::vec3(0.3f, 0.2f, 1.0f) * length);
    };
    for (Quality q : all_tiers)
        for (float length : {3e38f, 1e-30f})
            expect_same(render_tier(bumped(length), q), render_tier(bumped(1.0f), q),
                        std::string("constant_normal_") + quality_name(q));
}

// A decal with polygon_offset shows over its surface whichever is listed first,
// where surfaces at equal depth show the later one.
TEST(Invariance, ADecalWinsWhereverItIsListed) {
    Scene last = decal_scene(true);
    Scene first = last;
    std::reverse(first.objects.begin(), first.objects.end());
    for (Quality q : all_tiers)
        expect_same(render_tier(first, q), render_tier(last, q),
                    std::string("decal_order_") + quality_name(q));
    const FrameView view{camera_at(last.camera, 0.0), W, H, 0.0};
    EXPECT_EQ(to_rgba8(render_reference(first, view.camera, 0.0, W, H)),
              to_rgba8(render_reference(last, view.camera, 0.0, W, H)));
}

// A texture beyond the GPU's limit is downscaled to fit (stability_gl_test.cpp,
// DeviceLimits); the reference that measures such a frame samples the same
// downscale, so the figure is the pipeline's error and not the downscale's, which
// is the same at every limit.
TEST(DeviceLimits, ADownscaledTextureIsMeasuredAgainstTheSameDownscale) {
    const Scene scene = load(data_path("stability/wide_texture.json"));
    const FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    for (int limit : {0, 4096, 256}) {
        SCOPED_TRACE("max_texture_size " + std::to_string(limit));
        RenderSettings settings = tier(Quality::Precise);
        settings.max_texture_size = limit;
        ReferenceOptions options;
        options.texture_side_limit = texture_side_limit(limit);
        const ReferenceImage reference = render_reference(scene, view.camera, 0.0, W, H, options);
        ErrorReport e = compare_with_reference(render_frame(scene, settings, view).rgba, reference);
        std::printf("wide texture at limit %d: %.2f dB\n", options.texture_side_limit, e.psnr);
        // Measured 59.24 / 59.23 / 59.16 dB at 16384 / 4096 / 256; before, against the
        // original texture, 54.17 / 46.09 / 33.14: the downscale's error, not the pipeline's.
        EXPECT_TRUE(within_bounds(e, 56.0)) << e.psnr << " dB";
    }
}

} // namespace
} // namespace lanterne::test

// Stencil shadow volumes against answers computed by hand. shadow.json: a camera 10 m
// above a 10 m grey floor (diffuse 0.5, ambient 0.1), a 2 x 0.1 x 2 m slab centered 1 m
// above it and a light of radius 6 at 2 m. From the light, the slab's top (at 1.05 m)
// is its outline: its shadow is that square scaled by 2 / (2 - 1.05), 4.21 m wide.
// From the camera, the slab's top hides the floor within 1 x 10 / 8.95 = 1.117 m of
// the center, so the shadow shows as a ring from 1.117 to 2.105 m.
#include "support/gl_support.h"
#include "support/scene_edits.h"

#include "backend/backend.h"
#include "frontend/plan.h"
#include "renderer/renderer.h"
#include "scene/state.h"

#include <cmath>

namespace lanterne::test {
namespace {

constexpr int W = 200, H = 200;
// 60 degrees of view over 200 pixels from 10 m: 10 tan(30) = 5.774 m a half side.
constexpr double kMetersPerPixel = 2.0 * 5.773502691896258 / W;
constexpr double kShadowHalf = 2.0 / (2.0 - 1.05);         // 2.105 m
constexpr double kHiddenHalf = 1.0 * 10.0 / (10.0 - 1.05); // 1.117 m

// The pixel where the camera sees the floor point (x, 0, z): +x right, -z up.
int column(double x) {
    return int(std::floor(W / 2.0 + x / kMetersPerPixel));
}
int row(double z) {
    return int(std::floor(H / 2.0 + z / kMetersPerPixel));
}

FrameView view_of(const Scene& scene) {
    return FrameView{camera_at(scene.camera, 0.0), W, H, 0.0};
}

Picture draw(const Scene& scene, const RenderToggles& toggles = {}, FrameStats* stats = nullptr,
             bool economy = true) {
    RenderSettings settings = settings_of(scene);
    settings.economy = economy;
    FrameView view = view_of(scene);
    view.count_fragments = stats != nullptr;
    return render_frame(scene, settings, view, toggles, stats);
}

// The floor's value at (x, z) lit by the lamp at (0, 2, 0): ambient plus Lambert
// times attenuation, in 8-bit levels.
double lit_floor(double x, double z) {
    const double d2 = x * x + z * z + 4.0;
    const double lambert = 2.0 / std::sqrt(d2);
    const double attenuation = std::max(0.0, 1.0 - d2 / 36.0);
    return 255.0 * (0.1 * 0.5 + 0.5 * lambert * attenuation);
}
constexpr double kAmbientFloor = 255.0 * 0.1 * 0.5;

// Floor points well inside the ring (0.25 m from either edge) and well outside the
// shadow (0.3 m past it, inside the light's reach).
const std::vector<std::pair<double, double>> kInShadow = {
    {1.6, 0.0}, {-1.6, 0.0}, {0.0, 1.6}, {0.0, -1.6}, {1.6, 1.6}, {-1.5, 1.8}, {1.85, -1.4}};
const std::vector<std::pair<double, double>> kLit = {{2.45, 0.0}, {-2.5, 0.5}, {0.0, 3.0},
                                                     {1.0, -2.6}, {3.5, 2.0},  {-2.6, -2.6}};

TEST(Shadows, ASlabCastsTheSquareTheLightProjects) {
    const Scene scene = load(data_path("gl/shadow.json"));
    const Picture shadowed = draw(scene);
    Scene unshadowed_scene = scene;
    unshadowed_scene.lights[0].shadows = false;
    const Picture unshadowed = draw(unshadowed_scene);
    for (auto [x, z] : kInShadow) {
        SCOPED_TRACE(testing::Message() << "in shadow at " << x << ", " << z);
        ASSERT_GT(std::max(std::abs(x), std::abs(z)), kHiddenHalf + 0.2);
        ASSERT_LT(std::max(std::abs(x), std::abs(z)), kShadowHalf - 0.2);
        for (int c = 0; c < 3; ++c) {
            // Ambient only; a level for rounding.
            EXPECT_NEAR(shadowed.at(column(x), row(z), c), kAmbientFloor, 1.0);
            // The light passed through the slab before shadows.
            EXPECT_GT(unshadowed.at(column(x), row(z), c), kAmbientFloor + 40.0);
        }
    }
    for (auto [x, z] : kLit) {
        SCOPED_TRACE(testing::Message() << "lit at " << x << ", " << z);
        for (int c = 0; c < 3; ++c) {
            // 3 levels: the tutorial tier's 64^3 attenuation texture and per-pixel
            // positions a half pixel from (x, z).
            EXPECT_NEAR(shadowed.at(column(x), row(z), c), lit_floor(x, z), 3.0);
            EXPECT_EQ(shadowed.at(column(x), row(z), c), unshadowed.at(column(x), row(z), c));
        }
    }
    // The slab's top faces the light and is lit as before.
    EXPECT_EQ(shadowed.at(W / 2, H / 2, 0), unshadowed.at(W / 2, H / 2, 0));
    EXPECT_GT(shadowed.at(W / 2, H / 2, 0), kAmbientFloor + 40.0);

    // Off the shadow's ring, only the edge pixels may differ: nothing changes at
    // more than a pixel from the outline or inside the slab's silhouette.
    int changed_far_from_edge = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const double fx = (x + 0.5 - W / 2.0) * kMetersPerPixel;
            const double fz = (y + 0.5 - H / 2.0) * kMetersPerPixel;
            const double r = std::max(std::abs(fx), std::abs(fz));
            const bool ring = r > kHiddenHalf && r < kShadowHalf;
            const bool near_edge = std::abs(r - kShadowHalf) < 1.5 * kMetersPerPixel ||
                                   std::abs(r - kHiddenHalf) < 1.5 * kMetersPerPixel;
            if (!ring && !near_edge && shadowed.at(x, y, 0) != unshadowed.at(x, y, 0))
                ++changed_far_from_edge;
        }
    EXPECT_EQ(changed_far_from_edge, 0);
    save(shadowed, "shadow_slab");
}

// The ring's checks, for casters that should cast the slab's shadow.
void expect_slab_shadow(const Picture& shadowed, const Picture& unshadowed) {
    for (auto [x, z] : kInShadow) {
        SCOPED_TRACE(testing::Message() << "in shadow at " << x << ", " << z);
        EXPECT_NEAR(shadowed.at(column(x), row(z), 0), kAmbientFloor, 1.0);
    }
    for (auto [x, z] : kLit) {
        SCOPED_TRACE(testing::Message() << "lit at " << x << ", " << z);
        EXPECT_EQ(shadowed.at(column(x), row(z), 0), unshadowed.at(column(x), row(z), 0));
    }
}

Scene without_shadows(Scene scene) {
    for (Light& light : scene.lights)
        light.shadows = false;
    return scene;
}

TEST(Shadows, AnOpenSquareShadowsFromEitherSide) {
    // shadow_square.json: the slab replaced by a one-sided 2 m square at the height of
    // its top, facing the light; then turned over, lit from behind. Open edges: a sheet.
    for (double turn : {0.0, 180.0}) {
        SCOPED_TRACE(turn);
        Scene scene = load(data_path("gl/shadow_square.json"));
        scene.objects[1].rotation_deg.x = turn;
        const Picture shadowed = draw(scene);
        expect_slab_shadow(shadowed, draw(without_shadows(scene)));
        // Turned over, the square is culled from above (its back faces the camera) and
        // lays no depth: the floor under it shows, in its shadow. Depth-pass would
        // count nothing there (no cap is drawn, and the sheet is not in the depth
        // buffer to stop the eye's ray), so a sheet is always depth-fail.
        if (turn != 0.0) {
            EXPECT_NEAR(shadowed.at(W / 2, H / 2, 0), kAmbientFloor, 1.0);
        }
        EXPECT_EQ(compare(shadowed, draw(scene, {}, nullptr, false), 1).fraction_over, 0.0);
    }
}

TEST(Shadows, TheEyeInsideAVolumeWithTheNearPlaneOutside) {
    // The camera 1 cm inside the slab's shadow, looking out along +x: its near plane,
    // 5 cm ahead, is outside the volume, so depth-pass is right, counting from the near
    // plane on: the volume's boundary between the eye and the near plane is clipped,
    // not clamped into the count.
    Scene scene = load(data_path("gl/shadow.json"));
    scene.camera.position = {1.57, 0.5, 0.0};
    scene.camera.target = {3.0, 0.5, 0.0};
    scene.camera.up = {0, 1, 0};
    scene.camera.near = 0.05;
    const FramePlan plan =
        plan_frame(scene, build_cull_data(scene), settings_of(scene), view_of(scene), {});
    ASSERT_EQ(plan.lights[0].shadow_volumes.size(), 1u);
    EXPECT_FALSE(plan.lights[0].shadow_volumes[0].depth_fail);
    const Picture pass = draw(scene), fail = draw(scene, {}, nullptr, false);
    EXPECT_EQ(compare(pass, fail, 1).fraction_over, 0.0);
    // The floor ahead, 2 m out, is lit.
    EXPECT_GT(pass.at(W / 2, H - 20, 0), kAmbientFloor + 20.0);
}

// shadow.json with a second, wider slab under the first, whose top hides the floor
// within 1.5 x 10 / 9.35 = 1.604 m: the floor is shadowed twice from there to the upper
// slab's shadow at 2.105 m.
Scene two_slabs() {
    Scene scene = load(data_path("gl/shadow.json"));
    Object lower = scene.objects[1];
    lower.name = "lower slab";
    lower.position.y = 0.6;
    lower.scale = {3.0, 0.1, 3.0};
    add_object(scene, lower);
    return scene;
}

TEST(Shadows, AMirroredCasterCastsTheSameShadow) {
    Scene scene = load(data_path("gl/shadow.json"));
    const Picture unshadowed = draw(without_shadows(scene));
    scene.objects[1].scale.x = -2.0; // the slab is symmetric: only the winding turns over
    expect_slab_shadow(draw(scene), unshadowed);
    // Where its volume overlaps an unmirrored one, a mirrored volume counted with the
    // wrong sign would cancel it.
    Scene two = two_slabs();
    two.objects[1].scale.x = -2.0;
    for (bool economy : {true, false}) {
        SCOPED_TRACE(economy);
        const Picture picture = draw(two, {}, nullptr, economy);
        for (auto [x, z] : {std::pair(1.85, 0.0), {0.0, -1.85}, {-1.85, 1.0}, {1.0, 1.9}})
            EXPECT_NEAR(picture.at(column(x), row(z), 0), kAmbientFloor, 1.0);
    }
}

TEST(Shadows, DepthFailAndDepthPassDrawTheSameImage) {
    // The economy picks depth-pass here (the camera is far above); without it every
    // volume is drawn depth-fail, with caps. Beyond the ring the camera's rays enter
    // and leave the volume below the floor: depth-fail must count both.
    for (const Scene& scene : {load(data_path("gl/shadow.json")), two_slabs()}) {
        const Picture pass = draw(scene), fail = draw(scene, {}, nullptr, false);
        EXPECT_EQ(compare(pass, fail, 1).fraction_over, 0.0);
    }
}

TEST(Shadows, TheCameraInsideTheVolumeNeedsDepthFail) {
    // Under the slab, looking down with a wide view: the near plane is in the shadow,
    // where depth-pass would miss the volume the camera never enters and light it.
    Scene scene = load(data_path("gl/shadow.json"));
    scene.camera.position = {0, 0.8, 0};
    scene.camera.fov_y_deg = 150.0;
    scene.camera.near = 0.05;
    const double half = 0.8 * std::tan(75.0 * 3.14159265358979323846 / 180.0); // 2.986 m
    auto pixel = [&](double x) { return int(std::floor(W / 2.0 + x / (2.0 * half / W))); };
    RenderSettings settings = settings_of(scene);
    const FramePlan plan = plan_frame(scene, build_cull_data(scene), settings, view_of(scene), {});
    ASSERT_EQ(plan.lights[0].shadow_volumes.size(), 1u);
    EXPECT_TRUE(plan.lights[0].shadow_volumes[0].depth_fail);
    const Picture shadowed = draw(scene);
    const Picture unshadowed = draw(without_shadows(scene));
    for (double x : {0.0, 0.7, -1.5, 1.8}) {
        SCOPED_TRACE(x);
        EXPECT_NEAR(shadowed.at(pixel(x), pixel(0.3), 0), kAmbientFloor, 1.0);
    }
    for (double x : {2.5, -2.6}) {
        SCOPED_TRACE(x);
        EXPECT_EQ(shadowed.at(pixel(x), pixel(0.0), 0), unshadowed.at(pixel(x), pixel(0.0), 0));
        EXPECT_GT(shadowed.at(pixel(x), pixel(0.0), 0), kAmbientFloor + 20.0);
    }
    save(shadowed, "shadow_camera_inside");
}

TEST(Shadows, DepthPassWhereTheCameraIsProvablyOutside) {
    const Scene scene = load(data_path("gl/shadow.json"));
    const FramePlan plan =
        plan_frame(scene, build_cull_data(scene), settings_of(scene), view_of(scene), {});
    ASSERT_EQ(plan.lights[0].shadow_volumes.size(), 1u);
    const ShadowVolumeDraw& volume = plan.lights[0].shadow_volumes[0];
    EXPECT_FALSE(volume.depth_fail);
    // No caps: the sides of the top's border alone, 4 x 8 segments, 2 triangles each.
    EXPECT_EQ(volume.count, 3u * 64u);
}

TEST(Shadows, WhatCastsNothingCostsNothing) {
    const Scene scene = load(data_path("gl/shadow.json"));
    FrameStats stats;
    draw(scene, {}, &stats);
    ASSERT_EQ(stats.lights.size(), 1u);
    EXPECT_EQ(stats.lights[0].shadow_volumes, 1);
    EXPECT_EQ(stats.lights[0].depth_fail_volumes, 0);
    EXPECT_EQ(stats.lights[0].shadow_triangles, 64u);
    EXPECT_GT(stats.lights[0].stencil_fragments, 0u);
    EXPECT_EQ(stats.shadow_triangles, 64u);

    auto expect_no_stencil_work = [](const FrameStats& s) {
        EXPECT_EQ(s.lights[0].shadow_volumes, 0);
        EXPECT_EQ(s.lights[0].shadow_triangles, 0u);
        EXPECT_EQ(s.lights[0].stencil_fragments, 0u);
    };
    {
        SCOPED_TRACE("shadows off");
        draw(without_shadows(scene), {}, &stats);
        expect_no_stencil_work(stats);
    }
    {
        SCOPED_TRACE("the toggle off");
        RenderToggles toggles;
        toggles.shadows = false;
        const Picture off = draw(scene, toggles, &stats);
        expect_no_stencil_work(stats);
        EXPECT_EQ(compare(off, draw(without_shadows(scene))).pixels_changed, 0u);
    }
    {
        SCOPED_TRACE("cast_shadows off");
        Scene s = scene;
        s.objects[1].cast_shadows = false;
        draw(s, {}, &stats);
        expect_no_stencil_work(stats);
    }
    {
        SCOPED_TRACE("a light that does not reach the slab");
        Scene s = scene;
        s.lights[0].position = {3.5, 0.5, 3.5};
        s.lights[0].radius = 1.5;
        const Picture picture = draw(s, {}, &stats);
        expect_no_stencil_work(stats);
        EXPECT_GT(stats.lights[0].draws, 0); // the pass itself is drawn
        EXPECT_EQ(compare(picture, draw(without_shadows(s))).pixels_changed, 0u);
    }
}

// The shadow volumes' vertex program is built with the renderer, as every variant a
// scene needs is, so the capture report lists it; a scene without shadows has none.
TEST(Shadows, TheVolumeProgramIsBuiltOnlyForAShadowedScene) {
    auto has_volume_program = [](const Scene& scene) {
        Diagnostics diag;
        std::unique_ptr<Renderer> renderer = Renderer::create(scene, diag);
        EXPECT_TRUE(renderer) << diag.to_string();
        if (!renderer)
            return false;
        for (const ProgramReport& p : renderer->programs())
            if (p.name == "shadow volume vertex")
                return p.native_instructions > 0;
        return false;
    };
    const Scene scene = load(data_path("gl/shadow.json"));
    EXPECT_TRUE(has_volume_program(scene));
    EXPECT_FALSE(has_volume_program(without_shadows(scene)));
}

TEST(Shadows, AVolumeOutOfViewIsCulledUnlessItsShadowFallsInView) {
    Scene scene = load(data_path("gl/shadow.json"));
    // Beside the view, 8 m off, the light between it and the view: its shadow falls
    // away from what the camera sees.
    scene.objects[1].position = {8.5, 1, 0};
    scene.lights[0].position = {6.5, 1, 0};
    scene.lights[0].radius = 5.0;
    FrameStats stats;
    draw(scene, {}, &stats);
    EXPECT_EQ(stats.lights[0].shadow_volumes, 0);
    // The same caster with the light beyond it: its shadow falls on the floor in view.
    scene.lights[0].position = {10.5, 1.5, 0};
    scene.lights[0].radius = 9.0;
    const Picture shadowed = draw(scene, {}, &stats);
    EXPECT_EQ(stats.lights[0].shadow_volumes, 1);
    EXPECT_GT(compare(shadowed, draw(without_shadows(scene))).pixels_changed, 100u);
}

TEST(Shadows, PassOrderDoesNotMatter) {
    // A second, wider slab under the first makes a doubly shadowed ring: the counts
    // a shadowed pass leaves in the stencil must not hide anything from a later pass
    // that guards against duplicates by pass number.
    Scene scene = two_slabs();
    Light plain = scene.lights[0];
    plain.shadows = false;
    plain.intensity = 0.3;
    plain.name = "plain";
    Light other = plain;
    other.position = {1, 3, 1};
    other.name = "other";
    Scene first = scene, last = scene;
    replace_lights(first, {plain, scene.lights[0], other});
    replace_lights(last, {plain, other, scene.lights[0]});
    const Picture a = draw(first), b = draw(last);
    EXPECT_EQ(compare(a, b, 1).fraction_over, 0.0);
}

} // namespace
} // namespace lanterne::test

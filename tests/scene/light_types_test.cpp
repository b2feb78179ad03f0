// Spot and directional lights (issue 12): their scene keys and errors, the spot's
// direction following its target, and the reference against values computed by hand:
// a spot straight down on a floor (the cone's edge where tan(fov / 2) * height puts it,
// the falloff along the axis, a projected 2x2 checker's quadrants) and a directional
// light at 45 degrees (Lambert cos 45 everywhere, a box's shadow offset by its height).
#include "frontend/plan.h"
#include "io/io.h"
#include "reference/reference.h"
#include "scene/scene.h"
#include "scene/state.h"
#include "support/light_scenes.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

using namespace lanterne;
using namespace lanterne::test;

namespace {

// ---- parsing ----

struct Parsed {
    Scene scene;
    Diagnostics diag;
    std::vector<std::string> errors; // "pointer: message"
};

Parsed parse_lights(const std::string& lights) {
    TempDir dir;
    Parsed p;
    const std::string file = dir.write("scene.json", "{\"lights\": [" + lights + "]}");
    p.scene = parse_scene(file, p.diag);
    for (const Diagnostic& d : p.diag.items()) {
        EXPECT_EQ(d.file, file);
        p.errors.push_back(d.path + ": " + d.message);
    }
    return p;
}

TEST(LightTypes, SpotKeysParse) {
    Parsed p = parse_lights(R"({"type": "spot", "position": [0, 4, 0], "target": [1, 0, 0],
        "fov_deg": 30, "aspect": 2, "radius": 9, "texture": "spot.png",
        "animation": {"target": {"path": {"keys": [[0, 1, 0, 0], [1, 2, 0, 0]]}}}})");
    ASSERT_TRUE(p.errors.empty()) << p.errors[0];
    ASSERT_EQ(p.scene.lights.size(), 1u);
    const Light& l = p.scene.lights[0];
    EXPECT_EQ(l.type, LightType::Spot);
    EXPECT_EQ(l.target, glm::dvec3(1, 0, 0));
    EXPECT_EQ(l.fov_deg, 30.0);
    EXPECT_EQ(l.aspect, 2.0);
    ASSERT_GE(l.texture, 0);
    const Texture& t = p.scene.textures[std::size_t(l.texture)];
    EXPECT_TRUE(t.clamp);
    EXPECT_EQ(t.where.pointer, "/lights/0/texture");
    EXPECT_EQ(std::filesystem::path(t.path).filename(), "spot.png");
    ASSERT_TRUE(l.target_motion.path);
    EXPECT_EQ(l.target_motion.path->keys.size(), 2u);
}

TEST(LightTypes, DirectionalKeysParse) {
    Parsed p =
        parse_lights(R"({"type": "directional", "direction": [1, -1, 0], "color": [1, 0.5, 0.25],
        "intensity": 2, "shadows": true})");
    ASSERT_TRUE(p.errors.empty()) << p.errors[0];
    const Light& l = p.scene.lights[0];
    EXPECT_EQ(l.type, LightType::Directional);
    EXPECT_EQ(l.direction, glm::dvec3(1, -1, 0));
    EXPECT_TRUE(l.shadows);
}

TEST(LightTypes, ErrorsNameTheKey) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {R"({"type": "spot", "position": [0, 1, 0]})",
         "/lights/0: a spot light needs \"target\", the point it aims at"},
        {R"({"type": "spot", "position": [0, 1, 0], "target": [0, 1, 0]})",
         "/lights/0/target: is the spot's position: the spot has no direction"},
        {R"({"type": "spot", "target": [0, -1, 0], "fov_deg": 180})",
         "/lights/0/fov_deg: must be from 1 to 170, got 180"},
        {R"({"type": "spot", "target": [0, -1, 0], "aspect": 0})",
         "/lights/0/aspect: must be from 0.01 to 100, got 0"},
        {R"({"type": "spot", "target": [0, -1, 0], "direction": [0, -1, 0]})",
         "/lights/0/direction: does not apply to a spot light (see \"type\")"},
        {R"({"type": "directional"})",
         "/lights/0: a directional light needs \"direction\", where it shines"},
        {R"({"type": "directional", "direction": [0, 0, 0]})",
         "/lights/0/direction: must be a non-zero vector, got [0,0,0]"},
        {R"({"type": "directional", "direction": [0, -1, 0], "position": [1, 2, 3]})",
         "/lights/0/position: does not apply to a directional light (see \"type\")"},
        {R"({"type": "directional", "direction": [0, -1, 0], "radius": 3})",
         "/lights/0/radius: does not apply to a directional light (see \"type\")"},
        {R"({"type": "directional", "direction": [0, -1, 0], "animation": {"orbit": {}}})",
         "/lights/0/animation/orbit: does not apply to a directional light: it has no position"},
        {R"({"fov_deg": 30})", "/lights/0/fov_deg: does not apply to a point light (see \"type\")"},
        {R"({"animation": {"target": {"path": {"keys": [[0, 1, 0, 0]]}}}})",
         "/lights/0/animation/target: does not apply to a point light: only a spot has a target"},
    };
    for (const auto& [json, error] : cases) {
        Parsed p = parse_lights(json);
        ASSERT_EQ(p.errors.size(), 1u) << json;
        EXPECT_EQ(p.errors[0], error) << json;
    }
    Parsed typo = parse_lights(R"({"type": "spto"})");
    ASSERT_EQ(typo.errors.size(), 1u);
    EXPECT_NE(typo.errors[0].find("/lights/0/type"), std::string::npos) << typo.errors[0];
    EXPECT_NE(typo.errors[0].find("spot"), std::string::npos) << typo.errors[0];
}

// ---- animation ----

TEST(LightTypes, SpotDirectionFollowsItsTarget) {
    Light spot;
    spot.type = LightType::Spot;
    spot.position = {0.0, 4.0, 0.0};
    spot.target = {0.0, 0.0, 0.0};
    Path path;
    path.keys = {{0.0, {0.0, 0.0, 0.0}}, {2.0, {4.0, 0.0, 0.0}}};
    spot.target_motion.path = path;
    spot.fov_deg = 60.0;
    spot.aspect = 2.0;
    const LightState at0 = light_at(spot, 0.0);
    EXPECT_NEAR(glm::length(at0.direction - glm::dvec3(0, -1, 0)), 0.0, 1e-12);
    // At t = 2 the target is (4, 0, 0): 45 degrees down toward +x.
    const LightState at2 = light_at(spot, 2.0);
    EXPECT_NEAR(glm::length(at2.direction - glm::normalize(glm::dvec3(1, -1, 0))), 0.0, 1e-12);
    EXPECT_NEAR(at2.tan_half_y, std::tan(glm::radians(30.0)), 1e-12);
    EXPECT_NEAR(at2.tan_half_x, 2.0 * std::tan(glm::radians(30.0)), 1e-12);
    // The target itself projects to the image's center, at its distance along the axis.
    glm::dvec2 uv;
    double depth = 0.0;
    ASSERT_TRUE(spot_project(at2, {4.0, 0.0, 0.0}, &uv, &depth));
    EXPECT_NEAR(uv.x, 0.5, 1e-12);
    EXPECT_NEAR(uv.y, 0.5, 1e-12);
    EXPECT_NEAR(depth, std::sqrt(32.0), 1e-12);
    EXPECT_FALSE(spot_project(at2, {-4.0, 8.0, 0.0}, &uv, &depth)); // behind the light

    Light sun;
    sun.type = LightType::Directional;
    sun.direction = {0.0, -3.0, 0.0};
    EXPECT_EQ(light_at(sun, 5.0).direction, glm::dvec3(0, -1, 0));
}

// ---- the reference ----

constexpr double kTol = 1e-9; // double rounding of the hand formula and the shader's

ReferenceImage render(const Scene& scene) {
    ReferenceOptions options;
    options.threads = 2;
    return render_reference(scene, top_camera(), 0.0, kSize, kSize, options);
}

glm::dvec3 rgb_at(const ReferenceImage& image, std::size_t i) {
    return {image.rgb[3 * i], image.rgb[3 * i + 1], image.rgb[3 * i + 2]};
}

TEST(LightTypesReference, SpotConeEdgeFalloffAndLambert) {
    const ReferenceImage image = render(floor_scene(down_spot(), false));
    int inside = 0, outside = 0;
    for_floor_pixels(
        image, 0, to_cone_edge, 1.5 * footprint(), [&](const glm::dvec3& p, std::size_t i) {
            const bool in = std::abs(p.x) < kHalfWidth && std::abs(p.z) < kHalfWidth;
            const glm::dvec3 to_light = glm::dvec3(0, 4, 0) - p;
            // Falloff along the axis: depth 4 of radius 8 everywhere on the floor.
            const double lit = kAmbient + (1.0 - 0.25) * 4.0 / glm::length(to_light);
            EXPECT_NEAR(rgb_at(image, i).r, in ? lit : kAmbient, kTol) << p.x << "," << p.z;
            inside += in;
            outside += !in;
        });
    // The cone covers 4.6 of the 8.7 m seen: both sides are well represented.
    EXPECT_GT(inside, 2000);
    EXPECT_GT(outside, 2000);
}

TEST(LightTypesReference, SpotProjectsACheckerByQuadrant) {
    Scene scene = floor_scene(down_spot(), false, true);
    const ReferenceImage image = render(scene);
    int counts[4] = {0, 0, 0, 0};
    for_floor_pixels(image, 0, checker_exact_distance, 1.5 * footprint(),
                     [&](const glm::dvec3& p, std::size_t i) {
                         const glm::dvec3 rgb = rgb_at(image, i), texel = checker_texel(p);
                         const double lambert = 0.75 * 4.0 / glm::length(glm::dvec3(0, 4, 0) - p);
                         for (int c = 0; c < 3; ++c)
                             EXPECT_NEAR(rgb[c], kAmbient + lambert * texel[c], kTol)
                                 << p.x << "," << p.z;
                         ++counts[int(p.x > 0.0) + 2 * int(p.z < 0.0)];
                     });
    for (int q = 0; q < 4; ++q)
        EXPECT_GT(counts[q], 50) << q;
}

TEST(LightTypesReference, DirectionalLambertAndBoxShadow) {
    const ReferenceImage image = render(floor_scene(sun_at_45(), true));
    int shadowed = 0, lit = 0;
    for_floor_pixels(
        image, 0, to_box_shadow_edge, 2.0 * footprint(), [&](const glm::dvec3& p, std::size_t i) {
            const bool dark = in_box_shadow(p);
            EXPECT_NEAR(image.rgb[3 * i], dark ? kAmbient : kAmbient + std::sqrt(0.5), kTol)
                << p.x << "," << p.z;
            shadowed += dark;
            lit += !dark;
        });
    // The dark strip seen past the box's top is about 0.6 x 0.65 m of interior: ~50 px.
    EXPECT_GT(shadowed, 40);
    EXPECT_GT(lit, 5000);
    // The box's top, lit at 45 degrees too, far from its edges.
    int top = 0;
    const int checked = for_floor_pixels(
        image, 1, [](const glm::dvec3&) { return 1.0; }, 0.0,
        [&](const glm::dvec3&, std::size_t i) {
            top += std::abs(image.rgb[3 * i] - (kAmbient + std::sqrt(0.5))) < kTol;
        });
    EXPECT_GT(top, 0.8 * checked);
}

} // namespace

namespace {

// ---- the front end ----

FramePlan plan_of(const Scene& scene) {
    return plan_frame(scene, build_cull_data(scene), settings_of(scene),
                      FrameView{top_camera(), kSize, kSize, 0.0}, RenderToggles{});
}

TEST(LightTypesPlan, ASpotReachesWhatItsPyramidHoldsNotItsSphere) {
    const FramePlan down = plan_of(floor_scene(down_spot(), true));
    ASSERT_EQ(down.lights.size(), 1u);
    EXPECT_EQ(down.lights[0].skip, SkipReason::None);
    EXPECT_EQ(down.lights[0].interactions.size(), 2u); // the floor and the box
    // The scissor is the projection of the pyramid cut at its radius, 8 m down the
    // axis, 16 m from the camera: 2 * 8 tan(30) m wide there, 12 / 16 of that on the
    // floor (plus a pixel of rounding), not the viewport.
    const Scissor& s = down.lights[0].scissor;
    const double expected = 2.0 * 8.0 * std::tan(glm::radians(30.0)) * 12.0 / 16.0 / footprint();
    EXPECT_NEAR(s.width, expected, 3.0);
    EXPECT_NEAR(s.height, expected, 3.0);

    // Turned up, the spot's pyramid holds nothing, though its sphere (radius 8, 4 m
    // above the floor) holds both objects.
    Light up = down_spot();
    up.target = {0.0, 8.0, 0.0};
    EXPECT_EQ(plan_of(floor_scene(up, true)).lights[0].skip, SkipReason::ReachesNothing);
    Light point = down_spot();
    point.type = LightType::Point;
    EXPECT_EQ(plan_of(floor_scene(point, true)).lights[0].interactions.size(), 2u);
}

TEST(LightTypesPlan, ADirectionalLightReachesEverythingWithTheWholeViewport) {
    const FramePlan plan = plan_of(floor_scene(sun_at_45(), true));
    const LightPass& pass = plan.lights[0];
    EXPECT_EQ(pass.skip, SkipReason::None);
    EXPECT_EQ(pass.scissor.width, kSize);
    EXPECT_EQ(pass.scissor.height, kSize);
    EXPECT_EQ(pass.interactions.size(), 2u);
    ASSERT_EQ(pass.shadow_volumes.size(), 2u); // the floor is an open sheet, the box closed
    for (const ShadowVolumeDraw& v : pass.shadow_volumes) {
        EXPECT_EQ(v.object_light.w, 0.0); // a direction, not a point
        EXPECT_TRUE(v.depth_fail);
    }
    // Every far vertex of the box's volume is the one point at infinity.
    const ShadowVolumeDraw& box = pass.shadow_volumes[1];
    int far = 0;
    for (std::uint32_t k = box.first; k < box.first + box.count; ++k)
        far += plan.shadow_vertices[k].w == 0.0f;
    EXPECT_GT(far, 0);
}

} // namespace

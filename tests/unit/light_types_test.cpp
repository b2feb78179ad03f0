// Spot and directional lights (issue 12): their scene keys and errors, the spot's
// direction following its target, and the reference against values computed by hand:
// a spot straight down on a floor (the cone's edge where tan(fov / 2) * height puts it,
// the falloff along the axis, a projected 2x2 checker's quadrants) and a directional
// light at 45 degrees (Lambert cos 45 everywhere, a box's shadow offset by its height).
#include "camera/camera.h"
#include "content/content.h"
#include "reference/reference.h"
#include "scene/scene.h"
#include "scene/scene_builder.h"
#include "temp_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

using namespace lanterne;
using lanterne::test::TempDir;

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
    EXPECT_EQ(t.json_path, "/lights/0/texture");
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

constexpr int kSize = 101;
constexpr double kAmbient = 0.125;
constexpr double kTol = 1e-9;
constexpr double kFovDeg = 40.0; // the camera's

// A 20 x 20 m white floor at y = 0 and, optionally, a white unit cube standing on it
// centered on (0, 0.5, 0), with `light`.
Scene floor_scene(const Light& light, bool box) {
    Scene scene;
    scene.ambient = glm::vec3(float(kAmbient));
    SceneBuilder builder(scene);
    Material white;
    white.name = "white";
    white.diffuse.kind = Slot::Kind::Constant;
    white.diffuse.constant = glm::vec3(1.0f);
    const int material = builder.add_material(white);
    content::PolyMesh floor;
    content::add_grid(floor, {-10, 0, 10}, {20, 0, 0}, {0, 0, -20}, 1, 1, {0, 0}, {1, 0}, {0, 1});
    Object f;
    f.name = "floor";
    f.mesh = builder.add_mesh("<floor>", content::to_mesh(floor));
    f.material = material;
    builder.add_object(f);
    if (box) {
        Object o;
        o.name = "box";
        o.material = material;
        o.mesh = builder.add_mesh("<box>", content::to_mesh(content::cube(2)));
        o.position = {0.0, 0.5, 0.0};
        builder.add_object(o);
    }
    builder.add_light(light);
    builder.finish();
    return scene;
}

// Straight down from 12 m, +x right, -z up the image, a third of a pixel off the
// axes so that no edge runs through pixel centers.
CameraState top_camera() {
    CameraState c;
    c.position = {0.013, 12.0, 0.007};
    c.target = {0.013, 0.0, 0.007};
    c.up = {0.0, 0.0, -1.0};
    c.fov_y_deg = kFovDeg;
    return c;
}

ReferenceImage render(const Scene& scene) {
    ReferenceOptions options;
    options.threads = 2;
    return render_reference(scene, top_camera(), 0.0, kSize, kSize, options);
}

double footprint() { // a pixel's width on the floor, 12 m below
    return 12.0 * 2.0 * std::tan(glm::radians(kFovDeg) / 2.0) / kSize;
}

// Calls `check(point, rgb)` for every pixel showing object `object` whose floor point
// is farther than `margin` from every edge `distance_to_edge` measures.
void for_floor_pixels(const ReferenceImage& image, int object,
                      const std::function<double(const glm::dvec3&)>& distance_to_edge,
                      double margin,
                      const std::function<void(const glm::dvec3&, const glm::dvec3&)>& check,
                      int* checked) {
    const PixelRays rays(top_camera(), kSize, kSize);
    *checked = 0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const std::size_t i = std::size_t(y) * kSize + x;
            if (image.object[i] != object)
                continue;
            const CameraRay ray = rays.through(x, y);
            const glm::dvec3 p = ray.origin + ray.direction * (-ray.origin.y / ray.direction.y);
            if (distance_to_edge(p) <= margin)
                continue;
            check(p, {image.rgb[3 * i], image.rgb[3 * i + 1], image.rgb[3 * i + 2]});
            ++*checked;
        }
}

Light down_spot() {
    Light spot;
    spot.type = LightType::Spot;
    spot.position = {0.0, 4.0, 0.0};
    spot.target = {0.0, 0.0, 0.0};
    spot.fov_deg = 60.0;
    spot.radius = 8.0;
    return spot;
}

// The cone's half width on the floor, 4 m below: tan(30 degrees) * 4.
const double kHalfWidth = std::tan(glm::radians(30.0)) * 4.0;

double to_cone_edge(const glm::dvec3& p) {
    return std::min(std::abs(std::abs(p.x) - kHalfWidth), std::abs(std::abs(p.z) - kHalfWidth));
}

TEST(LightTypesReference, SpotConeEdgeFalloffAndLambert) {
    const ReferenceImage image = render(floor_scene(down_spot(), false));
    int inside = 0, outside = 0, checked = 0;
    for_floor_pixels(
        image, 0, to_cone_edge, 1.5 * footprint(),
        [&](const glm::dvec3& p, const glm::dvec3& rgb) {
            const bool in = std::abs(p.x) < kHalfWidth && std::abs(p.z) < kHalfWidth;
            const glm::dvec3 to_light = glm::dvec3(0, 4, 0) - p;
            // Falloff along the axis: depth 4 of radius 8 everywhere on the floor.
            const double lit = kAmbient + (1.0 - 0.25) * 4.0 / glm::length(to_light);
            EXPECT_NEAR(rgb.r, in ? lit : kAmbient, kTol) << p.x << "," << p.z;
            inside += in;
            outside += !in;
        },
        &checked);
    // The cone covers 4.6 of the 8.7 m seen: both sides are well represented.
    EXPECT_GT(inside, 2000);
    EXPECT_GT(outside, 2000);
}

TEST(LightTypesReference, SpotProjectsACheckerByQuadrant) {
    Light spot = down_spot();
    Scene scene = floor_scene(spot, false);
    // A 2x2 image, top row first: red, green over blue, white.
    Texture t;
    t.path = "<checker>";
    t.clamp = true;
    t.image.width = t.image.height = 2;
    t.image.rgba = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
    scene.textures.push_back(t);
    scene.lights[0].texture = int(scene.textures.size()) - 1;
    const ReferenceImage image = render(scene);
    // Image u runs along +x and v along -z (up is -Z for a spot straight down).
    // Texels are exact within a quarter of the image from its edges, so the pixels
    // checked are inside the cone with |x| and |z| beyond a quarter of its width.
    auto distance = [](const glm::dvec3& p) {
        const double quarter = kHalfWidth / 2.0;
        return std::min({std::abs(p.x) - quarter, kHalfWidth - std::abs(p.x),
                         std::abs(p.z) - quarter, kHalfWidth - std::abs(p.z)});
    };
    int counts[4] = {0, 0, 0, 0};
    int checked = 0;
    for_floor_pixels(
        image, 0, distance, 1.5 * footprint(),
        [&](const glm::dvec3& p, const glm::dvec3& rgb) {
            const bool right = p.x > 0.0, up = p.z < 0.0;
            const glm::dvec3 texel = up ? (right ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0))
                                        : (right ? glm::dvec3(1, 1, 1) : glm::dvec3(0, 0, 1));
            const double lambert = 0.75 * 4.0 / glm::length(glm::dvec3(0, 4, 0) - p);
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(rgb[c], kAmbient + lambert * texel[c], kTol) << p.x << "," << p.z;
            ++counts[int(right) + 2 * int(up)];
        },
        &checked);
    for (int q = 0; q < 4; ++q)
        EXPECT_GT(counts[q], 50) << q;
}

TEST(LightTypesReference, DirectionalLambertAndBoxShadow) {
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = {1.0, -1.0, 0.0}; // 45 degrees down, toward +x
    sun.shadows = true;
    const ReferenceImage image = render(floor_scene(sun, true));
    // The unit box's shadow: its top edge at height 1 lands 1 m further along +x, so
    // the floor is dark for x in [0.5, 1.5] (the box hides [-0.5, 0.5]), |z| < 0.5.
    auto to_shadow_edge = [](const glm::dvec3& p) {
        return std::min({std::abs(p.x - 1.5), std::abs(p.x - 0.5), std::abs(std::abs(p.z) - 0.5),
                         std::abs(p.x + 0.5)});
    };
    int shadowed = 0, lit = 0, checked = 0;
    for_floor_pixels(
        image, 0, to_shadow_edge, 2.0 * footprint(),
        [&](const glm::dvec3& p, const glm::dvec3& rgb) {
            const bool dark = p.x > 0.5 && p.x < 1.5 && std::abs(p.z) < 0.5;
            EXPECT_NEAR(rgb.r, dark ? kAmbient : kAmbient + std::sqrt(0.5), kTol)
                << p.x << "," << p.z;
            shadowed += dark;
            lit += !dark;
        },
        &checked);
    // The dark strip seen past the box's top is about 0.6 x 0.65 m of interior: ~50 px.
    EXPECT_GT(shadowed, 40);
    EXPECT_GT(lit, 5000);
    // The box's top, lit at 45 degrees too, far from its edges.
    int top = 0;
    for_floor_pixels(
        image, 1, [](const glm::dvec3&) { return 1.0; }, 0.0,
        [&](const glm::dvec3&, const glm::dvec3& rgb) {
            top += std::abs(rgb.r - (kAmbient + std::sqrt(0.5))) < kTol;
        },
        &checked);
    EXPECT_GT(top, 0.8 * checked);
}

} // namespace

// configs/doorway.json: the warm light in the west room stops at the dividing wall
// (x = 0, 0.2 m thick, a doorway |z| < 0.6 m under a lintel at 2.2 m) and reaches the
// east room's floor only through the doorway. Each floor point below is chosen by
// geometry, checked here: within the warm light's reach, facing it, and either
// behind the wall or seen by the light through the doorway.
#include "support/gl_support.h"

#include "geometry/camera.h"
#include "scene/state.h"

#include <cmath>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;
constexpr double kTime = 2.0;
constexpr double kWallX = 0.0, kDoorHalfWidth = 0.6, kDoorTop = 2.2;

struct Pixel {
    int x = 0, y = 0;
};

// Where the camera sees the world point p, rows from the top.
Pixel pixel_of(const Scene& scene, glm::dvec3 p) {
    const CameraState camera = camera_at(scene.camera, kTime);
    const glm::dvec4 clip =
        projection_matrix(camera, double(W) / H) * view_matrix(camera) * glm::dvec4(p, 1.0);
    const glm::dvec2 ndc = glm::dvec2(clip) / clip.w;
    return {int(std::floor((ndc.x * 0.5 + 0.5) * W)), int(std::floor((0.5 - ndc.y * 0.5) * H))};
}

// Where the segment from the light to p crosses the dividing wall's middle plane.
glm::dvec3 wall_crossing(glm::dvec3 light, glm::dvec3 p) {
    const double s = (kWallX - light.x) / (p.x - light.x);
    return light + s * (p - light);
}

Picture draw(const Scene& scene) {
    return render(scene, kTime, W, H);
}

// A light's contribution at a pixel: the render with it less the render without it.
int contribution(const Picture& with, const Picture& without, Pixel p, int channel) {
    return with.at(p.x, p.y, channel) - without.at(p.x, p.y, channel);
}

TEST(Doorway, TheWarmLightStopsAtTheWallAndSpillsThroughTheDoorway) {
    const Scene scene = load(source_path("configs/doorway.json"));
    ASSERT_EQ(scene.lights.at(0).name, "warm");
    ASSERT_TRUE(scene.lights[0].shadows);
    const Light& warm = scene.lights[0];
    const glm::dvec3 light = light_at(warm, kTime).position;
    ASSERT_LT(light.x, kWallX - 1.0) << "the warm light is in the west room";

    Scene unshadowed_scene = scene;
    unshadowed_scene.lights[0].shadows = false;
    Scene dark_scene = scene;
    dark_scene.lights.erase(dark_scene.lights.begin());
    const Picture shadowed = draw(scene), unshadowed = draw(unshadowed_scene),
                  dark = draw(dark_scene);
    const std::vector<bool> floor = object_mask(scene, "floor", W, H);

    auto expect_reachable_floor = [&](glm::dvec3 p, Pixel px) {
        ASSERT_GE(px.x, 0);
        ASSERT_LT(px.x, W);
        ASSERT_GE(px.y, 0);
        ASSERT_LT(px.y, H);
        ASSERT_TRUE(floor[std::size_t(px.y) * W + px.x]) << "the camera sees the floor there";
        // Within 80% of the radius, so the attenuation leaves a visible light, and
        // under the light: the floor faces it.
        ASSERT_LT(glm::length(light - p), 0.8 * warm.radius);
        ASSERT_GT(light.y, p.y);
    };

    // East-room floor behind the wall: the segment to the light meets the wall
    // 0.3 m or more beside the doorway.
    for (glm::dvec3 p : {glm::dvec3(1.5, 0, 2.6), {1.0, 0, -2.4}, {1.2, 0, 2.2}}) {
        SCOPED_TRACE(testing::Message() << "behind the wall at " << p.x << ", " << p.z);
        const Pixel px = pixel_of(scene, p);
        expect_reachable_floor(p, px);
        ASSERT_GT(std::abs(wall_crossing(light, p).z), kDoorHalfWidth + 0.3);
        // Without shadows the warm light passes through the wall (its red most of all)...
        EXPECT_GT(contribution(unshadowed, dark, px, 0), 12);
        // ...with them it adds nothing; a level for the blend's rounding.
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(contribution(shadowed, dark, px, c), 0, 1) << "channel " << c;
    }

    // East-room floor the light sees through the doorway, 0.2 m or more inside its frame.
    for (glm::dvec3 p : {glm::dvec3(1.2, 0, 0.0), {2.0, 0, 0.4}, {1.6, 0, 0.3}}) {
        SCOPED_TRACE(testing::Message() << "in the doorway's light at " << p.x << ", " << p.z);
        const Pixel px = pixel_of(scene, p);
        expect_reachable_floor(p, px);
        const glm::dvec3 crossing = wall_crossing(light, p);
        ASSERT_LT(std::abs(crossing.z), kDoorHalfWidth - 0.2);
        ASSERT_LT(crossing.y, kDoorTop - 0.2);
        EXPECT_GT(contribution(shadowed, dark, px, 0), 12);
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(shadowed.at(px.x, px.y, c), unshadowed.at(px.x, px.y, c)) << "channel " << c;
    }
    save(shadowed, "doorway_shadowed");
    save(unshadowed, "doorway_unshadowed");
}

} // namespace
} // namespace lanterne::test

// Issue 21: a camera that gives no "near" or "far" gets planes fitted to the scene's
// bounds at every frame (scene/state.h: fit_depth_range), so that a model in any unit
// is not clipped whole by the old 0.05 to 100.
#include "geometry/camera.h"
#include "io/io.h"
#include "scene/scene.h"
#include "scene/state.h"
#include "support/cube_obj.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace lanterne {
namespace {

using test::cube_obj; // scaled 280 by the scenes: 560 across
using test::TempDir;

Scene load_box(TempDir& dir, const std::string& camera) {
    dir.write("box.obj", cube_obj);
    Diagnostics diag;
    Scene scene = load_scene(
        dir.write("scene.json", R"({"camera": )" + camera +
                                    R"(, "objects": [{"mesh": "box.obj", "scale": [280, 280, 280]}],
                      "lights": [{"type": "directional", "direction": [0, -1, -1]}]})"),
        diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    return scene;
}

// Every corner of the box [-280, 280]^3 between the planes, and the planes sane.
void expect_planes_hold_the_box(const CameraState& camera) {
    const glm::dmat4 view = view_matrix(camera);
    for (int k = 0; k < 8; ++k) {
        const glm::dvec3 corner(k & 1 ? 280 : -280, k & 2 ? 280 : -280, k & 4 ? 280 : -280);
        const double depth = -(view * glm::dvec4(corner, 1.0)).z;
        if (depth > 0.0) {
            EXPECT_GT(depth, camera.near) << "corner " << k;
        }
        EXPECT_LT(depth, camera.far) << "corner " << k;
    }
    EXPECT_GT(camera.near, 0.0);
    EXPECT_TRUE(std::isfinite(camera.far));
    // Depth precision: a fitted range stays within the ratio 24 bits separate.
    EXPECT_LE(camera.far / camera.near, fitted_depth_ratio * (1.0 + 1e-12));
}

TEST(FittedDepth, AModel560AcrossSeenFrom800IsHeldByThePlanes) {
    TempDir dir;
    const Scene scene = load_box(dir, R"({"position": [0, 0, 800], "target": [0, 0, 0]})");
    EXPECT_FALSE(scene.camera.near.has_value());
    EXPECT_FALSE(scene.camera.far.has_value());
    const CameraState camera = camera_at(scene.camera, 0.0);
    expect_planes_hold_the_box(camera);
    // Corners 520 to 1080 deep: near is half the nearest, far 1.1 times the farthest.
    EXPECT_NEAR(camera.near, 260.0, 1e-9);
    EXPECT_NEAR(camera.far, 1188.0, 1e-9);
}

TEST(FittedDepth, TheyFollowAnOrbitingCameraAtEveryFrame) {
    TempDir dir;
    const Scene scene = load_box(dir, R"({"position": [0, 0, 800], "target": [0, 0, 0],
                 "animation": {"orbit": {"radius": 1500, "period_s": 8}}})");
    for (double t : {0.0, 1.0, 2.5, 5.0})
        expect_planes_hold_the_box(camera_at(scene.camera, t));
}

TEST(FittedDepth, ACameraInsideTheBoundsGetsANearAtTheRatioNeverZero) {
    TempDir dir;
    const Scene scene = load_box(dir, R"({"position": [0, 0, 100], "target": [0, 0, 0]})");
    const CameraState camera = camera_at(scene.camera, 0.0);
    expect_planes_hold_the_box(camera);
    EXPECT_NEAR(camera.far / camera.near, fitted_depth_ratio, 1e-6);
}

TEST(FittedDepth, GivenPlanesAreKeptAndTheOtherIsFittedAroundThem) {
    TempDir dir;
    const Scene both = load_box(dir, R"({"position": [0, 0, 800], "target": [0, 0, 0],
                                         "near": 1, "far": 5000})");
    EXPECT_EQ(camera_at(both.camera, 0.0).near, 1.0);
    EXPECT_EQ(camera_at(both.camera, 0.0).far, 5000.0);
    TempDir other;
    const CameraState far_only = camera_at(
        load_box(other, R"({"position": [0, 0, 800], "target": [0, 0, 0], "far": 100})").camera,
        0.0);
    EXPECT_EQ(far_only.far, 100.0); // cuts the box: the load warns (tests/programs/view_test)
    EXPECT_GT(far_only.near, 0.0);
    EXPECT_LT(far_only.near, far_only.far);
    TempDir third;
    const CameraState near_only = camera_at(
        load_box(third, R"({"position": [0, 0, 800], "target": [0, 0, 0], "near": 2000})").camera,
        0.0);
    EXPECT_EQ(near_only.near, 2000.0);
    EXPECT_GT(near_only.far, near_only.near);
}

TEST(FittedDepth, ASceneTheDefaultsHoldKeepsThem) {
    // The box scaled 1 (2 across) seen from 6: 0.05 to 100 hold it, and the scenes
    // written for them render as before.
    TempDir dir;
    dir.write("box.obj", cube_obj);
    Diagnostics diag;
    const Scene scene = load_scene(
        dir.write("scene.json", R"({"camera": {"position": [0, 0, 6], "target": [0, 0, 0]},
                                    "objects": [{"mesh": "box.obj"}]})"),
        diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    const CameraState camera = camera_at(scene.camera, 0.0);
    EXPECT_EQ(camera.near, camera_default_near);
    EXPECT_EQ(camera.far, camera_default_far);
}

TEST(FittedDepth, ASceneBuiltInCodeWithoutBoundsKeepsTheOldDefaults) {
    const CameraState camera = camera_at(Camera{}, 0.0);
    EXPECT_EQ(camera.near, camera_default_near);
    EXPECT_EQ(camera.far, camera_default_far);
}

} // namespace
} // namespace lanterne

// The view a scene without "camera" gets, and the light a scene without lights gets.
#include "geometry/camera.h"
#include "io/io.h"
#include "scene/builder.h"
#include "scene/framing.h"
#include "scene/scene.h"
#include "scene/state.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace lanterne {
namespace {

using test::TempDir;

std::vector<glm::dvec3> corners(const glm::dvec3& lo, const glm::dvec3& hi) {
    std::vector<glm::dvec3> out;
    for (int c = 0; c < 8; ++c)
        out.push_back({(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z});
    return out;
}

// Every corner inside the clip volume (left, right, bottom, top, near, far).
void expect_in_view(const CameraState& camera, const glm::dvec3& lo, const glm::dvec3& hi,
                    double aspect) {
    const glm::dmat4 clip = projection_matrix(camera, aspect) * view_matrix(camera);
    for (const glm::dvec3& p : corners(lo, hi)) {
        const glm::dvec4 q = clip * glm::dvec4(p, 1.0);
        EXPECT_GT(q.w, 0.0);
        for (int axis = 0; axis < 3; ++axis)
            EXPECT_LE(std::abs(q[axis]), q.w) << "corner " << p.x << ", " << p.y << ", " << p.z
                                              << " axis " << axis << " at aspect " << aspect;
    }
}

void expect_finite(const CameraState& camera) {
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_TRUE(std::isfinite(camera.position[axis]));
        EXPECT_TRUE(std::isfinite(camera.target[axis]));
    }
    EXPECT_TRUE(std::isfinite(camera.near));
    EXPECT_TRUE(std::isfinite(camera.far));
    EXPECT_GT(camera.near, 0.0);
    EXPECT_GT(camera.far, camera.near);
    EXPECT_GT(glm::length(camera.position - camera.target), 0.0);
}

CameraState framed(const glm::dvec3& lo, const glm::dvec3& hi) {
    CameraState camera;
    EXPECT_TRUE(frame_box(lo, hi, 60.0, &camera));
    return camera;
}

const glm::dvec3 chair_lo(-1.9, 0.0, -2.2), chair_hi(2.1, 7.5, 1.8);

// The README documents the fit as for a square view (aspect 1).
constexpr double documented_aspect = 1.0;

TEST(Framing, EveryCornerIsInsideTheViewAtTheDocumentedAspectAndWider) {
    // A tall model (the height binds) and a long one (the width binds).
    const glm::dvec3 long_lo(-12.0, 0.0, -1.0), long_hi(8.0, 1.5, 2.0);
    for (auto [lo, hi] : {std::pair{chair_lo, chair_hi}, std::pair{long_lo, long_hi}}) {
        const CameraState camera = framed(lo, hi);
        expect_finite(camera);
        for (double aspect : {documented_aspect, 4.0 / 3.0, 16.0 / 9.0})
            expect_in_view(camera, lo, hi, aspect);
        // As close as the fit allows: some corner reaches the margin-shrunk edge.
        const glm::dmat4 clip = projection_matrix(camera, documented_aspect) * view_matrix(camera);
        double widest = 0.0;
        for (const glm::dvec3& p : corners(lo, hi)) {
            const glm::dvec4 q = clip * glm::dvec4(p, 1.0);
            widest = std::max({widest, std::abs(q.x / q.w), std::abs(q.y / q.w)});
        }
        EXPECT_NEAR(widest, 1.0 / framing_margin, 1e-9);
    }
}

TEST(Framing, LooksAtTheCenterFromTheFrontRightAndAbove) {
    const CameraState camera = framed(chair_lo, chair_hi);
    const glm::dvec3 center = (chair_lo + chair_hi) * 0.5;
    EXPECT_LT(glm::length(camera.target - center), 1e-12);
    const glm::dvec3 to_eye = glm::normalize(camera.position - camera.target);
    EXPECT_GT(to_eye.x, 0.0); // right
    EXPECT_GT(to_eye.y, 0.0); // above
    EXPECT_GT(to_eye.z, 0.0); // front
    EXPECT_NEAR(glm::degrees(std::atan2(to_eye.x, to_eye.z)), framing_azimuth_deg, 1e-9);
    EXPECT_NEAR(glm::degrees(std::asin(to_eye.y)), framing_elevation_deg, 1e-9);
    EXPECT_EQ(camera.up, glm::dvec3(0.0, 1.0, 0.0));
}

TEST(Framing, NearAndFarBracketTheCorners) {
    const CameraState camera = framed(chair_lo, chair_hi);
    double nearest = HUGE_VAL, farthest = 0.0;
    for (const glm::dvec3& p : corners(chair_lo, chair_hi)) {
        nearest = std::min(nearest, glm::length(p - camera.position));
        farthest = std::max(farthest, glm::length(p - camera.position));
    }
    EXPECT_LT(camera.near, nearest);
    EXPECT_GT(camera.far, farthest);
    // Large enough to keep depth precision: a sizeable part of the way to the box.
    EXPECT_GT(camera.near, 0.2 * nearest);
}

TEST(Framing, ScalingTheSceneScalesTheDistanceAndKeepsTheDirection) {
    const CameraState small = framed(chair_lo, chair_hi);
    const CameraState large = framed(chair_lo * 1e6, chair_hi * 1e6);
    const glm::dvec3 small_offset = small.position - small.target;
    const glm::dvec3 large_offset = large.position - large.target;
    EXPECT_NEAR(glm::length(large_offset) / glm::length(small_offset), 1e6, 1e6 * 1e-12);
    EXPECT_LT(glm::length(glm::normalize(large_offset) - glm::normalize(small_offset)), 1e-12);
    EXPECT_NEAR(large.near / small.near, 1e6, 1e-6);
    EXPECT_NEAR(large.far / small.far, 1e6, 1e-6);
}

TEST(Framing, TinyAndHugeScenesStayFiniteAndFramed) {
    for (double scale : {1e-6, 1e-3, 1.0, 1e3, 1e7}) {
        const glm::dvec3 lo = chair_lo * scale + glm::dvec3(3.0 * scale, 0.0, 0.0);
        const glm::dvec3 hi = chair_hi * scale + glm::dvec3(3.0 * scale, 0.0, 0.0);
        const CameraState camera = framed(lo, hi);
        SCOPED_TRACE(scale);
        expect_finite(camera);
        expect_in_view(camera, lo, hi, documented_aspect);
    }
}

TEST(Framing, AFlatObjectASegmentAndAPointAreFramed) {
    // A floor of zero thickness, a wall facing +Z, and a box seen along its diagonal.
    const glm::dvec3 floor_lo(-5.0, 0.0, -5.0), floor_hi(5.0, 0.0, 5.0);
    const glm::dvec3 wall_lo(-5.0, 0.0, 0.0), wall_hi(5.0, 3.0, 0.0);
    const glm::dvec3 along = framing_direction() * 2.0;
    for (auto [lo, hi] : {std::pair{floor_lo, floor_hi}, std::pair{wall_lo, wall_hi}}) {
        const CameraState camera = framed(lo, hi);
        expect_finite(camera);
        expect_in_view(camera, lo, hi, documented_aspect);
    }
    const CameraState segment = framed(glm::min(-along, along), glm::max(-along, along));
    expect_finite(segment);
    expect_in_view(segment, glm::min(-along, along), glm::max(-along, along), documented_aspect);
    for (const glm::dvec3& point : {glm::dvec3(0.0), glm::dvec3(2.0, -1.0, 4e6)}) {
        const CameraState camera = framed(point, point);
        expect_finite(camera);
        expect_in_view(camera, point, point, documented_aspect);
        EXPECT_EQ(camera.target, point);
    }
}

TEST(Framing, AnEmptyOrInfiniteBoxLeavesTheCameraAlone) {
    CameraState camera;
    camera.position = {1.0, 2.0, 3.0};
    EXPECT_FALSE(frame_box(glm::dvec3(HUGE_VAL), glm::dvec3(-HUGE_VAL), 60.0, &camera));
    EXPECT_FALSE(frame_box(glm::dvec3(0.0), glm::dvec3(HUGE_VAL), 60.0, &camera));
    EXPECT_FALSE(frame_box(glm::dvec3(1.0), glm::dvec3(0.0), 60.0, &camera));
    EXPECT_EQ(camera.position, glm::dvec3(1.0, 2.0, 3.0));
}

// A 7.5-tall box away from the origin, as a real model comes.
const char* chair_obj = "v 1 0 -1\nv 3 0 -1\nv 3 7.5 -1\nv 1 7.5 -1\n"
                        "v 1 0 1\nv 3 0 1\nv 3 7.5 1\nv 1 7.5 1\n"
                        "f 1 4 3 2\nf 5 6 7 8\nf 1 5 8 4\nf 2 3 7 6\nf 4 8 7 3\nf 1 2 6 5\n";

bool warned(const Diagnostics& diag, const std::string& text) {
    for (const Diagnostic& d : diag.warnings())
        if (d.to_string().find(text) != std::string::npos)
            return true;
    return false;
}

// A scene of one triangle facing `normal` (unit), drawn through `scale`.
Scene one_face(const glm::dvec3& normal, const glm::dvec3& scale = glm::dvec3(1.0)) {
    const glm::dvec3 helper = std::abs(normal.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
    const glm::dvec3 u = glm::normalize(glm::cross(helper, normal));
    const glm::dvec3 v = glm::cross(normal, u); // (u, v, normal) right-handed: CCW seen from normal
    Mesh mesh;
    for (const glm::dvec3& p : {glm::dvec3(0.0), u, v}) {
        Vertex vertex;
        vertex.position = glm::vec3(p);
        mesh.vertices.push_back(vertex);
    }
    mesh.indices = {0, 1, 2};
    mesh.submeshes.push_back({0, 3, -1});
    Scene scene;
    SceneBuilder builder(scene);
    Object object;
    object.mesh = builder.add_mesh("<face>", mesh);
    object.material = builder.default_material();
    object.scale = scale;
    builder.add_object(object);
    builder.finish();
    return scene;
}

TEST(Framing, ALoneFaceIsSeenFromTheSideItFaces) {
    // assimp's regr_3429812.obj: a quad facing up and away from the preferred view,
    // which sees only its culled back.
    const glm::dvec3 away = glm::normalize(glm::dvec3(-0.37, 0.85, -0.30));
    ASSERT_LT(glm::dot(away, framing_direction()), 0.0);
    for (const glm::dvec3& normal :
         {away, glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, -1), glm::dvec3(0, -1, 0)}) {
        const glm::dvec3 to_eye = framing_direction(one_face(normal));
        EXPECT_GT(glm::dot(to_eye, normal), 0.5)
            << normal.x << ", " << normal.y << ", " << normal.z;
    }
    // And phase 2 frames it from there.
    Scene scene = one_face(away);
    Diagnostics diag;
    apply_default_view(scene, false, diag);
    EXPECT_GT(glm::dot(glm::normalize(scene.camera.position - scene.camera.target), away), 0.5);
    // A floor is seen from well above, not at a grazing 25 degrees.
    EXPECT_GT(framing_direction(one_face({0, 1, 0})).y, 0.9);
    // Mirrored, the face turns the other way, and so does the view.
    const glm::dvec3 mirrored = framing_direction(one_face({1, 0, 0}, {-1, 1, 1}));
    EXPECT_LT(mirrored.x, -0.3);
}

// Bounds whose framing camera would sit beyond the coordinate limit (a mesh at 1e30
// through a scale of 1e18): no camera the scene file could hold, so none is made up.
TEST(DefaultView, BoundsTooLargeToFrameKeepTheDefaultCamera) {
    Scene scene = one_face({0, 0, 1}, glm::dvec3(1e18));
    scene.objects[0].position = glm::dvec3(1e17);
    const Camera before = scene.camera;
    Diagnostics diag;
    apply_default_view(scene, false, diag);
    EXPECT_EQ(scene.camera.position, before.position);
    EXPECT_NE(diag.warnings_to_string().find("too large to frame"), std::string::npos)
        << diag.warnings_to_string();
}

TEST(Framing, AClosedModelKeepsThePreferredView) {
    TempDir dir;
    dir.write("box.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                         "f 1 4 3 2\nf 5 6 7 8\nf 1 5 8 4\nf 2 3 7 6\nf 4 8 7 3\nf 1 2 6 5\n");
    Diagnostics diag;
    Scene scene =
        load_scene(dir.write("scene.json", R"({"objects": [{"mesh": "box.obj"}]})"), diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    const glm::dvec3 to_eye = framing_direction(scene);
    EXPECT_EQ(to_eye, framing_direction());
    EXPECT_NEAR(glm::dot(glm::normalize(scene.camera.position - scene.camera.target), to_eye), 1.0,
                1e-12);

    // Long and flat (a closed model shows more of itself from some sides, as
    // assimp's WusonOBJ does), and with a small one-sided part turned away: still
    // closed enough to keep the preferred view.
    dir.write("part.obj", "v 0 0 0\nv 0 0 1\nv 0 1 0\nf 1 2 3\n"); // faces -X, area 0.5
    scene = load_scene(dir.write("long.json", R"({"objects": [
        {"mesh": "box.obj", "scale": [1, 0.2, 10]},
        {"mesh": "part.obj", "position": [0, 0, 0.5]}]})"),
                       diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    EXPECT_EQ(framing_direction(scene), framing_direction());
}

TEST(DefaultView, AOneLineSceneGetsAFramedCameraAndADefaultLight) {
    TempDir dir;
    dir.write("x.obj", chair_obj);
    Diagnostics diag;
    LoadRecord record;
    Scene scene = load_scene(dir.write("scene.json", R"({"objects": [{"mesh": "x.obj"}]})"), diag,
                             {}, &record);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    EXPECT_FALSE(record.camera_given);
    const glm::dvec3 lo(1.0, 0.0, -1.0), hi(3.0, 7.5, 1.0);
    const CameraState camera = camera_at(scene.camera, 0.0);
    EXPECT_LT(glm::length(camera.target - (lo + hi) * 0.5), 1e-9);
    expect_in_view(camera, lo, hi, documented_aspect);

    ASSERT_EQ(scene.lights.size(), 1u);
    EXPECT_TRUE(scene.default_light);
    const Light& light = scene.lights[0];
    EXPECT_EQ(light.name, "default");
    EXPECT_EQ(light.position, camera.position);
    EXPECT_EQ(light.color, glm::dvec3(1.0));
    EXPECT_EQ(light.intensity, 1.0);
    for (const glm::dvec3& p : corners(lo, hi))
        EXPECT_GT(light.radius, 1.5 * glm::length(p - light.position));

    EXPECT_TRUE(warned(diag, "/camera: no camera: the view frames the scene's bounds"));
    EXPECT_TRUE(warned(diag, "/lights: no lights: a default light at the camera is used"));
}

TEST(DefaultView, AnEmptySceneKeepsTheDefaultCameraAndGetsNoLight) {
    TempDir dir;
    Diagnostics diag;
    Scene scene = load_scene(dir.write("scene.json", "{}"), diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    const Camera defaults;
    EXPECT_EQ(scene.camera.position, defaults.position);
    EXPECT_EQ(scene.camera.target, defaults.target);
    EXPECT_EQ(scene.camera.near, defaults.near);
    EXPECT_EQ(scene.camera.far, defaults.far);
    EXPECT_TRUE(scene.lights.empty());
    EXPECT_FALSE(scene.default_light);
    EXPECT_TRUE(diag.warnings().empty());
}

TEST(DefaultView, AGivenCameraIsKeptAndItsMovingCameraCarriesTheLight) {
    TempDir dir;
    dir.write("x.obj", chair_obj);
    Diagnostics diag;
    LoadRecord record;
    Scene scene =
        load_scene(dir.write("scene.json",
                             R"({"camera": {"position": [0, 4, 30], "target": [2, 3, 0], "far": 500,
                      "animation": {"orbit": {"radius": 30, "period_s": 8}}},
                      "objects": [{"mesh": "x.obj"}]})"),
                   diag, {}, &record);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    EXPECT_TRUE(record.camera_given);
    EXPECT_EQ(scene.camera.position, glm::dvec3(0.0, 4.0, 30.0));
    EXPECT_EQ(scene.camera.far, 500.0);
    EXPECT_FALSE(warned(diag, "/camera"));
    ASSERT_EQ(scene.lights.size(), 1u);
    for (double t : {0.0, 1.0, 2.5, 6.0})
        EXPECT_LT(glm::length(light_at(scene.lights[0], t).position -
                              camera_at(scene.camera, t).position),
                  1e-9)
            << t;
}

TEST(DefaultView, ASceneWithLightsGetsNoDefaultLight) {
    TempDir dir;
    dir.write("x.obj", chair_obj);
    Diagnostics diag;
    Scene scene = load_scene(dir.write("scene.json", R"({"objects": [{"mesh": "x.obj"}],
                                       "lights": [{"position": [0, 9, 9], "radius": 40}]})"),
                             diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    ASSERT_EQ(scene.lights.size(), 1u);
    EXPECT_FALSE(scene.default_light);
    EXPECT_EQ(scene.lights[0].radius, 40.0);
    EXPECT_FALSE(warned(diag, "/lights"));
}

TEST(CameraJson, TheSceneAndACaptureScriptReadBackTheSameCamera) {
    CameraState camera;
    camera.position = {0.1 + 0.2, -1234567.891234567, 1e-7};
    camera.target = {2.0 / 3.0, 1.0, -7.25e5};
    camera.up = {0.0, 0.9999999999, 0.01};
    camera.fov_y_deg = 47.123456789012345;
    camera.near = 0.012345678901234567;
    camera.far = 98765.4321;
    const std::string json = camera_json(camera);

    TempDir dir;
    Diagnostics diag;
    const Scene scene = parse_scene(dir.write("scene.json", "{\"camera\": " + json + "}"), diag);
    ASSERT_TRUE(diag.empty()) << json << "\n" << diag.to_string();
    const CaptureScript script = parse_capture_script(
        dir.write("script.json", "{\"frames\": [{\"camera\": " + json + "}]}"), Camera{}, diag);
    ASSERT_TRUE(diag.empty()) << json << "\n" << diag.to_string();
    ASSERT_EQ(script.frames.size(), 1u);
    for (const Camera& read : {scene.camera, script.frames[0].camera}) {
        EXPECT_EQ(read.position, camera.position) << json;
        EXPECT_EQ(read.target, camera.target) << json;
        EXPECT_EQ(read.up, camera.up) << json;
        EXPECT_EQ(read.fov_y_deg, camera.fov_y_deg) << json;
        EXPECT_EQ(read.near, camera.near) << json;
        EXPECT_EQ(read.far, camera.far) << json;
    }
}

} // namespace
} // namespace lanterne

// The lighting front end (engine/lighting/plan.h) without a GL context: which
// lights a frame skips and why, which objects each light pass draws, the
// scissor rectangles, mirrored transforms, the economy switched off, and the
// decisions the back end only reads (program, texture binding, the light in
// object space for custom programs).
#include "frontend/plan.h"
#include "scene/builder.h"
#include "scene/state.h"
#include "support/quad_mesh.h"
#include "support/scene_edits.h"

#include <gtest/gtest.h>

#include <variant>

using namespace lanterne;

namespace {

constexpr int kWidth = 200, kHeight = 100;

using test::quad_mesh;

// One quad mesh and one material; objects and lights are added by each test, all
// through the SceneBuilder. The camera at (0, 0, 5) looks down -Z.
Scene quad_scene() {
    Scene scene;
    scene.file = "plan_test.json";
    SceneBuilder builder(scene);
    builder.add_mesh("quad.obj", quad_mesh());
    Material m;
    m.name = "plain";
    m.diffuse.kind = Slot::Kind::Constant;
    m.diffuse.constant = glm::vec3(0.8f);
    builder.add_material(m);
    builder.finish();
    scene.camera.position = {0.0, 0.0, 5.0};
    scene.camera.target = {0.0, 0.0, 0.0};
    return scene;
}

Object& add_quad(Scene& scene, glm::dvec3 position, glm::dvec3 scale = glm::dvec3(1.0),
                 int material = 0) {
    Object o;
    o.name = "quad" + std::to_string(scene.objects.size());
    o.mesh = 0;
    o.material = material;
    o.position = position;
    o.scale = scale;
    return scene.objects[std::size_t(test::add_object(scene, o))];
}

Light& add_light(Scene& scene, glm::dvec3 position, double radius) {
    Light l;
    l.name = "light" + std::to_string(scene.lights.size());
    l.position = position;
    l.radius = radius;
    test::add_light(scene, l);
    return scene.lights.back();
}

FramePlan plan(const Scene& scene, RenderSettings settings = {}) {
    FrameView view;
    view.camera = camera_at(scene.camera, 0.0);
    view.width = kWidth;
    view.height = kHeight;
    return plan_frame(scene, build_cull_data(scene), settings, view, RenderToggles{});
}

void expect_scissor(const Scissor& s, int x, int y, int width, int height) {
    EXPECT_EQ(s.x, x);
    EXPECT_EQ(s.y, y);
    EXPECT_EQ(s.width, width);
    EXPECT_EQ(s.height, height);
}

} // namespace

TEST(Plan, SkipReasonsHaveTheReportText) {
    EXPECT_EQ(skip_reason_text(SkipReason::None), nullptr);
    EXPECT_STREQ(skip_reason_text(SkipReason::Dark), "dark");
    EXPECT_STREQ(skip_reason_text(SkipReason::OutsideView), "outside the view");
    EXPECT_STREQ(skip_reason_text(SkipReason::OffScreen), "off screen");
    EXPECT_STREQ(skip_reason_text(SkipReason::ReachesNothing), "reaches nothing visible");
    EXPECT_STREQ(skip_reason_text(SkipReason::ReachesNoObject), "reaches no object");
}

TEST(Plan, LightBehindTheCameraIsOutsideTheView) {
    Scene scene = quad_scene();
    add_quad(scene, {0.0, 0.0, 0.0});
    // Behind the camera too, and lit by it: the light reaches an object, out of view.
    add_quad(scene, {0.0, 0.0, 21.0});
    add_light(scene, {0.0, 0.0, 20.0}, 2.0); // the camera is at z = 5, looking at -Z
    FramePlan p = plan(scene);
    ASSERT_EQ(p.lights.size(), 1u);
    EXPECT_EQ(p.lights[0].skip, SkipReason::OutsideView);
    EXPECT_TRUE(p.lights[0].interactions.empty());
    EXPECT_FALSE(p.lights[0].dark);
    // The ambient pass draws the objects anyway.
    ASSERT_EQ(p.ambient.size(), 2u);
    EXPECT_EQ(p.ambient[0].range.first, 0u);
    EXPECT_EQ(p.ambient[0].range.count, 6u);
}

// Issue 21: a light whose radius touches no object at all is the scene's mistake, not
// the view's: the report says so, in view or not.
TEST(Plan, LightWhoseRadiusTouchesNoObjectReachesNoObject) {
    Scene scene = quad_scene();
    add_quad(scene, {0.0, 0.0, 0.0});
    add_light(scene, {0.0, 0.0, -30.0}, 5.0); // in view, 30 behind the quad
    add_light(scene, {0.0, 0.0, 40.0}, 5.0);  // behind the camera
    add_light(scene, {0.0, 0.0, -4.9}, 5.0);  // 4.9 from the quad: reaches it, from behind
    FramePlan p = plan(scene);
    ASSERT_EQ(p.lights.size(), 3u);
    EXPECT_EQ(p.lights[0].skip, SkipReason::ReachesNoObject);
    EXPECT_EQ(p.lights[1].skip, SkipReason::ReachesNoObject);
    EXPECT_EQ(p.lights[2].skip, SkipReason::ReachesNothing);
    // Without the economy nothing is skipped.
    RenderSettings naive;
    naive.economy = false;
    EXPECT_EQ(plan(scene, naive).lights[0].skip, SkipReason::None);
}

TEST(Plan, LightTouchingOneObjectOfTwoDrawsOnlyThatOne) {
    Scene scene = quad_scene();
    add_quad(scene, {-3.0, 0.0, 0.0});
    add_quad(scene, {3.0, 0.0, 0.0});
    add_light(scene, {3.0, 0.0, 1.0}, 1.5); // 1 from the right quad, ~6.1 from the left
    FramePlan p = plan(scene);
    ASSERT_EQ(p.lights.size(), 1u);
    const LightPass& pass = p.lights[0];
    EXPECT_EQ(pass.skip, SkipReason::None);
    ASSERT_EQ(pass.interactions.size(), 1u);
    const Interaction& in = pass.interactions[0];
    EXPECT_EQ(in.object, 1);
    EXPECT_EQ(in.material, 0);
    EXPECT_FALSE(in.mirrored);
    ASSERT_EQ(in.ranges.size(), 1u);
    EXPECT_EQ(in.ranges[0].first, 0u);
    EXPECT_EQ(in.ranges[0].count, 6u);
    // An engine variant for the material's features, which fetches only its textures.
    ASSERT_TRUE(std::holds_alternative<LightFeatures>(in.program));
    EXPECT_EQ(std::get<LightFeatures>(in.program).diffuse, Source::Constant);
    EXPECT_EQ(in.textures, TextureBinding::MaterialTextures);
    EXPECT_EQ(p.ambient[1].textures, TextureBinding::MaterialTextures);
}

TEST(Plan, ScissorAtTheScreenEdgeIsClippedToTheViewport) {
    // fov 90 and aspect 2: projection[0][0] = 0.5, projection[1][1] = 1. A sphere
    // of radius 6 at depth 10 and x = 10: vertically tan(asin(0.6)) = 0.75 either
    // side, pixels 12.5 and 87.5; horizontally from 0.5 * tan(45 deg - asin(0.6 /
    // sqrt(2))) = 0.180958 (pixel 118.096) past the right edge.
    Scene scene = quad_scene();
    scene.camera.position = {0.0, 0.0, 0.0};
    scene.camera.target = {0.0, 0.0, -1.0};
    scene.camera.fov_y_deg = 90.0;
    add_quad(scene, {10.0, 0.0, -12.0});
    add_light(scene, {10.0, 0.0, -10.0}, 6.0);
    FramePlan p = plan(scene);
    const LightPass& pass = p.lights[0];
    EXPECT_EQ(pass.skip, SkipReason::None);
    expect_scissor(pass.scissor, 118, 12, 82, 76);
    EXPECT_EQ(pass.scissor.x + pass.scissor.width, kWidth);
    EXPECT_EQ(pass.interactions.size(), 1u);
}

TEST(Plan, CameraInsideTheLightsSphereScissorsTheWholeViewport) {
    Scene scene = quad_scene();
    add_quad(scene, {0.0, 0.0, 0.0});
    add_light(scene, {0.0, 0.0, 2.5}, 3.0); // 2.5 from the camera and from the quad
    FramePlan p = plan(scene);
    const LightPass& pass = p.lights[0];
    EXPECT_EQ(pass.skip, SkipReason::None);
    expect_scissor(pass.scissor, 0, 0, kWidth, kHeight);
    EXPECT_EQ(pass.interactions.size(), 1u);
}

TEST(Plan, MirroredObjectIsFlaggedAndCulledByItsFlippedNormal) {
    // Mirrored in x, the quad's triangles wind clockwise seen from +Z, yet its
    // front still faces +Z (the GPU draws it with clockwise fronts).
    Scene scene = quad_scene();
    add_quad(scene, {0.0, 0.0, 0.0}, {-1.0, 1.0, 1.0});
    add_light(scene, {0.0, 0.0, 1.0}, 1.5);
    const CullData cull = build_cull_data(scene);
    const Cluster& cluster = cull.objects[0].submeshes[0][0];
    EXPECT_TRUE(cluster.flat);
    EXPECT_NEAR(cluster.normal.z, 1.0, 1e-12);

    FramePlan p = plan(scene);
    ASSERT_EQ(p.ambient.size(), 1u);
    EXPECT_TRUE(p.ambient[0].mirrored);
    ASSERT_EQ(p.lights[0].interactions.size(), 1u);
    EXPECT_TRUE(p.lights[0].interactions[0].mirrored);

    // Behind its front side the light reaches nothing visible.
    scene.lights[0].position = {0.0, 0.0, -1.0};
    p = plan(scene);
    EXPECT_EQ(p.lights[0].skip, SkipReason::ReachesNothing);
    EXPECT_TRUE(p.lights[0].interactions.empty());
}

TEST(Plan, DarkLightIsSkipped) {
    Scene scene = quad_scene();
    add_quad(scene, {0.0, 0.0, 0.0});
    add_light(scene, {0.0, 0.0, 1.0}, 2.0).color = glm::dvec3(0.0);
    add_light(scene, {0.0, 0.0, 1.0}, 2.0).intensity = 0.0;
    FramePlan p = plan(scene);
    for (const LightPass& pass : p.lights) {
        EXPECT_EQ(pass.skip, SkipReason::Dark);
        EXPECT_TRUE(pass.dark);
        EXPECT_TRUE(pass.interactions.empty());
    }
}

TEST(Plan, WithoutTheEconomyEveryLightDrawsEveryObjectOverTheWholeViewport) {
    Scene scene = quad_scene();
    add_quad(scene, {-3.0, 0.0, 0.0});
    add_quad(scene, {3.0, 0.0, 0.0});
    add_light(scene, {3.0, 0.0, 1.0}, 1.5);  // reaches one object
    add_light(scene, {0.0, 0.0, 20.0}, 2.0); // behind the camera
    add_light(scene, {0.0, 0.0, 1.0}, 2.0).color = glm::dvec3(0.0);
    RenderSettings settings;
    settings.economy = false;
    FramePlan p = plan(scene, settings);
    ASSERT_EQ(p.lights.size(), 3u);
    for (const LightPass& pass : p.lights) {
        EXPECT_EQ(pass.skip, SkipReason::None);
        expect_scissor(pass.scissor, 0, 0, kWidth, kHeight);
        ASSERT_EQ(pass.interactions.size(), 2u);
        // Last to first (see LightPass).
        EXPECT_EQ(pass.interactions[0].object, 1);
        EXPECT_EQ(pass.interactions[1].object, 0);
        for (const Interaction& in : pass.interactions) {
            EXPECT_EQ(in.textures, TextureBinding::EveryUnit);
            ASSERT_TRUE(std::holds_alternative<LightFeatures>(in.program));
            EXPECT_EQ(std::get<LightFeatures>(in.program).normal, Source::Texture);
        }
    }
    // Dark all the same: the useful-fragment count leaves it out.
    EXPECT_FALSE(p.lights[0].dark);
    EXPECT_TRUE(p.lights[2].dark);
    for (const AmbientDraw& d : p.ambient)
        EXPECT_EQ(d.textures, TextureBinding::EveryUnit);
}

TEST(Plan, CustomProgramGetsTheLightInObjectSpace) {
    Scene scene = quad_scene();
    Material custom = scene.materials[0];
    custom.name = "custom";
    custom.has_program = true;
    add_quad(scene, {1.0, 2.0, 3.0}, glm::dvec3(2.0), test::add_material(scene, custom));
    add_light(scene, {3.0, 2.0, 4.0}, 3.0);
    FramePlan p = plan(scene);
    ASSERT_EQ(p.lights[0].interactions.size(), 1u);
    const Interaction& in = p.lights[0].interactions[0];
    ASSERT_TRUE(std::holds_alternative<CustomLightProgram>(in.program));
    EXPECT_EQ(std::get<CustomLightProgram>(in.program).material, 1);
    EXPECT_EQ(in.textures, TextureBinding::EveryUnit);
    // (light - position) / scale, and 0.5 / radius with the radius in object units.
    EXPECT_NEAR(in.object_light.x, 1.0, 1e-12);
    EXPECT_NEAR(in.object_light.y, 0.0, 1e-12);
    EXPECT_NEAR(in.object_light.z, 0.5, 1e-12);
    EXPECT_NEAR(in.object_light.w, 0.5 * 2.0 / 3.0, 1e-12);
    // The ambient pass stays the engine's.
    EXPECT_EQ(p.ambient[0].textures, TextureBinding::MaterialTextures);
}

TEST(Plan, ModelsAreTheObjectTransforms) {
    Scene scene = quad_scene();
    Object& o = add_quad(scene, {1.0, -2.0, 0.5}, {2.0, 1.0, -1.0});
    o.rotation_deg = {10.0, 20.0, 30.0};
    FramePlan p = plan(scene);
    ASSERT_EQ(p.models.size(), 1u);
    EXPECT_EQ(p.models[0], object_transform(scene.objects[0]));
}

// The front end's shadow geometry: when depth-pass is safe, and the box a volume can
// reach within the light's radius.
TEST(ShadowPlanning, DepthPassOnlyWhereTheNearPlaneIsClearOfTheCaster) {
    // A near rectangle 1 m wide at z = 0, the light 4 m in front of it.
    const glm::dvec3 near[4] = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}};
    const glm::dvec3 light(0, 0, 4);
    // Between them: the near plane is in its shadow.
    EXPECT_FALSE(near_plane_clear_of_shadow(light, near, {-0.1, -0.1, 1.9}, {0.1, 0.1, 2.1}));
    // Behind the light, beside the hull, behind the near plane: clear.
    EXPECT_TRUE(near_plane_clear_of_shadow(light, near, {-0.1, -0.1, 5}, {0.1, 0.1, 6}));
    EXPECT_TRUE(near_plane_clear_of_shadow(light, near, {2, -0.1, 1.9}, {2.2, 0.1, 2.1}));
    EXPECT_TRUE(near_plane_clear_of_shadow(light, near, {-0.1, -0.1, -2}, {0.1, 0.1, -1}));
    // Beside the hull but inside its bounding box: only the hull's slanted face
    // separates them (at z = 2 the hull is 0.5 m wide).
    EXPECT_TRUE(near_plane_clear_of_shadow(light, near, {0.4, 0.4, 1.9}, {0.5, 0.5, 2.1}));
    // Overlapping the hull: depth-fail.
    EXPECT_FALSE(near_plane_clear_of_shadow(light, near, {0.2, 0.2, 1.9}, {0.5, 0.5, 2.1}));
}

TEST(ShadowPlanning, AVolumeIsBoundedWithinTheLightsReach) {
    glm::dvec3 min, max;
    // A unit box 2 m from the light along +x, reach 6: pushed 3 times as far.
    ASSERT_TRUE(shadow_volume_bounds({0, 0, 0}, 6.0, {2, -0.5, -0.5}, {3, 0.5, 0.5}, &min, &max));
    EXPECT_DOUBLE_EQ(min.x, 2.0);
    EXPECT_DOUBLE_EQ(max.x, 9.0);
    EXPECT_DOUBLE_EQ(max.y, 1.5);
    EXPECT_DOUBLE_EQ(min.z, -1.5);
    // Every point of the cone within the reach is inside.
    for (double t : {0.2, 0.5, 1.0})
        for (double y : {-0.5, 0.0, 0.5}) {
            const glm::dvec3 through(2.0, y, 0.5 * t);
            const glm::dvec3 far = through * (6.0 / glm::length(through));
            EXPECT_LE(far.x, max.x);
            EXPECT_GE(far.y, min.y);
            EXPECT_LE(far.y, max.y);
        }
    // The light inside the box, or an unbounded reach: no bound.
    EXPECT_FALSE(shadow_volume_bounds({0, 0, 0}, 6.0, {-1, -1, -1}, {1, 1, 1}, &min, &max));
    EXPECT_FALSE(shadow_volume_bounds({0, 0, 0}, HUGE_VAL, {2, 0, 0}, {3, 1, 1}, &min, &max));
}

TEST(LightVolumePlanning, TheMeshHoldsTheSphereAndFacesOut) {
    const std::vector<glm::vec3>& t = light_volume_triangles();
    ASSERT_EQ(t.size(), 3u * 320u);
    double nearest = 1e9, farthest = 0.0;
    for (std::size_t i = 0; i < t.size(); i += 3) {
        const glm::dvec3 a(t[i]), b(t[i + 1]), c(t[i + 2]);
        const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
        // Counter-clockwise from outside, and every face outside the unit sphere.
        EXPECT_GT(glm::dot(n, a + b + c), 0.0);
        nearest = std::min(nearest, glm::dot(n, a));
        farthest = std::max({farthest, glm::length(a), glm::length(b), glm::length(c)});
    }
    EXPECT_GE(nearest, 1.0);
    EXPECT_LT(farthest, 1.02); // and close to it: few pixels past the radius are marked
}

TEST(LightVolumePlanning, AutoLeavesSmallLightsToTheScissor) {
    // A big light in front of an 8 m quad and a small one near its corner, and a floor
    // under the big light that reaches past its sphere in depth, so that its volume can
    // save fragments (see AutoLeavesSurfacesWithinTheSpheresDepthToTheScissor).
    Scene scene = quad_scene();
    add_quad(scene, {0, 0, 0}, glm::dvec3(4.0));
    add_quad(scene, {0, -1, 1}, glm::dvec3(3.0)).rotation_deg = {-90.0, 0.0, 0.0};
    add_light(scene, {0, 0, 1}, 2.0);
    add_light(scene, {1.5, 1.0, 0.1}, 0.2);
    RenderSettings settings;
    FrameView view{camera_at(scene.camera, 0.0), 256, 192, 0.0};
    auto plan_with = [&](RenderSettings::LightVolumes mode) {
        settings.light_volumes = mode;
        return plan_frame(scene, build_cull_data(scene), settings, view, {});
    };
    using LV = RenderSettings::LightVolumes;
    const FramePlan automatic = plan_with(LV::Auto);
    ASSERT_EQ(automatic.lights.size(), 2u);
    EXPECT_GE(automatic.lights[0].scissor.area(), light_volume_min_area);
    EXPECT_TRUE(automatic.lights[0].light_volume);
    EXPECT_LT(automatic.lights[1].scissor.area(), light_volume_min_area);
    EXPECT_FALSE(automatic.lights[1].light_volume);
    EXPECT_DOUBLE_EQ(automatic.lights[0].light_volume_radius, scene.lights[0].radius);
    for (const LightPass& pass : plan_with(LV::On).lights)
        EXPECT_TRUE(pass.light_volume);
    for (const LightPass& pass : plan_with(LV::Off).lights)
        EXPECT_FALSE(pass.light_volume);
    // Without the economy, or without attenuation (no reach), none.
    settings.economy = false;
    for (const LightPass& pass : plan_with(LV::On).lights)
        EXPECT_FALSE(pass.light_volume);
    settings.economy = true;
    RenderToggles no_attenuation;
    no_attenuation.attenuation = false;
    settings.light_volumes = LV::On;
    for (const LightPass& pass :
         plan_frame(scene, build_cull_data(scene), settings, view, no_attenuation).lights)
        EXPECT_FALSE(pass.light_volume);
}

// A light volume only saves the fragments of drawn surfaces outside the sphere. Where
// every drawn cluster lies within the sphere's depth from the eye (a quad seen face-on
// under its lamps, configs/quad_64_lights.json), that is only the scissor's corners
// around the sphere's disc, which on llvmpipe cost less than the volume's pass (the
// 64 lamps' frame: 2.8 times faster without): auto leaves it to the scissor, and
// uses the volume once the same quad is turned to reach in front of or behind it.
TEST(LightVolumePlanning, AutoLeavesSurfacesWithinTheSpheresDepthToTheScissor) {
    Scene scene = quad_scene();
    add_quad(scene, {0, 0, 0}, glm::dvec3(2.0)); // 4 m
    add_light(scene, {0, 0, 0.5}, 1.5);
    RenderSettings settings;
    FrameView view{camera_at(scene.camera, 0.0), 256, 192, 0.0};
    auto volume_at = [&](double tilt_deg) {
        scene.objects[0].rotation_deg = {tilt_deg, 0.0, 0.0};
        const FramePlan plan = plan_frame(scene, build_cull_data(scene), settings, view, {});
        EXPECT_GE(plan.lights.at(0).scissor.area(), light_volume_min_area);
        return plan.lights.at(0).light_volume;
    };
    EXPECT_FALSE(volume_at(0.0));   // face-on: depth 0 against the sphere's +-1.5
    EXPECT_FALSE(volume_at(-20.0)); // reaches +-0.68 m in depth (2 m * sin 20)
    EXPECT_TRUE(volume_at(-60.0));  // +-1.73 m: past the sphere in front and behind
    settings.light_volumes = RenderSettings::LightVolumes::On;
    EXPECT_TRUE(volume_at(0.0)); // "on" forces it
}

// Reversed depth only where 24 bits cannot separate the camera's depths (far / near
// beyond reversed_depth_min_ratio), or as the settings force; every plan draws with
// the camera's frustum at infinity and clears depth to the far plane's.
TEST(DepthPlanning, ReversedDepthWhereTheRatioNeedsIt) {
    Scene scene = quad_scene();
    add_quad(scene, {0, 0, 0});
    using RD = RenderSettings::ReversedDepth;
    struct Row {
        double near, far;
        RD setting;
        DepthRange expected;
    };
    const Row rows[] = {
        {0.05, 100.0, RD::Auto, DepthRange::Standard},
        {0.01, 0.01 * reversed_depth_min_ratio, RD::Auto, DepthRange::Standard},
        {0.01, 0.01 * reversed_depth_min_ratio * 1.01, RD::Auto, DepthRange::Reversed},
        {1e-6, 1e9, RD::Auto, DepthRange::Reversed},
        {1e-6, 1e9, RD::Off, DepthRange::Standard},
        {0.05, 100.0, RD::On, DepthRange::Reversed},
    };
    for (const Row& row : rows) {
        scene.camera.near = row.near;
        scene.camera.far = row.far;
        RenderSettings settings;
        settings.reversed_depth = row.setting;
        const FramePlan p = plan(scene, settings);
        SCOPED_TRACE(testing::Message() << row.near << " to " << row.far);
        EXPECT_EQ(p.depth.range, row.expected);
        const CameraState camera = camera_at(scene.camera, 0.0);
        EXPECT_EQ(p.depth.clear, far_plane_depth(camera, row.expected));
        EXPECT_EQ(p.depth.projection,
                  drawing_projection(camera, double(kWidth) / kHeight, row.expected));
        // The frustum the front end culls with is the camera's, far plane and all.
        EXPECT_EQ(p.projection, projection_matrix(camera, double(kWidth) / kHeight));
    }
}

// Issue 19: the light and eye vectors are measured in radii while the radius is
// shorter than the scene's farthest reach from where they start, else in that reach,
// so a radius of 1e16 in a 2 m scene keeps them near unit length.
TEST(Plan, VectorScaleIsTheRadiusUpToTheScenesReach) {
    Scene scene = quad_scene();
    add_quad(scene, {0.0, 0.0, 0.0}); // [-1, 1]^2 at z = 0
    add_light(scene, {0.0, 0.0, 1.0}, 1.5);
    add_light(scene, {0.0, 0.0, 1.0}, 1e16);
    const FramePlan p = plan(scene);
    ASSERT_EQ(p.lights.size(), 2u);
    const double light_reach = std::sqrt(3.0); // to a corner (1, 1, 0)
    const double eye_reach = std::sqrt(27.0);  // from (0, 0, 5)
    EXPECT_FLOAT_EQ(p.lights[0].vector_scale.x, float(0.5 / 1.5));
    EXPECT_FLOAT_EQ(p.lights[0].vector_scale.y, float(0.5 / 1.5));
    EXPECT_FLOAT_EQ(p.lights[1].vector_scale.x, float(0.5 / light_reach));
    EXPECT_FLOAT_EQ(p.lights[1].vector_scale.y, float(0.5 / eye_reach));
}

// The front end's whole plan (engine/frontend/front_end.h), without a GL context:
// the decisions the back end only reads, made once here. Stencil modes per light,
// exposed colors, the variant each draw names and that the load-time list has it,
// the draws the plan marks magnified.
#include "frontend/front_end.h"
#include "io/io.h"
#include "scene/color.h"
#include "scene/state.h"
#include "shaders/programs.h"
#include "support/scene_edits.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace lanterne;

namespace {

constexpr int kWidth = 320, kHeight = 200;

Scene load_config(const std::string& name) {
    Diagnostics diag;
    Scene scene = load_scene(std::string(LANTERNE_SOURCE_DIR) + "/configs/" + name, diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    return scene;
}

Scene load_test_scene(const std::string& name) {
    Diagnostics diag;
    Scene scene = load_scene(std::string(LANTERNE_TEST_DATA) + "/gl/" + name, diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    return scene;
}

FrameView view_of(const Scene& scene, double time = 0.0) {
    FrameView view;
    view.camera = camera_at(scene.camera, time);
    view.width = kWidth;
    view.height = kHeight;
    view.time = time;
    return view;
}

// Every variant id the plan names, and whether the back end would draw with it.
std::vector<ProgramId> named_variants(const FramePlan& plan) {
    std::vector<ProgramId> ids;
    for (const AmbientDraw& d : plan.ambient)
        ids.insert(ids.end(), {d.vertex_program, d.fragment_program});
    for (const LightPass& pass : plan.lights) {
        ids.push_back(pass.vertex_program);
        if (plan.count_fragments && !pass.dark)
            ids.push_back(pass.useful_fragment_program);
        if (!pass.shadow_volumes.empty())
            ids.push_back(pass.shadow_vertex_program);
        for (const Interaction& interaction : pass.interactions)
            ids.insert(ids.end(), {interaction.vertex_program, interaction.fragment_program});
    }
    if (plan.resolve == Resolve::Program)
        ids.insert(ids.end(), {plan.resolve_vertex, plan.resolve_fragment});
    if (plan.debug.shown)
        ids.insert(ids.end(), {plan.debug.vertex_program, plan.debug.fragment_program});
    return ids;
}

} // namespace

// Over every combination of the toggles, the surface views, fragment counting and
// both target formats, each id a plan names is in the load-time list, and it is the
// program the draw's features ask for.
TEST(FrontEnd, TheLoadTimeListHasEveryVariantAnyPlanNames) {
    for (const char* name : {"tutorial.json", "spot.json", "doorway.json", "custom_program.json"}) {
        SCOPED_TRACE(name);
        const Scene scene = load_config(name);
        const FrontEnd front(scene, settings_of(scene));
        const std::vector<ProgramVariant>& variants = front.programs().variants();
        for (RenderToggles toggles : variant_toggles())
            for (SurfaceView surface : {SurfaceView::Lit, SurfaceView::Normals}) {
                toggles.surface_view = surface;
                toggles.light_markers = surface != SurfaceView::Lit;
                FrameView view = view_of(scene);
                view.count_fragments = surface == SurfaceView::Lit;
                view.target.floats = toggles.specular;
                const FramePlan plan = front.plan(view, toggles);
                for (ProgramId id : named_variants(plan)) {
                    ASSERT_GE(id, 0);
                    ASSERT_LT(std::size_t(id), variants.size());
                }
                for (const LightPass& pass : plan.lights)
                    for (const Interaction& interaction : pass.interactions) {
                        const auto* f = std::get_if<LightFeatures>(&interaction.program);
                        if (f) {
                            EXPECT_EQ(variants[std::size_t(interaction.fragment_program)].source,
                                      light_fragment_program(*f));
                            // Its vertex program hands over what it reads: world-space
                            // vectors and the normal where it lights without a frame.
                            EXPECT_EQ(variants[std::size_t(interaction.vertex_program)].source,
                                      light_vertex_program(f->quality, f->light, f->vertex_colors,
                                                           f->tangent_space()));
                        }
                    }
            }
    }
}

// The variants listed are those the renderer has always reported: every part on.
TEST(FrontEnd, OnlyTheVariantsWithEveryPartOnAreReported) {
    const Scene scene = load_config("spot.json");
    const FrontEnd front(scene, settings_of(scene));
    int reported = 0;
    for (const ProgramVariant& v : front.programs().variants())
        if (v.reported) {
            ++reported;
            EXPECT_NE(v.name, "useful-fragment count");
            EXPECT_NE(v.name, "resolve fragment");
        }
    EXPECT_GT(reported, 0);
    EXPECT_LT(std::size_t(reported), front.programs().variants().size());
}

// Without shadows or a light volume a pass guards by its own mark; with shadows its
// volumes mark, and the guard marks start over after them.
TEST(FrontEnd, StencilModePerLight) {
    Scene scene = load_test_scene("shadow.json");
    Light plain = scene.lights[0];
    plain.name = "plain";
    plain.shadows = false;
    test::replace_lights(scene, {plain, scene.lights[0], plain});
    RenderSettings settings = settings_of(scene);
    settings.light_volumes = RenderSettings::LightVolumes::Off;
    FramePlan plan = FrontEnd(scene, settings).plan(view_of(scene));
    ASSERT_EQ(plan.lights.size(), 3u);
    EXPECT_EQ(plan.lights[0].stencil, StencilMode::Guard);
    EXPECT_EQ(plan.lights[0].guard_mark, 1);
    EXPECT_FALSE(plan.lights[0].clear_guard);
    EXPECT_EQ(plan.lights[1].stencil, StencilMode::Shadows);
    EXPECT_FALSE(plan.lights[1].shadow_volumes.empty());
    EXPECT_EQ(plan.lights[2].stencil, StencilMode::Guard);
    EXPECT_EQ(plan.lights[2].guard_mark, 1);
    EXPECT_TRUE(plan.lights[2].clear_guard);

    settings.light_volumes = RenderSettings::LightVolumes::On;
    plan = FrontEnd(scene, settings).plan(view_of(scene));
    EXPECT_EQ(plan.lights[0].stencil, StencilMode::LightVolume);
    EXPECT_EQ(plan.lights[1].stencil, StencilMode::ShadowsInLightVolume);
    scene.lights[1].shadows = false;
    settings.economy = false; // no light volume, no shadows: every pass guards
    plan = FrontEnd(scene, settings).plan(view_of(scene));
    for (int l = 0; l < 3; ++l) {
        EXPECT_EQ(plan.lights[std::size_t(l)].stencil, StencilMode::Guard);
        EXPECT_EQ(plan.lights[std::size_t(l)].guard_mark, l + 1);
    }
}

// Color times intensity times 2^exposure_ev, the ambient and emissive colors too.
TEST(FrontEnd, ColorsAreExposed) {
    Scene scene = load_test_scene("shadow.json");
    scene.color.exposure_ev = 2.0;
    scene.lights[0].color = {0.5, 0.25, 1.0};
    scene.lights[0].intensity = 3.0;
    const FramePlan plan = FrontEnd(scene, settings_of(scene)).plan(view_of(scene));
    EXPECT_FLOAT_EQ(plan.exposure, 4.0f);
    EXPECT_FLOAT_EQ(plan.lights[0].exposed_color.r, 6.0f);
    EXPECT_FLOAT_EQ(plan.lights[0].exposed_color.g, 3.0f);
    EXPECT_FLOAT_EQ(plan.lights[0].exposed_color.b, 12.0f);
    EXPECT_FLOAT_EQ(plan.exposed_ambient.r, 0.4f);
}

// The precise tier and a tone curve accumulate in float; an sRGB output encodes in
// the target when it can, and otherwise in the resolve program.
TEST(FrontEnd, AccumulationAndResolvePerFrame) {
    Scene scene = load_test_scene("shadow.json");
    FrameView view = view_of(scene);
    auto plan_for = [&](const Scene& s, Quality quality) {
        RenderSettings settings = settings_of(s);
        settings.quality = quality;
        return FrontEnd(s, settings).plan(view);
    };
    EXPECT_EQ(plan_for(scene, Quality::Tutorial).accumulation, Accumulation::Direct);
    FramePlan precise = plan_for(scene, Quality::Precise);
    EXPECT_EQ(precise.accumulation, Accumulation::Float);
    EXPECT_EQ(precise.resolve, Resolve::Blit);
    scene.color.output = ColorEncoding::Srgb;
    EXPECT_EQ(plan_for(scene, Quality::Tutorial).resolve, Resolve::Program);
    view.target.srgb = true;
    EXPECT_EQ(plan_for(scene, Quality::Tutorial).accumulation, Accumulation::DirectSrgb);
}

// The plan itself says which draws sample mipmaps: the floor seen from 10 m up at
// 320x200 spans fewer texels per pixel than one, so it is drawn bilinearly.
TEST(FrontEnd, MagnifiedDrawsAreMarkedInThePlan) {
    const Scene scene = load_config("tutorial.json");
    RenderSettings settings = settings_of(scene);
    settings.quality = Quality::Tutorial; // a tier with mipmaps
    FrameView view = view_of(scene);
    view.width = 3200;
    view.height = 2000;
    const FramePlan plan = FrontEnd(scene, settings).plan(view);
    auto some_magnified = [](const FramePlan& p) {
        return std::any_of(p.ambient.begin(), p.ambient.end(),
                           [](const AmbientDraw& d) { return !d.minified; });
    };
    EXPECT_TRUE(some_magnified(plan));
    // The fast tier has no mipmaps unless they are chosen (--mipmaps auto).
    settings.quality = Quality::Fast;
    EXPECT_FALSE(samples_mipmaps(settings));
    EXPECT_FALSE(some_magnified(FrontEnd(scene, settings).plan(view)));
    settings.mipmaps_chosen = true;
    EXPECT_TRUE(samples_mipmaps(settings));
    EXPECT_TRUE(some_magnified(FrontEnd(scene, settings).plan(view)));
    settings.quality = Quality::Tutorial;
    settings.mipmaps_where_minified = false;
    const FramePlan trilinear = FrontEnd(scene, settings).plan(view);
    for (const AmbientDraw& d : trilinear.ambient)
        EXPECT_TRUE(d.minified);
}

// The distance from the eye to the plane of a volume triangle (`v`, in the caster's
// space; w = 0: to infinity away from the point light at `light`), over the size of
// the triangle's points from the eye; infinite for a far cap or a degenerate one.
double edge_on_measure(const glm::vec4* v, const glm::dvec3& eye, const glm::dvec3& light) {
    std::vector<glm::dvec3> points, directions;
    for (int k = 0; k < 3; ++k)
        (v[k].w != 0.0f ? points : directions)
            .push_back(v[k].w != 0.0f ? glm::dvec3(v[k]) - eye : glm::dvec3(v[k]) - light);
    if (points.empty())
        return HUGE_VAL;
    glm::dvec3 n = points.size() == 3   ? glm::cross(points[1] - points[0], points[2] - points[0])
                   : points.size() == 2 ? glm::cross(points[1] - points[0], directions[0])
                                        : glm::cross(directions[0], directions[1]);
    if (glm::length(n) == 0.0)
        return HUGE_VAL;
    double size = 0.0;
    for (const glm::dvec3& p : points)
        size = std::max(size, glm::length(p));
    return std::abs(glm::dot(glm::normalize(n), points[0])) / size;
}

// With the camera on a caster's corner, the volume's triangles whose plane holds the
// eye (the faces and sides through the corner) are edge-on: the plan leaves them out,
// also where the camera is on the corner only to rounding (the box turned 30 degrees,
// the camera 1e-12 off, as a position written with 12 digits puts it). 1 mm off the
// corner none is, and none is left out.
TEST(FrontEnd, VolumeTrianglesEdgeOnToTheEyeAreLeftOut) {
    Diagnostics diag;
    Scene scene =
        load_scene(std::string(LANTERNE_TEST_DATA) + "/stability/caster_vertex.json", diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    scene.objects[1].rotation_deg.y = 30.0;
    const glm::dmat4 model = object_transform(scene.objects[1]);
    const glm::dvec3 corner(model * glm::dvec4(0.5, 0.5, 0.5, 1.0));
    auto volume_at = [&](const glm::dvec3& eye, std::size_t* triangles) {
        Scene s = scene;
        s.camera.position = eye;
        // The planes this case was written for: the near plane crosses the volume. (Fitted
        // to the bounds, near would be far / 10000 with the eye inside them.)
        s.camera.near = camera_default_near;
        s.camera.far = camera_default_far;
        const FramePlan plan = FrontEnd(s, settings_of(s)).plan(view_of(s));
        EXPECT_EQ(plan.lights.at(0).shadow_volumes.size(), 1u);
        const ShadowVolumeDraw& v = plan.lights[0].shadow_volumes.at(0);
        EXPECT_TRUE(v.depth_fail);
        const glm::dvec3 object_eye(glm::inverse(model) * glm::dvec4(eye, 1.0));
        double closest = HUGE_VAL;
        for (std::uint32_t t = v.first; t < v.first + v.count; t += 3)
            closest = std::min(closest, edge_on_measure(&plan.shadow_vertices[t], object_eye,
                                                        glm::dvec3(v.object_light)));
        *triangles = v.count / 3;
        return closest;
    };
    std::size_t on = 0, off = 0;
    EXPECT_GT(volume_at(corner + glm::dvec3(model * glm::dvec4(1e-12, 1e-12, 1e-12, 0.0)), &on),
              1e-9);
    EXPECT_GT(volume_at(corner + glm::dvec3(model * glm::dvec4(1e-3, 1e-3, 1e-3, 0.0)), &off),
              1e-5);
    EXPECT_LT(on, off);
}

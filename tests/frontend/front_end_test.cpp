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

#include <string>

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
    FrameView view = view_of(scene);
    view.width = 3200;
    view.height = 2000;
    const FramePlan plan = FrontEnd(scene, settings).plan(view);
    const bool some_magnified = std::any_of(plan.ambient.begin(), plan.ambient.end(),
                                            [](const AmbientDraw& d) { return !d.minified; });
    EXPECT_TRUE(some_magnified);
    settings.mipmaps_where_minified = false;
    const FramePlan trilinear = FrontEnd(scene, settings).plan(view);
    for (const AmbientDraw& d : trilinear.ambient)
        EXPECT_TRUE(d.minified);
}

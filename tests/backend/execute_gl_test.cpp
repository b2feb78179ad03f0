// The back end fed plans by hand (engine/backend/back_end.h): what it draws follows
// the plan's fields and nothing else, a plan naming a variant the load-time list
// lacks is refused, and after a frame the GL state is what the state cache believes.
// shadow.json: a camera 10 m above a grey floor, a slab 1 m above it and a lamp at
// 2 m whose shadow ring runs from 1.117 to 2.105 m off the center (shadow_gl_test.cpp).
#include "support/gl_support.h"
#include "support/plate_stack.h"

#include "backend/back_end.h"
#include "frontend/front_end.h"
#include "gl/state.h"

#include <memory>
#include <stdexcept>

namespace lanterne::test {
namespace {

constexpr int W = 200, H = 200;

// A scene with its front end and back end, made as the renderer makes them.
struct Loaded {
    std::unique_ptr<Scene> scene;
    std::unique_ptr<FrontEnd> front;
    std::unique_ptr<BackEnd> back;
};

Loaded load_both(Scene scene, RenderSettings settings) {
    Loaded l;
    l.scene = std::make_unique<Scene>(std::move(scene));
    l.front = std::make_unique<FrontEnd>(*l.scene, supported_settings(settings));
    Diagnostics diag;
    l.back = BackEnd::create(*l.scene, l.front->settings(), l.front->programs(),
                             l.front->materials(), diag);
    EXPECT_TRUE(l.back) << diag.to_string();
    return l;
}

Loaded load_both(const Scene& scene) {
    return load_both(scene, settings_of(scene));
}

FrameView view_of(const Scene& scene) {
    FrameView view;
    view.camera = camera_at(scene.camera, 0.0);
    view.width = W;
    view.height = H;
    return view;
}

// Executes `plan` into a fresh 8-bit target; the picture, top row first.
Picture execute(BackEnd& back, const FramePlan& plan) {
    gl::RenderTarget target;
    std::string error;
    EXPECT_TRUE(target.create(W, H, GL_RGBA8, &error)) << error;
    target.bind();
    back.execute(plan, Target::bound());
    EXPECT_EQ(gl::take_error(), GLenum(GL_NO_ERROR));
    Picture picture{W, H, target.read_rgba8()};
    gl::RenderTarget::bind_default();
    return picture;
}

// The red level at GL pixel (x, y), y up as the scissor counts it.
int red_at(const Picture& p, int x, int y) {
    return p.at(x, H - 1 - y, 0);
}

Scene unshadowed_floor() {
    Scene scene = load(data_path("gl/shadow.json"));
    scene.lights[0].shadows = false;
    return scene;
}

} // namespace

// A light pass given a scissor lights inside it and leaves every pixel outside as
// the ambient pass laid it.
TEST(Execute, AnInteractionLightsOnlyInsideItsScissor) {
    Loaded l = load_both(unshadowed_floor());
    const FramePlan planned = l.front->plan(view_of(*l.scene));
    FramePlan scissored = planned;
    const Scissor box{120, 30, 40, 50};
    scissored.lights.at(0).scissor = box;
    FramePlan unlit = planned;
    unlit.lights.at(0).skip = SkipReason::OffScreen;
    const Picture lit = execute(*l.back, scissored);
    const Picture ambient = execute(*l.back, unlit);
    int brighter = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const bool inside =
                x >= box.x && x < box.x + box.width && y >= box.y && y < box.y + box.height;
            if (!inside)
                ASSERT_EQ(red_at(lit, x, y), red_at(ambient, x, y)) << x << ", " << y;
            else
                brighter += red_at(lit, x, y) > red_at(ambient, x, y);
        }
    EXPECT_EQ(brighter, box.width * box.height);
}

// Depth-fail volumes, with their caps (the economy off makes every volume one),
// count right with the camera inside the shadow, where depth-pass would not: from
// 0.5 m above the floor, under the slab, the floor it sees is all in the slab's
// shadow and stays at the ambient level; the same pass without volumes lights it.
TEST(Execute, DepthFailVolumesLeaveTheShadowDark) {
    Scene scene = load(data_path("gl/shadow.json"));
    scene.camera.position = {0.0, 0.5, 0.0};
    RenderSettings settings = settings_of(scene);
    settings.economy = false;
    Loaded l = load_both(scene, settings);
    const FramePlan plan = l.front->plan(view_of(*l.scene));
    const LightPass& pass = plan.lights.at(0);
    ASSERT_EQ(pass.stencil, StencilMode::Shadows);
    ASSERT_FALSE(pass.shadow_volumes.empty());
    for (const ShadowVolumeDraw& v : pass.shadow_volumes)
        ASSERT_TRUE(v.depth_fail);
    FramePlan without = plan;
    without.lights[0].shadow_volumes.clear();
    const Picture shadowed = execute(*l.back, plan);
    const Picture lit = execute(*l.back, without);
    const int ambient_floor = 13; // 255 * 0.1 * 0.5
    for (int x : {20, 100, 180})
        for (int y : {20, 100, 180}) {
            EXPECT_NEAR(red_at(shadowed, x, y), ambient_floor, 2) << x << ", " << y;
            EXPECT_GT(red_at(lit, x, y), ambient_floor + 40) << x << ", " << y;
        }
}

// A frame never compiles: a variant the load-time list lacks is refused.
TEST(Execute, APlanNamingAVariantNotInTheListIsRefused) {
    Loaded l = load_both(unshadowed_floor());
    FramePlan plan = l.front->plan(view_of(*l.scene));
    ASSERT_FALSE(plan.lights.at(0).interactions.empty());
    plan.lights[0].interactions[0].fragment_program =
        ProgramId(l.front->programs().variants().size());
    EXPECT_THROW(execute(*l.back, plan), std::logic_error);
    plan.lights[0].interactions[0].fragment_program = no_program;
    EXPECT_THROW(execute(*l.back, plan), std::logic_error);
}

// The folds of a deep shadow are the plan's (issue 19): the slab's one volume drawn
// 128 times wraps the 7-bit count to 0 and lights its shadow; in batches of 63 in the
// low 6 bits, folded after volumes 63 and 126, it stays dark.
TEST(Execute, FoldsBetweenBatchesAreThePlans) {
    Scene scene = load(data_path("gl/shadow.json"));
    scene.camera.position = {0.0, 0.5, 0.0}; // under the slab: the floor is all shadow
    RenderSettings settings = settings_of(scene);
    settings.economy = false;
    Loaded l = load_both(scene, settings);
    const FramePlan plan = l.front->plan(view_of(*l.scene));
    ASSERT_EQ(plan.lights.at(0).shadow_volumes.size(), 1u);
    FramePlan wrapped = plan;
    LightPass& pass = wrapped.lights[0];
    pass.shadow_volumes.assign(128, pass.shadow_volumes[0]);
    FramePlan folded = wrapped;
    folded.lights[0].shadow_folds = {63, 126};
    folded.lights[0].shadow_count_bits = stencil_bits::batch_count;
    const Picture lit = execute(*l.back, wrapped), dark = execute(*l.back, folded);
    const Picture once = execute(*l.back, plan);
    for (int x : {20, 100, 180})
        for (int y : {20, 100, 180}) {
            EXPECT_EQ(red_at(dark, x, y), red_at(once, x, y)) << x << ", " << y;
            EXPECT_GT(red_at(lit, x, y), red_at(once, x, y) + 40) << x << ", " << y;
        }
    // A fold at the start, past the last volume or out of order is refused.
    for (const std::vector<std::uint32_t>& bad :
         {std::vector<std::uint32_t>{0}, {128}, {63, 63}, {100, 63}}) {
        FramePlan broken = folded;
        broken.lights[0].shadow_folds = bad;
        EXPECT_THROW(execute(*l.back, broken), std::logic_error);
    }
}

// No stage changes the GL state behind the cache: after each kind of frame the GL
// holds what the cache believes.
TEST(Execute, TheStateCacheKnowsTheGlStateAfterEveryKindOfFrame) {
    const Scene shadowed = load(data_path("gl/shadow.json"));
    Scene srgb = shadowed;
    srgb.color.output = ColorEncoding::Srgb;
    RenderSettings precise = settings_of(shadowed);
    precise.quality = Quality::Precise;
    RenderSettings reversed = settings_of(shadowed), reversed_precise = precise;
    reversed.reversed_depth = reversed_precise.reversed_depth = RenderSettings::ReversedDepth::On;
    RenderToggles debug;
    debug.light_markers = debug.light_scissors = true;
    RenderToggles normals;
    normals.surface_view = SurfaceView::Normals;
    const Scene deep = plate_stack(130, Plates::OneMesh);
    struct Case {
        const char* name;
        const Scene& scene;
        RenderSettings settings;
        RenderToggles toggles;
        bool count;
    };
    const Case cases[] = {
        {"shadows, counting", shadowed, settings_of(shadowed), {}, true},
        {"markers and scissors", shadowed, settings_of(shadowed), debug, false},
        {"surface view", shadowed, settings_of(shadowed), normals, false},
        {"precise, blit", shadowed, precise, {}, true},
        {"sRGB through the resolve program", srgb, settings_of(srgb), debug, false},
        {"deep shadows, folded, counting", deep, settings_of(deep), {}, true},
        {"reversed depth, counting, markers", shadowed, reversed, debug, true},
        {"reversed depth, precise", shadowed, reversed_precise, {}, false},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        Loaded l = load_both(c.scene, c.settings);
        FrameView view = view_of(*l.scene);
        view.count_fragments = c.count;
        execute(*l.back, l.front->plan(view, c.toggles));
        EXPECT_TRUE(gl::read_draw_state() == l.back->state().current());
        if (c.toggles.surface_view == SurfaceView::Lit) {
            EXPECT_TRUE(gl::read_scissor() == l.back->state().current_scissor());
        }
    }
}

} // namespace lanterne::test

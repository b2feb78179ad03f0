// The lighting pipeline on scenes with known answers: each part of the equation
// changes the image where it should and nowhere else, attenuation is exactly
// zero beyond the radius (in world units, on scaled objects too), custom
// programs with the tutorial's binding agree with the engine's, and stiff
// inputs never produce NaN.
#include "support/gl_support.h"
#include "support/scene_edits.h"

#include "backend/backend.h"
#include "gl/gl.h"
#include "renderer/renderer.h"
#include "scene/state.h"
#include "shaders/programs.h"

#include <cmath>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;

std::size_t count(const std::vector<bool>& mask) {
    return std::size_t(std::count(mask.begin(), mask.end(), true));
}

// Every channel of `low` is at most `high`'s, but for one level of rounding.
void expect_nowhere_brighter(const Picture& low, const Picture& high) {
    int worst = 0;
    for (std::size_t i = 0; i < low.rgba.size(); ++i)
        if (i % 4 != 3)
            worst = std::max(worst, int(low.rgba[i]) - int(high.rgba[i]));
    EXPECT_LE(worst, 1);
}

TEST(Toggles, SpecularChangesOnlyGlossySurfaces) {
    Scene scene = load(source_path("configs/gold.json"));
    Picture on = render(scene, 1.0, W, H);
    RenderToggles no_specular;
    no_specular.specular = false;
    Picture off = render(scene, 1.0, W, H, no_specular);
    std::vector<bool> gold = object_mask(scene, "gold_sphere", W, H);
    std::vector<bool> matte = object_mask(scene, "matte_sphere", W, H);
    ASSERT_GT(count(gold), 500u);
    ASSERT_GT(count(matte), 500u);
    EXPECT_EQ(compare(on, off, 8, &matte).max, 0) << "the matte sphere has no gloss";
    EXPECT_GT(compare(on, off, 8, &gold).max, 40) << "the gold sphere's highlight";
    expect_nowhere_brighter(off, on);
}

// The specular light the gold sphere reflects, per channel, summed over its pixels.
glm::dvec3 highlight(const Scene& scene, const std::vector<bool>& mask) {
    Picture on = render(scene, 1.0, W, H);
    RenderToggles no_specular;
    no_specular.specular = false;
    Picture off = render(scene, 1.0, W, H, no_specular);
    glm::dvec3 sum(0.0);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            if (mask[std::size_t(y) * W + x])
                for (int c = 0; c < 3; ++c)
                    sum[c] += on.at(x, y, c) - off.at(x, y, c);
    return sum;
}

TEST(Toggles, GlossColorTintsTheHighlight) {
    Scene scene = load(source_path("configs/gold.json"));
    std::vector<bool> gold = object_mask(scene, "gold_sphere", W, H);
    // Gold gloss [1, 0.8, 0.2] under a white light: a yellow highlight.
    glm::dvec3 tinted = highlight(scene, gold);
    ASSERT_GT(tinted.r, 1000.0);
    EXPECT_LT(tinted.b / tinted.r, 0.35);
    EXPECT_NEAR(tinted.g / tinted.r, 0.8, 0.1);
    // The same sphere with a white gloss: a white highlight.
    for (Material& m : scene.materials)
        if (m.name == "gold")
            m.gloss.constant = glm::vec3(1.0f);
    glm::dvec3 white = highlight(scene, gold);
    EXPECT_GT(white.b / white.r, 0.9);
}

TEST(Toggles, ParallaxChangesOnlyHeightMappedSurfaces) {
    Scene scene = load(source_path("configs/tutorial.json"));
    Picture on = render(scene, 2.5, W, H);
    RenderToggles no_parallax;
    no_parallax.parallax = false;
    Picture off = render(scene, 2.5, W, H, no_parallax);
    std::vector<bool> gold = object_mask(scene, "gold_sphere", W, H);
    std::vector<bool> room = object_mask(scene, "room", W, H);
    EXPECT_EQ(compare(on, off, 8, &gold).max, 0) << "the gold sphere has no height map";
    Difference stone = compare(on, off, 8, &room);
    EXPECT_GT(stone.pixels_changed, count(room) / 4) << "parallax shifts the stone texture";
}

TEST(Toggles, NormalMapsChangeTheStone) {
    Scene scene = load(source_path("configs/tutorial.json"));
    RenderToggles flat;
    flat.normal_maps = false;
    std::vector<bool> room = object_mask(scene, "room", W, H);
    Difference d = compare(render(scene, 2.5, W, H), render(scene, 2.5, W, H, flat), 8, &room);
    EXPECT_GT(d.mean, 2.0);
}

TEST(Toggles, EmissiveAddsLightOnlyWhereTheMapGlows) {
    Scene scene = load(source_path("configs/emissive.json"));
    Picture on = render(scene, 1.0, W, H);
    RenderToggles no_emissive;
    no_emissive.emissive = false;
    Picture off = render(scene, 1.0, W, H, no_emissive);
    std::vector<bool> floor = object_mask(scene, "floor", W, H);
    std::vector<bool> wall = object_mask(scene, "wall", W, H);
    EXPECT_EQ(compare(on, off, 8, &floor).max, 0) << "the floor emits nothing";
    Difference glow = compare(on, off, 8, &wall);
    EXPECT_GT(glow.max, 100) << "the runes glow";
    EXPECT_LT(glow.pixels_changed, count(wall)) << "only where the emissive map is lit";
    expect_nowhere_brighter(off, on);
}

// floor.json looks straight down at a 10 m floor; the lamp hangs 0.5 m above
// its center with a 2 m radius. Where on the floor is a pixel center?
glm::dvec2 floor_point(const Scene& scene, int x, int y) {
    double t = std::tan(glm::radians(scene.camera.fov_y_deg) / 2.0) * scene.camera.position.y;
    double ndc_x = (x + 0.5) / W * 2.0 - 1.0;
    double ndc_y = 1.0 - (y + 0.5) / H * 2.0;
    return {ndc_x * t * double(W) / H, -ndc_y * t};
}

void expect_lit_only_within_radius(const Scene& scene) {
    const Light& lamp = scene.lights.at(0);
    Scene dark = scene;
    dark.lights.clear();
    Picture lit = render(scene, 0.0, W, H);
    Picture unlit = render(dark, 0.0, W, H);
    // Lookups within a texel's diagonal of the radius may blend a non-zero texel.
    const double texel = 2.0 * lamp.radius / 64.0;
    std::size_t outside = 0, inside = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            glm::dvec2 p = floor_point(scene, x, y);
            double d = glm::length(glm::dvec3(p.x, 0.0, p.y) - lamp.position);
            int gain = lit.at(x, y, 0) - unlit.at(x, y, 0);
            if (d > lamp.radius + std::sqrt(3.0) * texel) {
                ++outside;
                ASSERT_EQ(gain, 0)
                    << "lit at " << d << " m, beyond the " << lamp.radius << " m radius";
            } else if (d < 0.75 * lamp.radius) {
                ++inside;
                ASSERT_GT(gain, 0) << "dark at " << d << " m, within the radius";
            }
        }
    EXPECT_GT(outside, 10000u);
    EXPECT_GT(inside, 1000u);
}

TEST(Attenuation, ZeroBeyondTheRadius) {
    expect_lit_only_within_radius(load(data_path("gl/floor.json")));
}

TEST(Attenuation, RadiusIsInWorldUnitsOnScaledObjects) {
    Scene scaled = load(data_path("gl/scaled_floor.json"));
    ASSERT_EQ(scaled.objects.at(0).scale, glm::dvec3(10.0));
    expect_lit_only_within_radius(scaled);
    Difference d =
        compare(render(scaled, 0.0, W, H), render(load(data_path("gl/floor.json")), 0.0, W, H));
    EXPECT_LE(d.max, 2) << "a 1 m floor scaled by 10 lights like a 10 m floor";
}

TEST(Attenuation, TurningItOffLightsBeyondTheRadius) {
    Scene scene = load(data_path("gl/floor.json"));
    RenderToggles none;
    none.attenuation = false;
    Picture off = render(scene, 0.0, W, H, none);
    Picture on = render(scene, 0.0, W, H);
    // The pixel over the floor point (4, 0, 0): twice the radius out.
    EXPECT_GT(off.at(194, 96, 0), on.at(194, 96, 0) + 2);
}

TEST(CustomPrograms, TutorialBindingMatchesTheEngine) {
    Scene engine = load(source_path("configs/tutorial.json"));
    Scene custom = load(source_path("configs/custom_program.json"));
    Difference d = compare(render(engine, 2.5, W, H), render(custom, 2.5, W, H));
    // The programs compute the same equation; they differ only in where the
    // vectors are transformed (object vs world space) and float rounding.
    EXPECT_LT(d.mean, 0.5);
    EXPECT_LT(d.fraction_over, 0.002);
}

TEST(CustomPrograms, ALightBrighterThanOneIsNotClamped) {
    // vertex.color carries the light's color times its intensity; a compatibility
    // context clamps vertex colors to [0, 1] unless told not to, and the custom
    // program's lights stopped at 1 (configs/custom_program.json at t = 0, where the
    // blue light's 1.2: 33.2 dB against the reference, 56.6 once unclamped).
    Scene engine = load(source_path("configs/tutorial.json"));
    Scene custom = load(source_path("configs/custom_program.json"));
    for (Scene* scene : {&engine, &custom})
        for (Light& light : scene->lights)
            light.intensity *= 3.0;
    Difference d = compare(render(engine, 2.5, W, H), render(custom, 2.5, W, H));
    EXPECT_LT(d.mean, 0.5);
    EXPECT_LT(d.fraction_over, 0.002);
}

TEST(CustomPrograms, CompileErrorNamesFileLineAndText) {
    Scene scene = load(data_path("gl/broken_program.json"));
    Diagnostics diag;
    EXPECT_EQ(Renderer::create(scene, diag), nullptr);
    ASSERT_EQ(diag.size(), 1u) << diag.to_string();
    std::string message = diag.to_string();
    EXPECT_NE(message.find("broken.fp:5:"), std::string::npos) << message;
    EXPECT_NE(message.find("MOVE result.color, color;"), std::string::npos) << message;
    EXPECT_NE(message.find("^"), std::string::npos) << message;
}

// Renders into a float target so NaN or Inf would survive to be seen.
std::vector<float> render_float(const Scene& scene, double time) {
    Diagnostics diag;
    std::unique_ptr<Renderer> renderer = Renderer::create(scene, diag);
    EXPECT_TRUE(renderer) << diag.to_string();
    gl::RenderTarget target;
    std::string error;
    EXPECT_TRUE(target.create(W, H, GL_RGBA32F, &error)) << error;
    target.bind();
    renderer->render({camera_at(scene.camera, time), W, H, time});
    std::vector<float> pixels = target.read_rgba32f();
    gl::RenderTarget::bind_default();
    return pixels;
}

std::size_t non_finite(const std::vector<float>& pixels) {
    return std::size_t(
        std::count_if(pixels.begin(), pixels.end(), [](float v) { return !std::isfinite(v); }));
}

TEST(Stability, LightOnTheSurfaceAndOnAVertexGivesNoNaN) {
    Scene scene = load(data_path("gl/floor.json"));
    scene.lights[0].position = {0.0, 0.0, 0.0}; // in the floor's plane
    Light on_vertex = scene.lights[0];
    on_vertex.name = "on a vertex";
    on_vertex.position = {5.0, 0.0, 5.0};
    add_light(scene, on_vertex);
    std::vector<float> pixels = render_float(scene, 0.0);
    EXPECT_EQ(non_finite(pixels), 0u);
}

TEST(Stability, HugeSceneTimesRenderFinite) {
    Scene scene = load(source_path("configs/tutorial.json"));
    std::vector<float> pixels = render_float(scene, 1e9);
    EXPECT_EQ(non_finite(pixels), 0u);
    double sum = 0.0;
    for (float v : pixels)
        sum += v;
    EXPECT_GT(sum, 0.0);
}

TEST(Stats, WithoutEconomyEveryLightDrawsEverySubmesh) {
    Scene scene = load(source_path("configs/tutorial.json"));
    Diagnostics diag;
    RenderSettings naive;
    naive.economy = false;
    std::unique_ptr<Renderer> renderer = Renderer::create(scene, naive, diag);
    ASSERT_TRUE(renderer);
    gl::RenderTarget target;
    std::string error;
    ASSERT_TRUE(target.create(W, H, GL_RGBA8, &error));
    target.bind();
    FrameStats stats = renderer->render({camera_at(scene.camera, 0.0), W, H, 0.0});
    int submeshes = 0;
    std::uint64_t triangles = 0;
    for (const Object& o : scene.objects) {
        const Mesh& mesh = scene.meshes[std::size_t(o.mesh)];
        submeshes += int(mesh.submeshes.size());
        triangles += mesh.triangle_count();
    }
    int passes = 1 + int(scene.lights.size());
    EXPECT_EQ(stats.passes, passes);
    EXPECT_EQ(stats.draws, submeshes * passes);
    EXPECT_EQ(stats.triangles, triangles * std::uint64_t(passes));
    gl::RenderTarget::bind_default();
}

TEST(Markers, ShowEachLightInItsColor) {
    // floor.json looks straight down on the lamp at the floor's center.
    Scene scene = load(data_path("gl/floor.json"));
    scene.lights[0].color = {0.0, 1.0, 0.0};
    RenderToggles markers;
    markers.light_markers = true;
    Picture with = render(scene, 0.0, W, H, markers);
    Picture without = render(scene, 0.0, W, H);
    // The lamp projects to the center; its marker is pure green there.
    EXPECT_EQ(with.at(W / 2, H / 2, 0), 0);
    EXPECT_EQ(with.at(W / 2, H / 2, 1), 255);
    EXPECT_EQ(with.at(W / 2, H / 2, 2), 0);
    EXPECT_NE(without.at(W / 2, H / 2, 0), 0);
    // Markers (point, radius sphere, name) are drawn over the frame, not a change to
    // the lighting: every pixel that changed is the marker's color.
    std::size_t changed = 0, off_color = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            if (with.at(x, y, 0) != without.at(x, y, 0) ||
                with.at(x, y, 1) != without.at(x, y, 1) ||
                with.at(x, y, 2) != without.at(x, y, 2)) {
                ++changed;
                off_color +=
                    with.at(x, y, 0) != 0 || with.at(x, y, 1) != 255 || with.at(x, y, 2) != 0;
            }
    EXPECT_GT(changed, 0u);
    EXPECT_EQ(off_color, 0u);
}

TEST(Capabilities, EveryMissingExtensionIsListed) {
    EXPECT_TRUE(gl::missing_extensions().empty());
    // Extensions and the device limits the passes rely on (parameter slots,
    // texture units, coordinate sets): all met here.
    EXPECT_EQ(missing_gl_capabilities(), std::vector<std::string>{});
    std::vector<std::string> missing = gl::missing_extensions([](const std::string& name) {
        return name != "GL_ARB_vertex_program" && name != "GL_EXT_texture3D";
    });
    EXPECT_EQ(missing, (std::vector<std::string>{"GL_ARB_vertex_program", "GL_EXT_texture3D"}));
}

int native_instructions(const std::string& source) {
    gl::ProgramError error;
    gl::ArbProgram program =
        gl::compile_arb_program(GL_FRAGMENT_PROGRAM_ARB, source, "test", &error);
    EXPECT_TRUE(program) << error.to_string();
    return gl::native_instruction_count(GL_FRAGMENT_PROGRAM_ARB, program);
}

TEST(Variants, UnusedFeaturesCostNoInstructions) {
    LightFeatures full;
    full.normal = full.diffuse = full.height = full.gloss = Source::Texture;
    int all = native_instructions(light_fragment_program(full));
    LightFeatures no_height = full;
    no_height.height = Source::None;
    LightFeatures no_gloss = full;
    no_gloss.gloss = Source::None;
    LightFeatures constants = full;
    constants.diffuse = constants.gloss = Source::Constant;
    constants.normal = constants.height = Source::None;
    EXPECT_LT(native_instructions(light_fragment_program(no_height)), all);
    EXPECT_LT(native_instructions(light_fragment_program(no_gloss)), all);
    EXPECT_LT(native_instructions(light_fragment_program(constants)),
              native_instructions(light_fragment_program(no_height)));
}

} // namespace
} // namespace lanterne::test

// The color pipeline on the GPU: sRGB textures decode before filtering, the
// lights add in linear and the output is encoded once, exposure scales the
// linear result, the tone curves resolve the float sum, and every tier stays
// within its bound of the reference in sRGB mode. Scenes with known answers are
// built on tests/data/gl/floor.json (a camera 10 m above a 10 m floor, looking
// straight down, a lamp 0.5 m above its center with a 2 m radius).
#include "support/gl_support.h"
#include "support/scene_edits.h"

#include "backend/backend.h"
#include "gl/gl.h"
#include "reference/reference.h"
#include "renderer/renderer.h"
#include "scene/color.h"
#include "scene/state.h"

#include <cmath>

namespace lanterne::test {
namespace {

constexpr int W = 128, H = 96;
const Quality kTiers[] = {Quality::Fast, Quality::Tutorial, Quality::Precise};
// Every tier normalizes per fragment since issue 22, so the exact values are checked
// in all three (the fast tier's per-vertex vectors were far from them on floor.json's
// four vertices 7 m away).
const Quality kExactTiers[] = {Quality::Fast, Quality::Tutorial, Quality::Precise};

RenderSettings settings_for(Quality quality) {
    RenderSettings settings;
    settings.quality = quality;
    settings.mipmaps = false; // as the reference samples
    return settings;
}

FrameView view_of(const Scene& scene) {
    return FrameView{camera_at(scene.camera, 0.0), W, H, 0.0};
}

Picture render_tier(const Scene& scene, Quality quality) {
    return render_frame(scene, settings_for(quality), view_of(scene));
}

// floor.json with its floor's diffuse replaced by a 4x4 texture of one gray
// `level`, stored sRGB-encoded (`srgb`) or linear.
Scene gray_floor(std::uint8_t level, bool srgb) {
    Scene scene = load(data_path("gl/floor.json"));
    Image gray;
    gray.width = gray.height = 4;
    gray.rgba.assign(4 * 4 * 4, level);
    for (std::size_t i = 3; i < gray.rgba.size(); i += 4)
        gray.rgba[i] = 255;
    Texture wanted;
    wanted.path = "gray.png";
    wanted.srgb = srgb;
    Slot& diffuse = scene.materials.at(0).diffuse;
    build_onto(scene, [&](SceneBuilder& builder) {
        diffuse = Slot{};
        diffuse.kind = Slot::Kind::Texture;
        diffuse.texture = builder.add_texture(wanted);
    });
    scene.textures[std::size_t(diffuse.texture)].image = gray;
    return scene;
}

// The largest channel difference from `level` over the middle half of the
// frame, all of it floor (the floor's edges show at the top and bottom).
int worst_off(const Picture& picture, int level) {
    int worst = 0;
    for (int y = picture.height / 4; y < picture.height * 3 / 4; ++y)
        for (int x = picture.width / 4; x < picture.width * 3 / 4; ++x)
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(picture.at(x, y, c) - level));
    return worst;
}

const char* name_of(Quality quality) {
    return quality_name(quality);
}

// Ambient 1 and no light: the output is the texel itself. Decoded by the
// texture unit (0.2159 linear) and encoded by the framebuffer, 128 comes back as
// 128; uploaded as plain RGBA8 it would come out as 188, and without
// GL_FRAMEBUFFER_SRGB as 55.
TEST(ColorPipeline, AMidGraySrgbTexelLitAtFullIntensityComesBackUnchanged) {
    Scene scene = gray_floor(128, true);
    scene.ambient = glm::vec3(1.0f);
    scene.lights.clear();
    scene.color.textures = ColorEncoding::Srgb;
    scene.color.output = ColorEncoding::Srgb;
    for (Quality quality : kTiers) {
        Picture picture = render_tier(scene, quality);
        ASSERT_EQ(picture.rgba.size(), std::size_t(W) * H * 4);
        EXPECT_LE(worst_off(picture, 128), 1)
            << name_of(quality) << ": center " << picture.at(W / 2, H / 2, 0);
    }
}

// The same with an output that cannot encode (a plain RGBA8 target): the
// renderer sums in its float target and encodes in the resolve.
TEST(ColorPipeline, AnOutputThatCannotEncodeIsEncodedByTheResolve) {
    Scene scene = gray_floor(128, true);
    scene.ambient = glm::vec3(1.0f);
    scene.lights.clear();
    scene.color.output = ColorEncoding::Srgb;
    Diagnostics diag;
    std::unique_ptr<Renderer> renderer =
        Renderer::create(scene, settings_for(Quality::Tutorial), diag);
    ASSERT_TRUE(renderer) << diag.to_string();
    gl::RenderTarget target;
    std::string error;
    ASSERT_TRUE(target.create(W, H, GL_RGBA8, &error)) << error;
    target.bind();
    renderer->render(view_of(scene));
    Picture picture{W, H, target.read_rgba8()};
    gl::RenderTarget::bind_default();
    EXPECT_LE(worst_off(picture, 128), 1) << "center " << picture.at(W / 2, H / 2, 0);
}

// Linear texture and output: the default pipeline passes the level through.
TEST(ColorPipeline, TheDefaultPipelinePassesLinearTexelsThrough) {
    Scene scene = gray_floor(128, false);
    scene.ambient = glm::vec3(1.0f);
    scene.lights.clear();
    for (Quality quality : kTiers)
        EXPECT_LE(worst_off(render_tier(scene, quality), 128), 1) << name_of(quality);
}

// floor.json, white floor, no ambient; the lamp is split into `lights` lights
// of 1 / lights of its intensity each, at the same place.
Scene split_lamp(int lights) {
    Scene scene = load(data_path("gl/floor.json"));
    scene.materials.at(0).diffuse.constant = glm::vec3(1.0f);
    scene.ambient = glm::vec3(0.0f);
    scene.color.output = ColorEncoding::Srgb;
    const Light lamp = scene.lights.at(0);
    std::vector<Light> parts;
    for (int i = 0; i < lights; ++i) {
        Light part = lamp;
        part.name = "lamp " + std::to_string(i);
        part.intensity = lamp.intensity / lights;
        parts.push_back(part);
    }
    replace_lights(scene, parts);
    return scene;
}

// In sRGB output two lights of half intensity make what one of full intensity
// makes: they add in linear. Added as encoded values they would not: under the
// lamp a half is 182 encoded, and 182 + 182 is far from the full light's 248.
TEST(ColorPipeline, TwoHalfLightsAddInLinearNotInSrgb) {
    Scene one = split_lamp(1), two = split_lamp(2), half = split_lamp(2);
    half.lights.pop_back();
    for (Quality quality : kTiers) {
        Picture full = render_tier(one, quality);
        Picture halves = render_tier(two, quality);
        Picture half_only = render_tier(half, quality);
        Difference d = compare(full, halves, 1);
        EXPECT_LE(d.max, 2) << name_of(quality);
        EXPECT_LE(d.fraction_over, 0.01) << name_of(quality);
        if (quality == Quality::Fast)
            continue;
        // Under the lamp: the full light's linear 0.9375 (attenuation 1 - 0.25^2
        // at 0.5 m of a 2 m radius, straight down), encoded.
        const int under = full.at(W / 2, H / 2, 0);
        const int expected = int(std::lround(linear_to_srgb(0.9375) * 255.0));
        EXPECT_NEAR(under, expected, 2) << name_of(quality);
        const int one_half = half_only.at(W / 2, H / 2, 0);
        EXPECT_NEAR(one_half, std::lround(linear_to_srgb(0.9375 / 2) * 255.0), 2)
            << name_of(quality);
        EXPECT_GT(2 * one_half - under, 100) << name_of(quality) << ": the sum of encoded halves";
    }
}

// Exposure +1 doubles the linear result, on the ambient term and on a light.
TEST(ColorPipeline, ExposurePlusOneDoublesLinear) {
    Scene dim = load(data_path("gl/floor.json"));
    dim.materials.at(0).diffuse.constant = glm::vec3(1.0f);
    dim.ambient = glm::vec3(0.2f); // 51 of 255, exactly
    Scene no_light = dim;
    no_light.lights.clear();
    Scene exposed = no_light;
    exposed.color.exposure_ev = 1.0;
    dim.lights.at(0).intensity = 0.25;
    Scene doubled = dim; // ambient and light both twice as bright
    doubled.ambient = glm::vec3(0.4f);
    doubled.lights.at(0).intensity = 0.5;
    Scene dim_exposed = dim;
    dim_exposed.color.exposure_ev = 1.0;
    for (Quality quality : kTiers) {
        EXPECT_LE(worst_off(render_tier(no_light, quality), 51), 1) << name_of(quality);
        EXPECT_LE(worst_off(render_tier(exposed, quality), 102), 1) << name_of(quality);
        Difference d = compare(render_tier(doubled, quality), render_tier(dim_exposed, quality), 1);
        EXPECT_LE(d.max, 1) << name_of(quality);
    }
}

// Every color texture of `scene` stored sRGB-encoded, output sRGB: the example
// scenes' content is linear, so this is what an sRGB texture set would give.
Scene as_srgb(Scene scene) {
    scene.color.textures = ColorEncoding::Srgb;
    scene.color.output = ColorEncoding::Srgb;
    for (const Material& m : scene.materials)
        for (const Slot* slot : {&m.diffuse, &m.gloss, &m.emissive})
            if (slot->is_texture())
                scene.textures[std::size_t(slot->texture)].srgb = true;
    return scene;
}

struct Bound {
    std::string scene;
    double time;
    ToneCurve tone;
    double exposure_ev;
    double light_scale; // the scene's lights made brighter, for the tone curves
    // Lowest PSNR (dB) of each tier, measured in the sRGB output, about 3 dB under
    // the value measured on llvmpipe (Mesa 22.3.6) when the bound was set.
    double fast_psnr, tutorial_psnr, precise_psnr;
};

void PrintTo(const Bound& b, std::ostream* out) {
    *out << b.scene << " tone " << tone_curve_names()[std::size_t(b.tone)] << " ev "
         << b.exposure_ev;
}

// Measured fast / tutorial / precise in the comments; fast since issue 22 (per
// fragment): 52.11 / 60.37 / 58.45 / 48.73 / 61.61, its bounds about 3 dB under.
// The 8-bit tiers with a tone curve sum in the float target, so tutorial and
// precise then differ only by the attenuation texture.
const Bound bounds[] = {
    {"tutorial.json", 2.5, ToneCurve::Clamp, 0.0, 1.0, 49.0, 49.2, 50.0},  // 37.96 / 52.18 / 53.04
    {"gold.json", 1.0, ToneCurve::Clamp, 0.0, 1.0, 57.0, 57.4, 58.5},      // 42.51 / 60.40 / 61.54
    {"emissive.json", 1.0, ToneCurve::Clamp, -1.0, 1.0, 55.0, 55.4, 57.4}, // 47.11 / 58.41 / 60.37
    {"tutorial.json", 2.5, ToneCurve::Reinhard, 0.0, 3.0, 45.5, 45.7,
     45.7},                                                          // 37.72 / 48.70 / 48.72
    {"gold.json", 1.0, ToneCurve::Aces, 1.0, 2.0, 58.5, 56.6, 58.3}, // 41.99 / 59.62 / 61.26
};

class SrgbTiers : public ::testing::TestWithParam<Bound> {};

TEST_P(SrgbTiers, EveryTierIsWithinItsBoundOfTheReference) {
    const Bound& b = GetParam();
    Scene scene = as_srgb(load(source_path("configs/" + b.scene)));
    scene.color.tone = b.tone;
    scene.color.exposure_ev = b.exposure_ev;
    for (Light& light : scene.lights)
        light.intensity *= b.light_scale;
    FrameView view{camera_at(scene.camera, b.time), 256, 192, b.time};
    ReferenceImage reference = render_reference(scene, view.camera, b.time, 256, 192);
    const std::pair<Quality, double> tiers[] = {{Quality::Fast, b.fast_psnr},
                                                {Quality::Tutorial, b.tutorial_psnr},
                                                {Quality::Precise, b.precise_psnr}};
    for (const auto& [quality, bound] : tiers) {
        ErrorReport e = compare_with_reference(
            render_frame(scene, settings_for(quality), view).rgba, reference);
        std::printf("%-14s %-8s ev %+g %-8s %.2f dB (bound %.1f)\n", b.scene.c_str(),
                    tone_curve_names()[std::size_t(b.tone)].c_str(), b.exposure_ev,
                    quality_name(quality), e.psnr, bound);
        EXPECT_EQ(e.space, ColorEncoding::Srgb);
        EXPECT_TRUE(within_bounds(e, bound))
            << quality_name(quality) << ": " << e.psnr << " dB (bound " << bound << "), "
            << e.black_mismatch_pixels << " black mismatches " << e.invalid_reason;
    }
}

INSTANTIATE_TEST_SUITE_P(ExampleScenes, SrgbTiers, ::testing::ValuesIn(bounds),
                         [](const ::testing::TestParamInfo<Bound>& info) {
                             return info.param.scene.substr(0, info.param.scene.find('.')) + "_" +
                                    tone_curve_names()[std::size_t(info.param.tone)];
                         });

// A tone curve resolves the float sum: under a lamp of intensity 4 the linear
// sum is 3.75, which a clamp shows as white and Reinhard as 3.75 / 4.75, in
// every tier (the 8-bit tiers accumulate in the float target for it).
TEST(ColorPipeline, ReinhardResolvesTheWholeLinearSum) {
    Scene scene = split_lamp(1);
    scene.color.output = ColorEncoding::Linear;
    scene.color.tone = ToneCurve::Reinhard;
    scene.lights.at(0).intensity = 4.0;
    for (Quality quality : kExactTiers) {
        Picture picture = render_tier(scene, quality);
        EXPECT_NEAR(picture.at(W / 2, H / 2, 0), std::lround(3.75 / 4.75 * 255.0), 2)
            << name_of(quality);
    }
}

} // namespace
} // namespace lanterne::test

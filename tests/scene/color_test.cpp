// The color pipeline without a context: the sRGB transfer functions, exposure
// and tone curves, the scene's "color" key and a material's "encoding", and the
// reference's sRGB texel decoding.
#include "io/io.h"
#include "reference/sampling.h"
#include "scene/color.h"
#include "scene/scene.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

namespace lanterne::test {
namespace {

TEST(ColorMath, SrgbTransferFunctions) {
    // 128 of 255 encoded is 0.21586 linear; linear 0.5 encodes to 0.73536.
    EXPECT_NEAR(srgb_to_linear(128.0 / 255.0), 0.2158605, 1e-6);
    EXPECT_NEAR(linear_to_srgb(0.5), 0.7353570, 1e-6);
    EXPECT_EQ(srgb_to_linear(0.0), 0.0);
    EXPECT_NEAR(srgb_to_linear(1.0), 1.0, 1e-12);
    EXPECT_NEAR(linear_to_srgb(1.0), 1.0, 1e-12);
    // The linear toe: 12.92 x below 0.0031308, continuous at the joint.
    EXPECT_NEAR(linear_to_srgb(0.001), 0.01292, 1e-12);
    EXPECT_NEAR(linear_to_srgb(0.0031308 - 1e-9), linear_to_srgb(0.0031308 + 1e-9), 1e-6);
    // Every 8-bit level survives a round trip.
    for (int level = 0; level < 256; ++level)
        EXPECT_EQ(std::lround(linear_to_srgb(srgb_to_linear(level / 255.0)) * 255.0), level);
}

TEST(ColorMath, ExposureScalesByPowersOfTwo) {
    EXPECT_EQ(exposure_scale(0.0), 1.0);
    EXPECT_EQ(exposure_scale(1.0), 2.0);
    EXPECT_EQ(exposure_scale(-2.0), 0.25);
    ColorPipeline plus_one;
    plus_one.exposure_ev = 1.0;
    EXPECT_EQ(display_value(plus_one, 0.2), 0.4);
}

TEST(ColorMath, ToneCurves) {
    EXPECT_EQ(tone_map(ToneCurve::Clamp, 0.25), 0.25);
    EXPECT_EQ(tone_map(ToneCurve::Clamp, 3.0), 1.0);
    EXPECT_EQ(tone_map(ToneCurve::Clamp, -1.0), 0.0);
    EXPECT_EQ(tone_map(ToneCurve::Reinhard, 1.0), 0.5);
    EXPECT_EQ(tone_map(ToneCurve::Reinhard, 3.0), 0.75);
    EXPECT_EQ(tone_map(ToneCurve::Reinhard, 0.0), 0.0);
    // Narkowicz's fit: 0 at 0, (2.51 + 0.03) / (2.43 + 0.59 + 0.14) at 1, white
    // (clamped from a / c = 1.033) far up.
    EXPECT_EQ(tone_map(ToneCurve::Aces, 0.0), 0.0);
    EXPECT_NEAR(tone_map(ToneCurve::Aces, 1.0), 2.54 / 3.16, 1e-12);
    EXPECT_EQ(tone_map(ToneCurve::Aces, 1e6), 1.0);
    for (ToneCurve curve : {ToneCurve::Reinhard, ToneCurve::Aces}) {
        double previous = -1.0;
        for (double x = 0.0; x < 20.0; x += 0.01) {
            double y = tone_map(curve, x);
            EXPECT_GE(y, previous) << x;
            EXPECT_LE(y, 1.0) << x;
            previous = y;
        }
    }
}

// Issue 19: the curves clamp their input before the curve so that no finite input
// overflows it (ACES squared 1e20 to inf in float, then inf / inf). The clamp must
// change nothing: the clamped curve equals the plain formula wherever that is
// finite, and every finite input gives a finite value in [0, 1].
TEST(ColorMath, ToneCurvesAreFiniteForEveryFiniteInputAndTheirClampIsInvisible) {
    auto aces = [](double x) {
        return std::clamp(x * (aces_a * x + aces_b) / (x * (aces_c * x + aces_d) + aces_e), 0.0,
                          1.0);
    };
    for (double x = 1e-30; x < 1e300; x *= 1.01) {
        for (ToneCurve curve : {ToneCurve::Reinhard, ToneCurve::Aces}) {
            const double y = tone_map(curve, x);
            ASSERT_TRUE(y >= 0.0 && y <= 1.0) << x;
        }
        if (x < 1e150) { // the plain formulas stay finite in double
            ASSERT_NEAR(tone_map(ToneCurve::Aces, x), aces(x), 1e-12) << x;
            ASSERT_NEAR(tone_map(ToneCurve::Reinhard, x), x / (1.0 + x), 1e-7) << x;
        }
    }
    EXPECT_EQ(tone_map(ToneCurve::Aces, std::numeric_limits<double>::max()), 1.0);
    EXPECT_GT(tone_map(ToneCurve::Reinhard, std::numeric_limits<double>::max()), 1.0 - 1e-7);
}

TEST(ColorMath, TheDefaultPipelineIsAClampToOne) {
    ColorPipeline defaults;
    for (double x : {-0.5, 0.0, 0.1234567, 0.5, 1.0, 7.0})
        EXPECT_EQ(display_value(defaults, x), std::clamp(x, 0.0, 1.0)) << x;
    ColorPipeline srgb;
    srgb.output = ColorEncoding::Srgb;
    EXPECT_EQ(display_value(srgb, 0.5), linear_to_srgb(0.5));
    EXPECT_EQ(describe(defaults), "textures linear, output linear, exposure +0 EV, tone clamp");
}

// ---- parsing ----

struct Parsed {
    Scene scene;
    std::vector<std::string> errors; // "pointer: message"
};

Parsed parse_text(const std::string& json) {
    TempDir dir;
    Parsed p;
    Diagnostics diag;
    p.scene = parse_scene(dir.write("scene.json", json), diag);
    for (const Diagnostic& d : diag.items())
        p.errors.push_back(d.path + ": " + d.message);
    return p;
}

TEST(ColorParse, DefaultsAreTheTutorials) {
    Parsed p = parse_text("{}");
    EXPECT_TRUE(p.errors.empty());
    EXPECT_EQ(p.scene.color.textures, ColorEncoding::Linear);
    EXPECT_EQ(p.scene.color.output, ColorEncoding::Linear);
    EXPECT_EQ(p.scene.color.exposure_ev, 0.0);
    EXPECT_EQ(p.scene.color.tone, ToneCurve::Clamp);
}

TEST(ColorParse, EveryValueIsRead) {
    Parsed p = parse_text(
        R"({"color": {"textures": "srgb", "output": "srgb", "exposure_ev": -1.5, "tone": "aces"}})");
    EXPECT_TRUE(p.errors.empty()) << p.errors.front();
    EXPECT_EQ(p.scene.color.textures, ColorEncoding::Srgb);
    EXPECT_EQ(p.scene.color.output, ColorEncoding::Srgb);
    EXPECT_EQ(p.scene.color.exposure_ev, -1.5);
    EXPECT_EQ(p.scene.color.tone, ToneCurve::Aces);
    EXPECT_EQ(parse_text(R"({"color": {"tone": "reinhard"}})").scene.color.tone,
              ToneCurve::Reinhard);
}

TEST(ColorParse, ErrorsNameTheKeyAndTheChoices) {
    Parsed p = parse_text(R"({"colour": {}, "color": {"tonemap": "aces", "textures": "sRGB",
        "output": 1, "tone": "filmic", "exposure_ev": 25}})");
    EXPECT_EQ(p.errors,
              (std::vector<std::string>{
                  "/colour: unknown key \"colour\"; did you mean \"color\"?",
                  "/color/tonemap: unknown key \"tonemap\"",
                  "/color/textures: must be one of \"linear\", \"srgb\", got \"sRGB\"; did you "
                  "mean \"srgb\"? (the names are lower case)",
                  "/color/output: must be one of \"linear\", \"srgb\", got 1",
                  "/color/exposure_ev: must be from -20 to 20 (stops: each doubles or halves the "
                  "light), got 25",
                  "/color/tone: must be one of \"clamp\", \"reinhard\", \"aces\", got \"filmic\"",
              }));
    EXPECT_EQ(parse_text(R"({"color": {"exposure_ev": "1"}})").errors,
              (std::vector<std::string>{"/color/exposure_ev: must be a number, got \"1\""}));
    EXPECT_EQ(parse_text(R"({"color": "srgb"})").errors,
              (std::vector<std::string>{"/color: must be an object, got \"srgb\""}));
    // The range is inclusive; defaults stay where a value was refused.
    Parsed edge = parse_text(R"({"color": {"exposure_ev": -20}})");
    EXPECT_TRUE(edge.errors.empty());
    EXPECT_EQ(edge.scene.color.exposure_ev, -20.0);
    EXPECT_EQ(p.scene.color.exposure_ev, 0.0);
}

const std::string kMaterial = R"("diffuse": "d.png", "normal": "n.png", "height": "h.png",
                                 "gloss": "g.png", "emissive": "e.png")";

bool srgb_of(const Scene& scene, const Slot& slot) {
    EXPECT_TRUE(slot.is_texture());
    return scene.textures.at(std::size_t(slot.texture)).srgb;
}

TEST(ColorParse, ColorTexturesTakeTheScenesEncodingNormalAndHeightMapsNever) {
    Parsed srgb =
        parse_text(R"({"color": {"textures": "srgb"}, "materials": {"m": {)" + kMaterial + "}}}");
    ASSERT_TRUE(srgb.errors.empty()) << srgb.errors.front();
    const Material& m = srgb.scene.materials.at(0);
    EXPECT_TRUE(srgb_of(srgb.scene, m.diffuse));
    EXPECT_TRUE(srgb_of(srgb.scene, m.gloss));
    EXPECT_TRUE(srgb_of(srgb.scene, m.emissive));
    EXPECT_FALSE(srgb_of(srgb.scene, m.normal));
    EXPECT_FALSE(srgb_of(srgb.scene, m.height));
    // A normal map derived from the height map is linear too.
    Parsed derived =
        parse_text(R"({"color": {"textures": "srgb"}, "materials": {"m": {"height": "h.png"}}})");
    EXPECT_FALSE(srgb_of(derived.scene, derived.scene.materials.at(0).normal));

    Parsed linear = parse_text(R"({"materials": {"m": {)" + kMaterial + "}}}");
    for (const Texture& t : linear.scene.textures)
        EXPECT_FALSE(t.srgb) << t.path;
}

TEST(ColorParse, AMaterialOverridesOneSlotsEncoding) {
    Parsed p = parse_text(R"({"color": {"textures": "srgb"}, "materials": {
        "a": {"diffuse": "shared.png", "gloss": "g.png", "encoding": {"gloss": "linear"}},
        "b": {"diffuse": "shared.png", "encoding": {"diffuse": "linear"}},
        "c": {"emissive": "e.png", "encoding": {"emissive": "srgb"}}}})");
    ASSERT_TRUE(p.errors.empty()) << p.errors.front();
    const Material &a = p.scene.materials.at(0), &b = p.scene.materials.at(1),
                   &c = p.scene.materials.at(2);
    EXPECT_TRUE(srgb_of(p.scene, a.diffuse));
    EXPECT_FALSE(srgb_of(p.scene, a.gloss));
    EXPECT_FALSE(srgb_of(p.scene, b.diffuse));
    EXPECT_TRUE(srgb_of(p.scene, c.emissive));
    // One file read two ways is two textures.
    EXPECT_NE(a.diffuse.texture, b.diffuse.texture);

    Parsed linear_scene = parse_text(
        R"({"materials": {"m": {"diffuse": "d.png", "encoding": {"diffuse": "srgb"}}}})");
    EXPECT_TRUE(srgb_of(linear_scene.scene, linear_scene.scene.materials.at(0).diffuse));
}

TEST(ColorParse, EncodingErrors) {
    Parsed p = parse_text(R"({"materials": {"m": {"diffuse": "d.png", "normal": "n.png",
        "encoding": {"normal": "linear", "difuse": "linear", "gloss": "gamma"}}}})");
    EXPECT_EQ(p.errors,
              (std::vector<std::string>{
                  "/materials/m/encoding/normal: normal maps are always linear data; only "
                  "diffuse, gloss and emissive textures take an encoding",
                  "/materials/m/encoding/difuse: unknown key \"difuse\"; did you mean "
                  "\"diffuse\"?",
                  "/materials/m/encoding/gloss: must be one of \"linear\", \"srgb\", got "
                  "\"gamma\"",
              }));
    EXPECT_EQ(parse_text(R"({"materials": {"m": {"encoding": "srgb"}}})").errors,
              (std::vector<std::string>{"/materials/m/encoding: must be an object of slot -> "
                                        "\"srgb\" or \"linear\", got \"srgb\""}));
}

// ---- the reference's sampling ----

Image two_texels(std::uint8_t left, std::uint8_t right) {
    Image image;
    image.width = 2;
    image.height = 1;
    image.rgba = {left, left, left, 255, right, right, right, 255};
    return image;
}

TEST(ColorReference, SrgbTexelsAreDecodedBeforeTheyAreFiltered) {
    // Half-way between a black and a white texel: GL_SRGB8_ALPHA8 decodes each
    // texel, then blends, giving linear 0.5 (decoding the blend would give 0.214).
    Image image = two_texels(0, 255);
    EXPECT_NEAR(reference::sample_texture(&image, {0.5, 0.5}, {true, false}).r, 0.5, 1e-12);
    EXPECT_NEAR(reference::sample_texture(&image, {0.5, 0.5}, {false, false}).r, 0.5, 1e-12);
    Image gray = two_texels(128, 128);
    EXPECT_NEAR(reference::sample_texture(&gray, {0.25, 0.5}, {true, false}).r,
                srgb_to_linear(128 / 255.0), 1e-12);
    EXPECT_NEAR(reference::sample_texture(&gray, {0.25, 0.5}, {false, false}).r, 128 / 255.0,
                1e-12);
    // Alpha is linear in an sRGB texture.
    Image alpha = two_texels(128, 128);
    alpha.rgba[3] = alpha.rgba[7] = 128;
    EXPECT_NEAR(reference::sample_texture(&alpha, {0.25, 0.5}, {true, false}).a, 128 / 255.0,
                1e-12);
}

} // namespace
} // namespace lanterne::test

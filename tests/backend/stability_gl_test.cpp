// Stiff and extreme cases: one scene per class of failure an adversarial
// review found (tests/data/stability/README.md), each in every tier against
// the double-precision reference, and the invariances that do not rely on the
// reference, since a mistake the reference shares with the pipeline (facing,
// handedness, UV direction) is invisible to a comparison with it.
#include "support/gl_support.h"
#include "support/scene_edits.h"

#include "backend/backend.h"
#include "gl/gl.h"
#include "reference/reference.h"
#include "renderer/renderer.h"
#include "scene/state.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;

std::string stability(const std::string& name) {
    return data_path("stability/" + name);
}

// ---- transformations of whole scenes ----

// The scene mirrored through the plane x = 0: every object, light and the
// camera. Its image is the original's, mirrored left to right.
Scene mirrored_through_x(Scene scene) {
    for (Object& o : scene.objects) {
        // S R S with S = diag(-1, 1, 1) turns rotations about Y and Z around and
        // leaves X alone; the scale's x takes the mirror.
        o.position.x = -o.position.x;
        o.rotation_deg.y = -o.rotation_deg.y;
        o.rotation_deg.z = -o.rotation_deg.z;
        o.scale.x = -o.scale.x;
    }
    for (Light& l : scene.lights)
        l.position.x = -l.position.x;
    scene.camera.position.x = -scene.camera.position.x;
    scene.camera.target.x = -scene.camera.target.x;
    scene.camera.up.x = -scene.camera.up.x;
    // The bounds the planes not given are fitted to, mirrored as the objects are.
    const double min_x = scene.camera.bounds_min.x;
    scene.camera.bounds_min.x = -scene.camera.bounds_max.x;
    scene.camera.bounds_max.x = -min_x;
    return scene;
}

// Every length multiplied by `factor`: positions, object scales, light radii,
// the camera and its clip planes.
Scene scaled(Scene scene, double factor) {
    // The planes the unscaled scene draws with (given or chosen from its bounds), scaled.
    const CameraState planes = camera_at(scene.camera, 0.0);
    for (Object& o : scene.objects) {
        o.position *= factor;
        o.scale *= factor;
    }
    for (Light& l : scene.lights) {
        l.position *= factor;
        l.radius *= factor;
    }
    scene.camera.position *= factor;
    scene.camera.target *= factor;
    scene.camera.near = planes.near * factor;
    scene.camera.far = planes.far * factor;
    scene.camera.bounds_min *= factor;
    scene.camera.bounds_max *= factor;
    return scene;
}

Scene translated(Scene scene, const glm::dvec3& offset) {
    for (Object& o : scene.objects)
        o.position += offset;
    for (Light& l : scene.lights)
        l.position += offset;
    scene.camera.position += offset;
    scene.camera.target += offset;
    scene.camera.bounds_min += offset;
    scene.camera.bounds_max += offset;
    return scene;
}

// 1024 dim lights on one spot above the grey floor, summing to one light of
// intensity 1: each adds a fraction of an 8-bit level, so only a float sum
// gets them right.
Scene many_lights(int count) {
    Scene scene = load(data_path("gl/floor.json"));
    const Light lamp = scene.lights.at(0);
    std::vector<Light> lights;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> jitter(-0.05, 0.05);
    for (int i = 0; i < count; ++i) {
        Light l = lamp;
        l.name = "dim" + std::to_string(i);
        l.position = lamp.position + glm::dvec3(jitter(rng), 0.0, jitter(rng));
        l.color = glm::dvec3(1.0, 0.8, 0.6) / double(count);
        lights.push_back(l);
    }
    replace_lights(scene, lights);
    return scene;
}

Picture mirrored_left_right(const Picture& p) {
    Picture out = p;
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x)
            for (int c = 0; c < 4; ++c)
                out.rgba[(std::size_t(y) * p.width + x) * 4 + c] =
                    p.rgba[(std::size_t(y) * p.width + (p.width - 1 - x)) * 4 + c];
    return out;
}

Picture render_tier(const Scene& scene, Quality quality, bool economy = true) {
    RenderSettings settings = tier(quality);
    settings.economy = economy;
    return render_frame(scene, settings, {camera_at(scene.camera, 0.0), W, H, 0.0});
}

// ---- each case in each tier against the reference ----

struct Case {
    const char* name;
    std::function<Scene()> make;
    // Lowest PSNR (dB) each tier may reach: fast, tutorial, precise. Each is
    // about 3 dB under the value measured on llvmpipe (Mesa 22.3.6, x86-64)
    // when it was set, written beside it with the value before the fix.
    double bound[3];
};

// Fast bounds: about 3 dB under the fast tier's figures since issue 22, when it
// became per-fragment (the first figure of the comments below, where there is one, is
// the per-vertex tier's before it, whose bounds were loose by design).
const Case cases[] = {
    // Before: 11.35 / 17.00 / 17.00 dB, the mirrored objects inside out.
    // Measured: 12.85 / 52.70 / 54.76. Fast is the floor's two 10 m triangles
    // lit per vertex, as on every big floor (see the README's tiers).
    {"mirrored", [] { return load(stability("mirrored.json")); }, {50.0, 49.5, 51.5}},
    // Before: 18.91 / 50.24 / 50.36 dB against the gated reference: a highlight
    // on the top of the floor from a light under it. Measured: 18.91 / 58.66 / 60.43.
    {"specular_below", [] { return load(stability("specular_below.json")); }, {57.0, 55.5, 57.0}},
    // Before: 17.43 / 16.00 / 15.95 dB: the duplicates lit twice.
    // Measured: 16.22 / 54.84 / 58.52.
    {"coplanar", [] { return load(stability("coplanar.json")); }, {52.5, 51.5, 55.5}},
    // Before: 12.35 dB in every tier: the 32768-wide texture sampled black.
    // Measured: 16.49 / 52.98 / 54.17 (downscaled to 16384 on llvmpipe).
    {"wide_texture", [] { return load(stability("wide_texture.json")); }, {50.0, 50.0, 51.0}},
    // Before: 40.15 / 35.60 / 35.57 dB: a band along the seam.
    // Measured: 45.75 / 63.23 / 64.59.
    {"mirrored_uv_seam", [] { return load(stability("seam.json")); }, {61.0, 60.0, 61.5}},
    // Before: 20.02 / 25.01 / 25.00 dB: bevels lit from the wrong side.
    // Measured: 20.52 / 57.60 / 59.31.
    {"negative_uv_scale", [] { return load(stability("uv_negative.json")); }, {55.0, 54.5, 56.0}},
    // Before: 29.82 / 29.82 / 41.05 dB: the half-float sum stalls. Measured:
    // 29.82 / 29.82 / 62.51; the 8-bit tiers round each light's 1/1024 to
    // nothing, which is what they are (the README says so).
    {"many_lights", [] { return many_lights(1024); }, {27.0, 27.0, 59.5}},
    // Uniform scale. Before: 31.43 / 53.35 / 55.81 dB at 1e-12 and 1e12, but
    // 15.91 / 15.89 / 15.89 at 1e-16 and 14.00 / 14.04 / 14.04 at 1e16 (the
    // absolute normalization floor). Measured: 31.43 / 53.37 / 55.92 at all four.
    {"scaled_1e-16",
     [] { return scaled(load(stability("room.json")), 1e-16); },
     {51.0, 50.5, 53.0}},
    {"scaled_1e-12",
     [] { return scaled(load(stability("room.json")), 1e-12); },
     {51.0, 50.5, 53.0}},
    {"scaled_1e12", [] { return scaled(load(stability("room.json")), 1e12); }, {51.0, 50.5, 53.0}},
    {"scaled_1e16", [] { return scaled(load(stability("room.json")), 1e16); }, {51.0, 50.5, 53.0}},
    // Before: 26.76 / 27.18 / 27.17 dB, float world space 1e7 m out.
    // Measured: 31.43 / 53.37 / 55.92.
    {"translated_1e7",
     [] { return translated(load(stability("room.json")), glm::dvec3(1e7)); },
     {51.0, 50.5, 53.0}},
};

void PrintTo(const Case& c, std::ostream* out) {
    *out << c.name;
}

class StiffCase : public ::testing::TestWithParam<Case> {};

TEST_P(StiffCase, EveryTierIsFiniteAndWithinItsBound) {
    const Case& c = GetParam();
    const Scene scene = c.make();
    const FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    const ReferenceImage reference = render_reference(scene, view.camera, 0.0, W, H);
    const Quality tiers[] = {Quality::Fast, Quality::Tutorial, Quality::Precise};
    for (int t = 0; t < 3; ++t) {
        SCOPED_TRACE(quality_name(tiers[t]));
        const RenderSettings settings = tier(tiers[t]);
        // NaN and Inf are counted on a float render of the same frame (the
        // 8-bit one cannot hold them), and in the reference, by the comparison.
        const std::vector<float> unclamped = render_frame_float(scene, settings, view);
        Picture frame = render_frame(scene, settings, view);
        ErrorReport e = compare_with_reference(frame.rgba, unclamped, reference);
        EXPECT_EQ(e.nan_count + e.inf_count, 0u) << "the frame";
        std::printf("%-18s %-8s %6.2f dB (bound %.1f), %zu black mismatches\n", c.name,
                    quality_name(tiers[t]), e.psnr, c.bound[t], e.black_mismatch_pixels);
        EXPECT_TRUE(e.valid()) << e.invalid_reason;
        EXPECT_EQ(e.reference_nan_count + e.reference_inf_count, 0u);
        EXPECT_EQ(e.black_mismatch_pixels, 0u);
        EXPECT_TRUE(within_bounds(e, c.bound[t])) << e.psnr;
        if (!within_bounds(e, c.bound[t]))
            save(frame, std::string("stability_") + c.name + "_" + quality_name(tiers[t]));
    }
}

INSTANTIATE_TEST_SUITE_P(Stability, StiffCase, ::testing::ValuesIn(cases),
                         [](const ::testing::TestParamInfo<Case>& info) {
                             std::string name = info.param.name;
                             for (char& ch : name)
                                 if (ch == '-')
                                     ch = '_';
                             return name;
                         });

// ---- limits of the device ----

// A texture beyond GL_MAX_TEXTURE_SIZE used to be stored as nothing and sample
// black, exit 0. Downscaled by halves with a warning naming the file, it shows;
// a lowered limit exercises the same path wherever the device's is large.
TEST(DeviceLimits, ATextureBeyondTheLimitIsDownscaledWithAWarning) {
    const Scene scene = load(stability("wide_texture.json"));
    const FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    const ReferenceImage reference = render_reference(scene, view.camera, 0.0, W, H);
    GLint device_max = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &device_max);
    // Each bound ~3 dB under the PSNR measured on llvmpipe (device limit 16384):
    // the stripes, 1024 texels wide at full size, blur as the texture shrinks.
    const std::pair<int, double> limits[] = {
        {0, 51.0},    // the device's: measured 54.17 dB
        {4096, 43.0}, // measured 46.09 dB
        {256, 30.0},  // measured 33.14 dB
    };
    for (const auto& [limit, bound] : limits) {
        SCOPED_TRACE("max_texture_size " + std::to_string(limit));
        RenderSettings settings = tier(Quality::Precise);
        settings.max_texture_size = limit;
        const int effective = limit > 0 ? std::min<int>(limit, device_max) : int(device_max);
        Diagnostics diag;
        EXPECT_TRUE(Renderer::create(scene, settings, diag)) << diag.to_string();
        if (effective < 32768) {
            ASSERT_EQ(diag.warnings().size(), 1u);
            const std::string w = diag.warnings()[0].to_string();
            EXPECT_NE(w.find("wide.png"), std::string::npos) << w;
            EXPECT_NE(w.find("32768x8 is larger than this GPU's largest texture (" +
                             std::to_string(effective) + "); downscaled to " +
                             std::to_string(effective) + "x8"),
                      std::string::npos)
                << w;
        }
        Picture frame = render_frame(scene, settings, view);
        ErrorReport e = compare_with_reference(frame.rgba, reference);
        EXPECT_TRUE(within_bounds(e, bound)) << e.psnr << " dB";
    }
}

// ---- invariances ----

const Quality all_tiers[] = {Quality::Fast, Quality::Tutorial, Quality::Precise};

TEST(Invariance, AMirroredSceneRendersAsTheMirrorImage) {
    for (const char* file : {"mirrored.json", "specular_below.json", "uv_negative.json"}) {
        Scene scene = load(stability(file));
        for (Quality q : all_tiers)
            expect_same(render_tier(mirrored_through_x(scene), q),
                        mirrored_left_right(render_tier(scene, q)),
                        std::string("mirror_") + quality_name(q) + "_" + file);
    }
}

TEST(Invariance, AMirroredSymmetricObjectEqualsTheUnmirroredOne) {
    // Constant materials, so only the geometry's facing and frame can differ.
    Scene scene = load(stability("mirrored.json"));
    for (Object& o : scene.objects) {
        o.rotation_deg = glm::dvec3(0.0);
        o.scale = glm::abs(o.scale);
        o.submesh_materials.assign(o.submesh_materials.size(), 1); // gold
    }
    for (const glm::dvec3 mirror : {glm::dvec3(-1, 1, 1), glm::dvec3(1, 1, -1), glm::dvec3(-1)}) {
        Scene flipped = scene;
        for (std::size_t i = 1; i < flipped.objects.size(); ++i) // the floor stays
            flipped.objects[i].scale *= mirror;
        for (Quality q : all_tiers)
            expect_same(render_tier(flipped, q), render_tier(scene, q),
                        std::string("symmetric_") + quality_name(q));
    }
}

TEST(Invariance, NegativeUvScaleEqualsNegatedUvsInTheObj) {
    Scene scaled_uv = load(stability("uv_negative.json"));
    Scene negated_obj = load(stability("uv_negative_in_obj.json"));
    for (Quality q : all_tiers)
        expect_same(render_tier(scaled_uv, q), render_tier(negated_obj, q),
                    std::string("uv_") + quality_name(q));
}

TEST(Invariance, UniformScaleOver32OrdersOfMagnitude) {
    Scene room = load(stability("room.json"));
    for (Quality q : all_tiers) {
        Picture unscaled = render_tier(room, q);
        for (double factor : {1e-16, 1e-12, 1e-6, 1e6, 1e12, 1e16})
            expect_same(render_tier(scaled(room, factor), q), unscaled,
                        std::string("scale_") + quality_name(q) + "_" + std::to_string(factor));
    }
}

TEST(Invariance, TranslationFarFromTheOrigin) {
    Scene room = load(stability("room.json"));
    for (Quality q : all_tiers) {
        Picture home = render_tier(room, q);
        for (const glm::dvec3 offset : {glm::dvec3(1e7), glm::dvec3(-3e6, 1e7, 2e5)})
            expect_same(render_tier(translated(room, offset), q), home,
                        std::string("translate_") + quality_name(q));
    }
}

TEST(Invariance, EconomyIsInvisibleOnEveryCase) {
    for (const Case& c : cases) {
        if (std::string(c.name) == "many_lights")
            continue; // 1024 naive full-screen passes: minutes on llvmpipe; the economy
                      // test covers many lights on the generated hall
        Scene scene = c.make();
        for (Quality q : all_tiers)
            expect_same(render_tier(scene, q, true), render_tier(scene, q, false),
                        std::string("economy_") + c.name + "_" + quality_name(q));
    }
}

} // namespace
} // namespace lanterne::test

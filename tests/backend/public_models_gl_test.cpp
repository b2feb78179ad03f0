// Models from the wild: every scene in configs/public is one line naming an OBJ
// of Debian's assimp-testmodels package (installed by scripts/setup), with no
// camera and no light, so the scene frames itself and lights itself. Each must
// load without error, be seen whole, be lit, and stay near the reference in the
// tutorial tier: a model that loads black, inside out or off screen fails here.
#include "support/gl_support.h"

#include "reference/reference.h"
#include "scene/state.h"

#include <algorithm>
#include <filesystem>

namespace lanterne::test {
namespace {

namespace fs = std::filesystem;

constexpr int W = 192, H = 144;

std::vector<std::string> public_scenes() {
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(source_path("configs/public")))
        if (e.path().extension() == ".json")
            names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

class PublicModel : public ::testing::TestWithParam<std::string> {};

TEST_P(PublicModel, LoadsFramedAndLit) {
    const std::string path = source_path("configs/public/" + GetParam());
    // The models live in a Debian package: say which, rather than fail on a path.
    ASSERT_TRUE(fs::exists("/usr/share/assimp/models/OBJ"))
        << "install Debian's assimp-testmodels (scripts/setup does)";
    Scene scene = load(path);
    ASSERT_TRUE(scene.default_light);

    RenderSettings settings;
    settings.quality = Quality::Tutorial;
    settings.mipmaps = false;
    FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    Picture lit = render_frame(scene, settings, view);
    Scene unlit_scene = scene;
    for (Light& light : unlit_scene.lights)
        light.intensity = 0.0;
    Picture unlit = render_frame(unlit_scene, settings, view);
    std::vector<bool> mask = object_mask(scene, scene.objects.front().name, W, H);

    // Framed: the model covers a fair part of the frame and touches no border
    // (the framing leaves a margin around the bounds, and a model is never
    // larger than its bounds).
    std::size_t covered = 0, on_border = 0, bright = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (!mask[std::size_t(y) * W + x])
                continue;
            ++covered;
            if (x == 0 || y == 0 || x == W - 1 || y == H - 1)
                ++on_border;
            // Lit: brighter than ambient light alone makes it, by 8 levels in some
            // channel (sRGB output lifts the ambient term to about 75 on 0.8 gray,
            // so a fixed level would not tell).
            for (int c = 0; c < 3; ++c)
                if (lit.at(x, y, c) > unlit.at(x, y, c) + 8) {
                    ++bright;
                    break;
                }
        }
    const double coverage = double(covered) / (W * H);
    const double lit_fraction = covered ? double(bright) / covered : 0.0;
    save(lit, "public_" + fs::path(GetParam()).stem().string());
    EXPECT_GT(coverage, 0.02) << "the model is (nearly) off screen";
    EXPECT_EQ(on_border, 0u) << "the framing cuts the model";
    // A default light at the camera lights every face the camera sees; half the
    // pixels leaves room for dark textures and grazing faces.
    EXPECT_GT(lit_fraction, 0.5) << "the model renders dark: " << bright << " of " << covered;

    ReferenceImage reference = render_reference(scene, view.camera, 0.0, W, H);
    // NaN and Inf survive only in a float render of the same frame.
    ErrorReport error =
        compare_with_reference(lit.rgba, render_frame_float(scene, settings, view), reference);
    EXPECT_TRUE(error.valid()) << error.invalid_reason;
    // 30 dB: far under what the tutorial tier reaches on the example scenes (49 dB
    // and more). The reference reads the same Scene, so this catches where the
    // pipeline and the exact answer part on real files (generated normals the
    // tutorial's per-vertex tangent space cannot follow: a box smoothed across its
    // edges measured 20.9 dB), not a material misread at load (MTL tests do that).
    EXPECT_TRUE(within_bounds(error, 30.0))
        << error.psnr << " dB, " << error.black_mismatch_pixels << " black mismatches";
    std::printf("%-28s coverage %.2f lit %.2f  %.2f dB\n", GetParam().c_str(), coverage,
                lit_fraction, error.psnr);
}

INSTANTIATE_TEST_SUITE_P(AssimpTestModels, PublicModel, ::testing::ValuesIn(public_scenes()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                             std::string name = fs::path(info.param).stem().string();
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c)))
                                     c = '_';
                             return name;
                         });

} // namespace
} // namespace lanterne::test

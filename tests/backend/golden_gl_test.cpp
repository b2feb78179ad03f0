// Captures every example scene and compares it with its committed golden image.
//
// Thresholds: the goldens were rendered by Mesa's llvmpipe on x86-64, which is
// deterministic: the same build gives identical pixels (difference 0). Another
// llvmpipe build or SIMD width may round a channel by a level or two and flip a
// few silhouette pixels between two surfaces, so we allow
//   - a mean absolute difference of at most 0.5 levels (rounding noise averages
//     far below that; the smallest real change the toggle tests make, turning
//     specular off on gold.json, moves the mean by several levels),
//   - at most 0.5% of pixels off by more than 8 levels (silhouette flips),
//   - a largest difference of 64 levels: beyond that a pixel is not a rounding
//     or a flip between two similar surfaces but a different result.
// Those loose thresholds are only for other renderers: where the renderer and
// GL version equal the ones the goldens were made with (tests/golden/RENDERER),
// the rendering is deterministic and every channel must match within one level,
// so that a change of a few levels over a whole surface (a tier made darker, a
// bound off by 10%) fails here too.
// The figures are report::compare_pixels' over R, G and B (see GoldenComparison).
// On failure the actual image and an 8x amplified difference are written next
// to the test binary (tests/output/). LANTERNE_UPDATE_GOLDEN=1 rewrites goldens
// and the renderer they were made with.
#include "support/gl_support.h"

#include "gl/gl.h"
#include "io/image_file.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace lanterne::test {
namespace {

constexpr int golden_width = 256;
constexpr int golden_height = 192;
constexpr double max_mean = golden_max_mean;
constexpr double max_fraction_over_8 = golden_max_fraction_over_8;
constexpr int max_difference = golden_max_difference;

// Within one level of the goldens made on this very renderer.
constexpr int same_renderer_max_difference = 1;

std::string renderer_file() {
    return std::string(LANTERNE_GOLDEN_DIR) + "/RENDERER";
}

std::string this_renderer() {
    return gl::renderer_string() + " | " + gl::version_string();
}

bool made_on_this_renderer() {
    std::ifstream in(renderer_file());
    std::string line;
    return std::getline(in, line) && line == this_renderer();
}

struct GoldenCase {
    std::string scene; // under configs/
    double time;
};

std::string case_name(const GoldenCase& c) {
    std::string stem = std::filesystem::path(c.scene).stem().string();
    char t[32];
    std::snprintf(t, sizeof t, "_t%.2f", c.time);
    std::string name = stem + t;
    std::replace(name.begin(), name.end(), '.', '_');
    return name;
}

void PrintTo(const GoldenCase& c, std::ostream* out) {
    *out << c.scene << " at t=" << c.time;
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesCommittedImage) {
    const GoldenCase& c = GetParam();
    Scene scene = load(source_path("configs/" + c.scene));
    Picture actual = render(scene, c.time, golden_width, golden_height);
    ASSERT_FALSE(actual.rgba.empty());
    std::string name = case_name(c);
    std::string golden_path = std::string(LANTERNE_GOLDEN_DIR) + "/" + name + ".png";

    if (std::getenv("LANTERNE_UPDATE_GOLDEN")) {
        std::string error;
        ASSERT_TRUE(write_png_atomic(golden_path, actual.width, actual.height, 4,
                                     actual.rgba.data(), &error))
            << error;
        std::ofstream(renderer_file()) << this_renderer() << "\n";
        GTEST_SKIP() << "rewrote " << golden_path;
    }
    Diagnostics diag;
    Image golden_image = load_image(golden_path, golden_path, "", diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string()
                              << "(run with LANTERNE_UPDATE_GOLDEN=1 to create it)";
    Picture golden{golden_image.width, golden_image.height, golden_image.rgba};
    Difference d = compare(actual, golden);
    const bool exact = made_on_this_renderer();
    bool ok = exact ? d.max <= same_renderer_max_difference
                    : d.mean <= max_mean && d.fraction_over <= max_fraction_over_8 &&
                          d.max <= max_difference;
    if (!ok && exact) {
        std::string actual_path = save(actual, name + "_actual");
        std::string diff_path = save(difference_image(actual, golden), name + "_diff");
        ADD_FAILURE() << name << ": made on this renderer (" << this_renderer()
                      << "), so every channel must be within " << same_renderer_max_difference
                      << " level; max " << d.max << ", mean " << d.mean << ", " << d.pixels_changed
                      << " pixels changed\n  actual: " << actual_path
                      << "\n  diff:   " << diff_path;
    } else if (!ok) {
        std::string actual_path = save(actual, name + "_actual");
        std::string diff_path = save(difference_image(actual, golden), name + "_diff");
        ADD_FAILURE() << name << ": mean " << d.mean << " (limit " << max_mean << "), "
                      << d.fraction_over * 100 << "% of pixels over 8 levels (limit "
                      << max_fraction_over_8 * 100 << "%), max " << d.max << " (limit "
                      << max_difference << ")\n  actual: " << actual_path
                      << "\n  diff:   " << diff_path;
    }
}

// The goldens compare color, through report::compare_pixels: a frame's alpha is what
// the light passes' blending leaves and is never shown, so a difference there alone
// is no difference.
TEST(GoldenComparison, ReadsColorNotAlpha) {
    const Picture golden{1, 2, {10, 20, 30, 255, 40, 50, 60, 255}};
    Picture alpha_only = golden;
    alpha_only.rgba[3] = 0;
    alpha_only.rgba[7] = 128;
    const Difference same = compare(alpha_only, golden);
    EXPECT_EQ(same.max, 0);
    EXPECT_EQ(same.pixels_changed, 0u);
    Picture blue = golden;
    blue.rgba[6] = 70;
    const Difference changed = compare(blue, golden);
    EXPECT_EQ(changed.max, 10);
    EXPECT_EQ(changed.pixels_changed, 1u);
    EXPECT_DOUBLE_EQ(changed.mean, 10.0 / 6.0);
    EXPECT_DOUBLE_EQ(changed.fraction_over, 0.5);
}

INSTANTIATE_TEST_SUITE_P(
    ExampleScenes, Golden,
    ::testing::Values(GoldenCase{"tutorial.json", 0.0}, GoldenCase{"tutorial.json", 2.5},
                      GoldenCase{"tutorial.json", 5.0}, GoldenCase{"gold.json", 1.0},
                      GoldenCase{"emissive.json", 1.0}, GoldenCase{"mtl.json", 1.0},
                      GoldenCase{"normal_dx.json", 1.0}, GoldenCase{"height_only.json", 1.0},
                      GoldenCase{"orbit_camera.json", 3.0}, GoldenCase{"nonormals.json", 1.0},
                      GoldenCase{"custom_program.json", 2.5}, GoldenCase{"doorway.json", 2.0},
                      GoldenCase{"spot.json", 4.0}),
    [](const ::testing::TestParamInfo<GoldenCase>& info) { return case_name(info.param); });

} // namespace
} // namespace lanterne::test

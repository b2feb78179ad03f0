// A scene of one model and nothing else, {"objects": [{"mesh": ...}]}, shows the
// model whole and lit: phase 2 framed its bounds and put a light at the camera.
#include "scene/state.h"
#include "support/gl_support.h"

#include <cmath>

namespace lanterne::test {
namespace {

constexpr int W = 160, H = 120;

TEST(DefaultView, ABareSceneShowsTheWholeModelLit) {
    const Scene scene = load(data_path("gl/bare.json"));
    EXPECT_TRUE(scene.default_light);

    const std::vector<bool> mask = object_mask(scene, "bare_box", W, H);
    std::size_t covered = 0, on_border = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            if (mask[std::size_t(y) * W + x]) {
                ++covered;
                on_border += x == 0 || y == 0 || x == W - 1 || y == H - 1;
            }
    EXPECT_EQ(on_border, 0u) << "the model is cut by the edge of the view";
    EXPECT_GT(covered, std::size_t(W * H) / 5) << "the model is framed, not a speck";

    const std::vector<float> frame =
        render_frame_float(scene, settings_of(scene), {camera_at(scene.camera, 0.0), W, H, 0.0});
    ASSERT_EQ(frame.size(), std::size_t(W) * H * 4);
    std::size_t not_finite = 0;
    double lit_sum = 0.0;
    for (std::size_t p = 0; p < std::size_t(W) * H; ++p) {
        for (int c = 0; c < 3; ++c)
            not_finite += !std::isfinite(frame[p * 4 + c]);
        if (mask[p])
            lit_sum += (frame[p * 4] + frame[p * 4 + 1] + frame[p * 4 + 2]) / 3.0;
    }
    EXPECT_EQ(not_finite, 0u);
    // Ambient alone gives 0.08 of the diffuse color; the default light several times that.
    ASSERT_GT(covered, 0u);
    EXPECT_GT(lit_sum / double(covered), 0.3);
}

} // namespace
} // namespace lanterne::test

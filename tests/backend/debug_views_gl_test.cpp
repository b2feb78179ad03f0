// The player's debug views on the floor scene (a camera 10 m above a floor,
// looking down): light markers with their name and radius sphere, the light
// scissor rectangles, and the tangent frames in place of the lighting.
#include "scene/state.h"
#include "support/gl_support.h"

#include <cmath>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;

// A magenta light 9.5 m below the eye: its marker color is far from anything the
// grey floor takes from it (at most 0.55 in red and blue).
Scene magenta_floor() {
    Scene scene = load(data_path("gl/floor.json"));
    scene.lights[0].color = {1.0, 0.0, 1.0};
    return scene;
}

bool magenta(const Picture& p, int x, int y) {
    return p.at(x, y, 0) > 230 && p.at(x, y, 1) < 40 && p.at(x, y, 2) > 230;
}

int magenta_in(const Picture& p, int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = std::max(y0, 0); y <= std::min(y1, p.height - 1); ++y)
        for (int x = std::max(x0, 0); x <= std::min(x1, p.width - 1); ++x)
            n += magenta(p, x, y);
    return n;
}

Picture frame(const Scene& scene, const RenderToggles& toggles, Quality quality = Quality::Tutorial,
              FrameStats* stats = nullptr) {
    RenderSettings settings = settings_of(scene);
    settings.quality = quality;
    return render_frame(scene, settings, {camera_at(scene.camera, 0.0), W, H, 0.0}, toggles, stats);
}

TEST(DebugViews, MarkersShowEachLightsRadiusSphereAndName) {
    const Scene scene = magenta_floor();
    RenderToggles on;
    on.light_markers = true;
    const Picture with = frame(scene, on), without = frame(scene, {});
    const int cx = W / 2, cy = H / 2;
    // The horizontal great circle: radius 2 at 9.5 m under a 60 degree view.
    const double ring = 2.0 / 9.5 / std::tan(glm::radians(30.0)) * H / 2.0;
    const int r = int(std::lround(ring));
    for (auto [dx, dy] : {std::pair{r, 0}, std::pair{-r, 0}, std::pair{0, r}, std::pair{0, -r}}) {
        EXPECT_GT(magenta_in(with, cx + dx - 2, cy + dy - 2, cx + dx + 2, cy + dy + 2), 0)
            << "the sphere at " << dx << ", " << dy << " of the light";
        EXPECT_EQ(magenta_in(without, cx + dx - 2, cy + dy - 2, cx + dx + 2, cy + dy + 2), 0);
    }
    EXPECT_GT(magenta_in(with, cx - 2, cy - 2, cx + 2, cy + 2), 0) << "the light's point";
    // "lamp", right of the point and above the circle's arc.
    EXPECT_GT(magenta_in(with, cx + 8, cy - 6, cx + 28, cy + 10), 10) << "the light's name";
    EXPECT_EQ(magenta_in(without, cx + 8, cy - 6, cx + 28, cy + 10), 0);
    save(with, "debug_markers");
}

TEST(DebugViews, ScissorsOutlineEachDrawnLightPass) {
    const Scene scene = magenta_floor();
    RenderToggles on;
    on.light_scissors = true;
    FrameStats stats;
    const Picture with = frame(scene, on, Quality::Tutorial, &stats);
    const Picture without = frame(scene, {});
    ASSERT_EQ(stats.lights.size(), 1u);
    const int* s = stats.lights[0].scissor; // x, y from the bottom, width, height
    ASSERT_GT(s[2], 0);
    ASSERT_LT(s[2], W) << "a rectangle inside the view, so that all its edges show";
    const int left = s[0], right = s[0] + s[2] - 1;
    const int top = H - 1 - (s[1] + s[3] - 1), bottom = H - 1 - s[1];
    const int mid_x = s[0] + s[2] / 2, mid_y = (top + bottom) / 2;
    for (auto [x, y] : {std::pair{left, mid_y}, std::pair{right, mid_y}, std::pair{mid_x, top},
                        std::pair{mid_x, bottom}}) {
        EXPECT_TRUE(magenta(with, x, y)) << "edge pixel " << x << ", " << y;
        EXPECT_FALSE(magenta(without, x, y));
    }
    EXPECT_FALSE(magenta(with, mid_x, mid_y)) << "an outline, not a fill";
    save(with, "debug_scissors");
}

glm::dvec3 decoded(const Picture& p, int x, int y) {
    return glm::dvec3(p.at(x, y, 0), p.at(x, y, 1), p.at(x, y, 2)) / 127.5 - 1.0;
}

TEST(DebugViews, SurfaceViewsShowTheFrameInWorldSpaceInEveryTier) {
    const Scene scene = magenta_floor();
    for (Quality quality : {Quality::Tutorial, Quality::Precise}) {
        RenderToggles view;
        view.surface_view = SurfaceView::Normals;
        const glm::dvec3 n = decoded(frame(scene, view, quality), W / 2, H / 2);
        EXPECT_NEAR(n.x, 0.0, 0.02) << quality_name(quality);
        EXPECT_NEAR(n.y, 1.0, 0.02) << "the floor faces up";
        EXPECT_NEAR(n.z, 0.0, 0.02);
        for (SurfaceView v : {SurfaceView::Tangents, SurfaceView::Bitangents}) {
            view.surface_view = v;
            const glm::dvec3 t = decoded(frame(scene, view, quality), W / 2, H / 2);
            EXPECT_NEAR(glm::length(t), 1.0, 0.03) << surface_view_name(v);
            EXPECT_NEAR(t.y, 0.0, 0.02) << surface_view_name(v) << " lies in the floor";
        }
    }
}

} // namespace
} // namespace lanterne::test

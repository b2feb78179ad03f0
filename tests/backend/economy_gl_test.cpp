// Leaving out what a frame does not need: the counters are exact on scenes with
// known answers, and no economy changes the image.
#include "support/gl_support.h"

#include "content/content.h"
#include "frontend/plan.h"
#include "gl/gl.h"
#include "scene/state.h"

#include <glm/gtc/matrix_transform.hpp>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;

FrameStats counted(const Scene& scene, double time, bool economy, Picture* picture = nullptr) {
    RenderSettings settings = settings_of(scene);
    settings.economy = economy;
    FrameView view{camera_at(scene.camera, time), W, H, time};
    view.count_fragments = true;
    FrameStats stats;
    Picture frame = render_frame(scene, settings, view, {}, &stats);
    if (picture)
        *picture = std::move(frame);
    return stats;
}

// floor.json: a camera 10 m above a 10 m floor, looking straight down.
Scene floor_with_light(glm::dvec3 position, double radius) {
    Scene scene = load(data_path("gl/floor.json"));
    scene.lights[0].position = position;
    scene.lights[0].radius = radius;
    return scene;
}

TEST(Counters, ALightOutOfViewIsSkipped) {
    FrameStats stats = counted(floor_with_light({100.0, 0.5, 0.0}, 2.0), 0.0, true);
    ASSERT_EQ(stats.lights.size(), 1u);
    // 95 from the floor, its only object, with a radius of 2: before "outside the view"
    // is asked, the light reaches no object (issue 21; plan_test covers the others).
    EXPECT_STREQ(stats.lights[0].skipped, "reaches no object");
    EXPECT_EQ(stats.lights[0].draws, 0);
    EXPECT_EQ(stats.lights[0].fragments_shaded, 0u);
    EXPECT_EQ(stats.lights[0].fragments_useful, 0u);
    EXPECT_EQ(stats.passes, 1);
}

TEST(Counters, ALightThatReachesNothingCostsNoDraws) {
    // In view, but 5 m above the floor with a 2 m radius: it reaches no object.
    FrameStats stats = counted(floor_with_light({0.0, 5.0, 0.0}, 2.0), 0.0, true);
    EXPECT_STREQ(stats.lights[0].skipped, "reaches no object");
    EXPECT_EQ(stats.lights[0].draws, 0);
    EXPECT_EQ(stats.lights[0].fragments_shaded, 0u);
    EXPECT_EQ(stats.lights[0].fragments_useful, 0u);
    // Without economy the same light shades the whole floor for nothing.
    FrameStats naive = counted(floor_with_light({0.0, 5.0, 0.0}, 2.0), 0.0, false);
    EXPECT_EQ(naive.lights[0].draws, 1);
    EXPECT_GT(naive.lights[0].fragments_shaded, std::uint64_t(W * H / 2));
    EXPECT_EQ(naive.lights[0].fragments_useful, 0u);
}

TEST(Counters, ADarkLightIsSkipped) {
    Scene scene = floor_with_light({0.0, 0.5, 0.0}, 2.0);
    scene.lights[0].intensity = 0.0;
    FrameStats stats = counted(scene, 0.0, true);
    EXPECT_STREQ(stats.lights[0].skipped, "dark");
    EXPECT_EQ(stats.fragments_useful, 0u);
}

TEST(Counters, ALightOnAQuarterOfTheScreenShadesNoMoreThanItsScissor) {
    // The view covers 11.5 m x 15.4 m of floor; a 3 m sphere at the floor's
    // center covers a 6 m x 6 m square of it, about a fifth of the screen.
    FrameStats stats = counted(floor_with_light({0.0, 0.5, 0.0}, 3.0), 0.0, true);
    const LightStats& light = stats.lights[0];
    ASSERT_EQ(light.skipped, nullptr);
    std::uint64_t scissor = std::uint64_t(light.scissor[2]) * std::uint64_t(light.scissor[3]);
    EXPECT_GT(scissor, 0u);
    EXPECT_LT(scissor, std::uint64_t(W * H / 3));
    EXPECT_LE(light.fragments_shaded, scissor);
    EXPECT_LE(light.fragments_useful, light.fragments_shaded);
    // The lit disc (radius sqrt(3^2 - 0.5^2) = 2.96 m) holds pi r^2 / (11.5 * 15.4)
    // of the pixels: about 15%, within a few pixels of the count.
    double disc = 3.14159265 * (9.0 - 0.25) /
                  (2.0 * std::tan(glm::radians(30.0)) * 10.0 * 2.0 * std::tan(glm::radians(30.0)) *
                   10.0 * W / H);
    EXPECT_NEAR(double(light.fragments_useful) / (W * H), disc, 0.01);
    // Without economy: the whole floor, for the same useful fragments.
    FrameStats naive = counted(floor_with_light({0.0, 0.5, 0.0}, 3.0), 0.0, false);
    EXPECT_GT(naive.lights[0].fragments_shaded, 2 * light.fragments_shaded);
    EXPECT_EQ(naive.lights[0].fragments_useful, light.fragments_useful);
}

TEST(Scissor, CameraInsideTheSphereGetsTheWholeViewport) {
    Scissor viewport{0, 0, W, H};
    glm::dmat4 view = glm::lookAt(glm::dvec3(0, 0, 0), glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0));
    glm::dmat4 projection = glm::perspective(glm::radians(60.0), double(W) / H, 0.05, 100.0);
    Scissor inside = sphere_scissor({0, 0, -0.5}, 1.0, view, projection, 0.05, viewport);
    EXPECT_EQ(inside.area(), viewport.area());
    Scissor ahead = sphere_scissor({0, 0, -10}, 1.0, view, projection, 0.05, viewport);
    EXPECT_GT(ahead.area(), 0u);
    EXPECT_LT(ahead.area(), viewport.area() / 10);
    // Centered on the axis: the rectangle is centered on the screen.
    EXPECT_NEAR(ahead.x + ahead.width / 2.0, W / 2.0, 1.0);
    EXPECT_NEAR(ahead.y + ahead.height / 2.0, H / 2.0, 1.0);
}

class Economy : public ::testing::TestWithParam<std::string> {};

// The same thresholds as the golden images: an economy must not be visible.
TEST_P(Economy, IsInvisible) {
    Scene scene = load(source_path("configs/" + GetParam()));
    for (double time : {0.0, 2.5}) {
        Picture saving, naive;
        FrameStats with = counted(scene, time, true, &saving);
        FrameStats without = counted(scene, time, false, &naive);
        Difference d = compare(saving, naive);
        EXPECT_LE(d.mean, golden_max_mean) << "t=" << time;
        EXPECT_LE(d.fraction_over, golden_max_fraction_over_8) << "t=" << time;
        EXPECT_LE(d.max, golden_max_difference) << "t=" << time;
        if (d.max > golden_max_difference)
            save(difference_image(saving, naive), "economy_" + GetParam() + "_diff");
        EXPECT_LE(with.fragments_shaded, without.fragments_shaded);
        EXPECT_EQ(with.fragments_useful, without.fragments_useful);
        EXPECT_LE(with.fragments_useful, with.fragments_shaded);
    }
}

INSTANTIATE_TEST_SUITE_P(ExampleScenes, Economy,
                         ::testing::Values("tutorial.json", "gold.json", "emissive.json",
                                           "mtl.json", "normal_dx.json", "height_only.json",
                                           "orbit_camera.json", "nonormals.json",
                                           "custom_program.json", "doorway.json", "spot.json"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                             return info.param.substr(0, info.param.find('.'));
                         });

// The scale benchmark's hall: many objects, a dense mesh split into many
// clusters, many small lights. Each saving on its own leaves the image alone and
// shades no more than without it. (At 1280x720 with the full hall, this caught
// llvmpipe over-counting samples; see begin_sample_count.)
TEST(Economy, IsInvisibleInTheGeneratedHall) {
    content::HallOptions options;
    options.objects = 60;
    options.lights = 24;
    options.big_mesh_triangles = 20000;
    options.content_dir = source_path("content");
    Diagnostics diag;
    Scene hall = content::make_hall(options, diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    RenderSettings economy, no_clusters, naive;
    no_clusters.cull_clusters = false;
    naive.economy = false;
    FrameView view{camera_at(hall.camera, 1.0), W, H, 1.0};
    view.count_fragments = true;
    FrameStats with, without_clusters, without;
    Picture a = render_frame(hall, economy, view, {}, &with);
    Picture b = render_frame(hall, no_clusters, view, {}, &without_clusters);
    Picture c = render_frame(hall, naive, view, {}, &without);
    for (const Picture* other : {&b, &c}) {
        Difference d = compare(a, *other);
        EXPECT_LE(d.mean, golden_max_mean);
        EXPECT_LE(d.fraction_over, golden_max_fraction_over_8);
        EXPECT_LE(d.max, golden_max_difference);
    }
    EXPECT_LE(with.fragments_shaded, without_clusters.fragments_shaded);
    EXPECT_LE(without_clusters.fragments_shaded, without.fragments_shaded);
    EXPECT_LT(with.triangles, without_clusters.triangles);
    EXPECT_EQ(with.fragments_useful, without.fragments_useful);
    EXPECT_GT(with.fragments_useful, 0u);
    for (std::size_t l = 0; l < with.lights.size(); ++l)
        EXPECT_LE(with.lights[l].fragments_shaded, without_clusters.lights[l].fragments_shaded)
            << with.lights[l].name;
}

} // namespace
} // namespace lanterne::test

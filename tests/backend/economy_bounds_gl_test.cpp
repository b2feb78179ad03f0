// The economy against --no-economy on scenes where each saving really removes
// work (the counters say so), with thresholds tight enough that a culling bound
// 10% off fails. The golden thresholds are too loose for that: a light culled
// from faces a little short of its reach loses only its dimmest edge.
#include "scene/state.h"
#include "support/gl_support.h"

#include <cstdio>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;

// Economy on and off draw these scenes with the same program variants (every
// material has all four maps, so no constant becomes a parameter), so they must
// agree exactly but for rounding in the blend order: at most one level. A light
// dropped from faces it reaches by 2% of its radius moves them by several.
constexpr int max_difference = 1;
constexpr double max_fraction_over_1 = 0.0;

struct CountedFrame {
    Picture picture;
    FrameStats stats;
};

// Light volumes off by default: they cut the attenuation texture's glow past the
// radius, which --no-economy draws (see LightVolumesCutOnlyPastTheRadius).
CountedFrame
render_counted(const Scene& scene, Quality quality, bool economy,
               RenderSettings::LightVolumes light_volumes = RenderSettings::LightVolumes::Off) {
    RenderSettings settings;
    settings.quality = quality;
    settings.economy = economy;
    settings.light_volumes = light_volumes;
    FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    view.count_fragments = true;
    CountedFrame run;
    run.picture = render_frame(scene, settings, view, {}, &run.stats);
    return run;
}

std::uint64_t scissor_area(const LightStats& light) {
    return std::uint64_t(light.scissor[2]) * std::uint64_t(light.scissor[3]);
}

// The stability cases' static room (10 x 4 x 10 m, its 768 triangles in three
// clusters), every object in stone, with lights small enough that each saving
// has work to remove: one under the ceiling (1 m), one in a far corner (1.2 m),
// both far from the block and the sphere.
Scene room() {
    Scene scene = load(data_path("stability/room.json"));
    for (Object& o : scene.objects)
        o.submesh_materials.assign(o.submesh_materials.size(), 0); // stone
    scene.lights.at(0).position = {0.0, 3.4, 0.0};
    scene.lights.at(0).radius = 1.0;
    scene.lights.at(1).position = {-4.2, 0.8, -4.2};
    scene.lights.at(1).radius = 1.2;
    return scene;
}

TEST(EconomyBounds, ObjectCullingAndScissorRemoveWorkOnTheRoom) {
    const Scene scene = room();
    const CountedFrame on = render_counted(scene, Quality::Precise, true);
    const CountedFrame off = render_counted(scene, Quality::Precise, false);
    ASSERT_EQ(on.stats.lights.size(), off.stats.lights.size());
    bool objects_culled = false, scissored = false;
    for (std::size_t l = 0; l < on.stats.lights.size(); ++l) {
        const LightStats &a = on.stats.lights[l], &b = off.stats.lights[l];
        SCOPED_TRACE(a.name);
        EXPECT_LE(a.triangles, b.triangles);
        EXPECT_LE(a.fragments_shaded, b.fragments_shaded);
        EXPECT_EQ(a.fragments_useful, b.fragments_useful);
        std::printf("%s: triangles %llu of %llu, draws %d of %d, scissor %llu of %d pixels\n",
                    a.name.c_str(), (unsigned long long)a.triangles,
                    (unsigned long long)b.triangles, a.draws, b.draws,
                    (unsigned long long)scissor_area(a), W * H);
        objects_culled = objects_culled || a.draws < b.draws;
        scissored = scissored || scissor_area(a) < std::uint64_t(W) * H;
    }
    EXPECT_TRUE(objects_culled) << "no light culled an object: the case tests nothing";
    EXPECT_TRUE(scissored) << "no light was scissored: the case tests nothing";
    EXPECT_LT(on.stats.fragments_shaded, off.stats.fragments_shaded);
}

TEST(EconomyBounds, TheRoomIsTheSameInEveryTier) {
    const Scene scene = room();
    for (Quality q : {Quality::Fast, Quality::Tutorial, Quality::Precise}) {
        SCOPED_TRACE(quality_name(q));
        const Picture on = render_counted(scene, q, true).picture;
        const Picture off = render_counted(scene, q, false).picture;
        Difference d = compare(on, off, 1);
        std::printf("room %-8s economy vs naive: max %d, %.4f%% over 1 level\n", quality_name(q),
                    d.max, 100.0 * d.fraction_over);
        EXPECT_LE(d.max, max_difference);
        EXPECT_LE(d.fraction_over, max_fraction_over_1);
        if (d.max > max_difference) {
            save(on, std::string("economy_room_") + quality_name(q) + "_on");
            save(difference_image(on, off),
                 std::string("economy_room_") + quality_name(q) + "_diff");
        }
    }
}

// grid.json: a floor in 8 clusters, a block in a far corner, one 1.5 m light.
TEST(EconomyBounds, ClusterCullingRemovesWorkAndNothingElse) {
    const Scene scene = load(data_path("stability/grid.json"));
    for (Quality q : {Quality::Fast, Quality::Tutorial, Quality::Precise}) {
        SCOPED_TRACE(quality_name(q));
        const CountedFrame on = render_counted(scene, q, true);
        const CountedFrame off = render_counted(scene, q, false);
        const LightStats &a = on.stats.lights.at(0), &b = off.stats.lights.at(0);
        EXPECT_EQ(a.draws, 1); // the block is culled
        EXPECT_EQ(b.draws, 2);
        // The floor's clusters are strips 1.25 m deep; the light's sphere spans z
        // in [-0.5, 2.5], so it meets exactly three (a 10% larger bound: four).
        EXPECT_EQ(a.triangles, 3u * 256u);
        EXPECT_EQ(b.triangles, 2048u + 768u); // floor and block
        EXPECT_LT(scissor_area(a), std::uint64_t(W) * H / 4);
        EXPECT_EQ(a.fragments_useful, b.fragments_useful);
        Difference d = compare(on.picture, off.picture, 1);
        EXPECT_LE(d.max, max_difference);
        EXPECT_LE(d.fraction_over, max_fraction_over_1);
    }
}

// A light volume shades only the surfaces inside the light's sphere: fewer fragments,
// the same useful ones, and the same image but past the radius, where the texture
// tiers' attenuation glows a few levels (the reference and the precise tier's exact
// attenuation are black there) and the volume leaves the surface as the light found it.
TEST(EconomyBounds, LightVolumesCutOnlyPastTheRadius) {
    const Scene scene = load(data_path("stability/grid.json"));
    Scene unlit = scene;
    unlit.lights.clear();
    for (Quality q : {Quality::Fast, Quality::Tutorial, Quality::Precise}) {
        SCOPED_TRACE(quality_name(q));
        using LV = RenderSettings::LightVolumes;
        const CountedFrame on = render_counted(scene, q, true, LV::On);
        const CountedFrame off = render_counted(scene, q, true, LV::Off);
        RenderSettings settings;
        settings.quality = q;
        const Picture dark = render_frame(unlit, settings, {camera_at(scene.camera, 0.0), W, H});
        const LightStats &a = on.stats.lights.at(0), &b = off.stats.lights.at(0);
        EXPECT_TRUE(a.light_volume);
        EXPECT_FALSE(b.light_volume);
        EXPECT_LT(a.fragments_shaded, b.fragments_shaded);
        EXPECT_EQ(a.fragments_useful, b.fragments_useful);
        // Within 1.5 of useful here (a floor under one light): what stays shaded past
        // it is the surfaces in the sphere that face away and a pixel's rim.
        EXPECT_LE(double(a.fragments_shaded), 1.5 * double(a.fragments_useful));
        int differ = 0, lit_where_cut = 0, glow_over_limit = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                bool changed = false;
                for (int c = 0; c < 3; ++c)
                    changed =
                        changed || std::abs(on.picture.at(x, y, c) - off.picture.at(x, y, c)) > 1;
                if (!changed)
                    continue;
                ++differ;
                for (int c = 0; c < 3; ++c) {
                    // Cut to what the surface is without the light ...
                    lit_where_cut += std::abs(on.picture.at(x, y, c) - dark.at(x, y, c)) > 1;
                    // ... from no more than the glow kBlackMismatchLit allows for.
                    glow_over_limit += off.picture.at(x, y, c) - dark.at(x, y, c) > 32;
                }
            }
        EXPECT_EQ(lit_where_cut, 0) << differ << " pixels differ";
        EXPECT_EQ(glow_over_limit, 0);
        if (q == Quality::Precise) {
            EXPECT_EQ(differ, 0); // exact attenuation: nothing to cut
        }
    }
}

// A surface between the camera and the light's sphere is outside it: the volume's
// front faces behind it take back the mark its back faces left. floor.json with a
// light of radius 1.5 at 1 m and the camera low at (6, 1, 0): beyond the floor points
// just outside the sphere's disc on the floor (1.118 m around the light's foot), the
// camera's rays go on into the sphere's part below the floor.
TEST(EconomyBounds, ALightVolumeSkipsSurfacesInFrontOfIt) {
    Scene scene = load(data_path("gl/floor.json"));
    scene.lights[0].position = {0, 1, 0};
    scene.lights[0].radius = 1.5;
    scene.camera.position = {6, 1, 0};
    scene.camera.target = {1.3, 0, 0};
    scene.camera.up = {0, 1, 0};
    using LV = RenderSettings::LightVolumes;
    const LightStats on = render_counted(scene, Quality::Precise, true, LV::On).stats.lights.at(0);
    const LightStats off =
        render_counted(scene, Quality::Precise, true, LV::Off).stats.lights.at(0);
    std::printf("floor seen low: shaded %llu / %llu useful with a light volume, %llu without\n",
                (unsigned long long)on.fragments_shaded, (unsigned long long)on.fragments_useful,
                (unsigned long long)off.fragments_shaded);
    EXPECT_EQ(on.fragments_useful, off.fragments_useful);
    EXPECT_LE(double(on.fragments_shaded), 1.05 * double(on.fragments_useful));
    EXPECT_GT(double(off.fragments_shaded), 1.3 * double(off.fragments_useful));
}

// A light at a height of 0.95 of its radius over the floor: only the floor's
// plane test ("a radius or more in front") decides whether the floor is drawn,
// and the light reaches it with 1 - 0.95^2, about 10% of its power.
TEST(EconomyBounds, AFaceJustWithinReachIsLit) {
    Scene scene = load(data_path("gl/floor.json"));
    scene.lights[0].position = {0.0, 1.9, 0.0};
    scene.lights[0].radius = 2.0;
    scene.lights[0].intensity = 8.0; // so the dim edge is many levels bright
    const CountedFrame on = render_counted(scene, Quality::Precise, true);
    const CountedFrame off = render_counted(scene, Quality::Precise, false);
    ASSERT_EQ(on.stats.lights.size(), 1u);
    EXPECT_EQ(on.stats.lights[0].skipped, nullptr);
    EXPECT_LT(scissor_area(on.stats.lights[0]), std::uint64_t(W) * H);
    Difference d = compare(on.picture, off.picture, 1);
    EXPECT_LE(d.max, max_difference);
    EXPECT_LE(d.fraction_over, max_fraction_over_1);
    // And it is lit: the pixel under the light is above the ambient floor.
    const CountedFrame dark = [&] {
        Scene unlit = scene;
        unlit.lights.clear();
        return render_counted(unlit, Quality::Precise, true);
    }();
    EXPECT_GT(on.picture.at(W / 2, H / 2, 0), dark.picture.at(W / 2, H / 2, 0) + 10);
}

} // namespace
} // namespace lanterne::test

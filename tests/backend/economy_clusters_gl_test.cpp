// The economy's cluster culling on a mesh of many clusters that a small light
// reaches only in part: with the economy on, the image must be the one the
// naive frame draws, in every tier. A culling bound that drops one cluster the
// light still reaches (a reach 10% short) takes away the dim rim of its light.
#include "support/gl_support.h"

#include "base/diagnostics.h"
#include "content/content.h"
#include "frontend/plan.h"
#include "io/image_file.h"
#include "scene/builder.h"
#include "scene/state.h"

#include <cstdio>
#include <string>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;

// The floor: 10 x 10 m in 64 x 64 quads, 8192 triangles, so that the front end's
// clusters (cluster_triangles, in triangle order) are 32 strips, each two rows
// of quads deep (0.3125 m), running along x.
constexpr int kCells = 64;
constexpr double kHalf = 5.0;

// The stone material of the examples: with all four maps, economy on and off
// draw the same program variants (no constant becomes a parameter).
int add_stone(SceneBuilder& builder, Scene& scene) {
    Material stone;
    stone.name = "stone";
    Slot* slots[4] = {&stone.diffuse, &stone.normal, &stone.height, &stone.gloss};
    const char* maps[4] = {"diffuse", "normal", "height", "gloss"};
    Diagnostics diag;
    for (int k = 0; k < 4; ++k) {
        const std::string path =
            source_path(std::string("content/textures/stone_") + maps[k] + ".png");
        const int index = builder.add_texture(path);
        scene.textures[std::size_t(index)].image = load_image(path, "<test>", "", diag);
        slots[k]->kind = Slot::Kind::Texture;
        slots[k]->texture = index;
    }
    EXPECT_TRUE(diag.empty());
    stone.specular_power = 16.0f;
    return builder.add_material(stone);
}

// The whole floor seen from 9.5 m straight above, -z up the image, and one light
// of radius 1.5 m, 0.45 m above it near its far edge: its sphere meets the last
// strips, the last cluster among them, and just meets the strip z in
// [-2.1875, -1.875] (its near edge 1.36 m from the light, where the light is 0.18
// of its full strength: a reach 10% short misses that strip).
Scene strips_scene() {
    Scene scene;
    scene.ambient = glm::vec3(0.05f);
    scene.camera.position = {0.0, 9.5, 0.0};
    scene.camera.target = {0.0, 0.0, 0.0};
    scene.camera.up = {0.0, 0.0, -1.0};
    SceneBuilder builder(scene);
    content::PolyMesh floor;
    content::add_grid(floor, {-kHalf, 0, kHalf}, {2 * kHalf, 0, 0}, {0, 0, -2 * kHalf}, kCells,
                      kCells, {0, 0}, {kHalf, 0}, {0, kHalf});
    Object o;
    o.name = "floor";
    o.mesh = builder.add_mesh("<strips>", content::to_mesh(floor));
    o.material = add_stone(builder, scene);
    builder.add_object(o);
    Light lamp;
    lamp.name = "lamp";
    lamp.position = {0.8, 0.45, -3.47};
    lamp.radius = 1.5;
    lamp.intensity = 2.0;
    builder.add_light(lamp);
    builder.finish();
    return scene;
}

// Economy on and off draw the same triangles with the same programs, in the same
// order but for the culled ones, which add nothing: the images may differ only by
// the rounding of the blend order, at most one level, and nowhere by more. A light
// culled from a strip it reaches loses its rim there: 0.19 of its light at 0.9 of
// its radius, tens of levels.
constexpr int max_difference = 1;
constexpr double max_fraction_over_1 = 0.0;

struct Counted {
    Picture picture;
    LightStats light;
};

// Light volumes off: they cut the attenuation texture's glow past the radius,
// which --no-economy draws (economy_bounds_gl_test's LightVolumesCutOnlyPastTheRadius).
Counted render_strips(const Scene& scene, Quality quality, bool economy) {
    RenderSettings settings;
    settings.quality = quality;
    settings.economy = economy;
    settings.light_volumes = RenderSettings::LightVolumes::Off;
    FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    FrameStats stats;
    Counted run;
    run.picture = render_frame(scene, settings, view, {}, &stats);
    run.light = stats.lights.at(0);
    return run;
}

TEST(EconomyClusters, ALightOverPartOfManyClustersLightsTheSameInEveryTier) {
    const Scene scene = strips_scene();
    const std::uint64_t triangles = scene.meshes.at(0).triangle_count();
    ASSERT_EQ(triangles, std::uint64_t(2 * kCells * kCells));
    ASSERT_GE(triangles / cluster_triangles, 32u);
    for (Quality q : {Quality::Fast, Quality::Tutorial, Quality::Precise}) {
        SCOPED_TRACE(quality_name(q));
        const Counted on = render_strips(scene, q, true);
        const Counted off = render_strips(scene, q, false);
        // The case tests something: the light reaches several clusters, and the
        // economy culls most of the rest.
        EXPECT_EQ(off.light.triangles, triangles);
        EXPECT_GE(on.light.triangles, 6u * cluster_triangles);
        EXPECT_LE(on.light.triangles, triangles / 2);
        const Difference d = compare(on.picture, off.picture, 1);
        std::printf("strips %-8s economy %llu of %llu triangles: max %d, %.4f%% over 1 level\n",
                    quality_name(q), static_cast<unsigned long long>(on.light.triangles),
                    static_cast<unsigned long long>(triangles), d.max, 100.0 * d.fraction_over);
        EXPECT_LE(d.max, max_difference);
        EXPECT_LE(d.fraction_over, max_fraction_over_1);
        if (d.max > max_difference) {
            save(on.picture, std::string("economy_strips_") + quality_name(q) + "_on");
            save(difference_image(on.picture, off.picture),
                 std::string("economy_strips_") + quality_name(q) + "_diff");
        }
    }
}

} // namespace
} // namespace lanterne::test

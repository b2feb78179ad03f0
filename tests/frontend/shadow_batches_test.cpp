// Deep shadows planned without GL (issue 19, class 3): a light whose volumes fit the
// stencil's 7-bit count is planned exactly as before (one batch, no fold, each
// caster's whole volume, vertex for vertex); deeper ones are counted in batches of at
// most 63 layers with a fold between them, a mesh of many shells split into volumes
// that fit, and what cannot be split is reported.
#include "frontend/plan.h"
#include "geometry/volume.h"
#include "io/io.h"
#include "scene/state.h"
#include "support/plate_stack.h"

#include <gtest/gtest.h>

#include <numeric>

using namespace lanterne;
using test::PlateLight;
using test::Plates;

namespace {

constexpr int kWidth = 256, kHeight = 192;

FramePlan plan_of(const Scene& scene, const CullData& cull, double time = 0.0,
                  const RenderSettings& settings = {}) {
    const FrameView view{camera_at(scene.camera, time), kWidth, kHeight, time};
    return plan_frame(scene, cull, settings, view, {});
}

// The pass's volumes are each its caster's whole volume, as append_shadow_volume
// builds it: what the plan held before deep shadows were batched.
void expect_whole_volumes(const Scene& scene, const CullData& cull, const FramePlan& plan,
                          const LightPass& pass) {
    for (const ShadowVolumeDraw& v : pass.shadow_volumes) {
        SCOPED_TRACE(scene.objects[std::size_t(v.object)].name);
        const int adjacency = cull.objects[std::size_t(v.object)].adjacency;
        const Mesh& mesh = scene.meshes[std::size_t(scene.objects[std::size_t(v.object)].mesh)];
        std::vector<glm::vec4> whole;
        const ShadowVolumeCounts counts =
            append_shadow_volume(cull.adjacency[std::size_t(adjacency)], mesh,
                                 glm::vec4(v.object_light), v.depth_fail, whole);
        ASSERT_EQ(v.count, whole.size());
        EXPECT_EQ(v.cap_vertices, 3 * counts.cap_triangles);
        EXPECT_TRUE(std::equal(whole.begin(), whole.end(),
                               plan.shadow_vertices.begin() + std::ptrdiff_t(v.first)));
    }
}

void expect_one_batch(const LightPass& pass) {
    EXPECT_TRUE(pass.shadow_folds.empty());
    EXPECT_EQ(pass.shadow_count_bits, stencil_bits::count);
    EXPECT_TRUE(pass.shadow_overflows.empty());
}

// Every batch (the volumes between two folds) holds at most max_batch_depth layers.
void expect_batches_fit(const LightPass& pass) {
    EXPECT_EQ(pass.shadow_count_bits, stencil_bits::batch_count);
    std::size_t begin = 0;
    for (std::size_t b = 0; b <= pass.shadow_folds.size(); ++b) {
        const std::size_t end =
            b < pass.shadow_folds.size() ? pass.shadow_folds[b] : pass.shadow_volumes.size();
        ASSERT_LT(begin, end);
        std::uint32_t depth = 0;
        for (std::size_t i = begin; i < end; ++i)
            depth += pass.shadow_volumes[i].depth;
        EXPECT_LE(depth, max_batch_depth) << "batch " << b;
        begin = end;
    }
}

TEST(ShadowBatches, ExampleScenesAreOneBatchAsBefore) {
    for (const char* file : {"configs/doorway.json", "configs/spot.json"}) {
        SCOPED_TRACE(file);
        Diagnostics diag;
        const Scene scene = load_scene(std::string(LANTERNE_SOURCE_DIR) + "/" + file, diag);
        ASSERT_TRUE(diag.empty()) << diag.to_string();
        const CullData cull = build_cull_data(scene);
        for (double time : {0.0, 1.0, 2.0, 3.5}) {
            const FramePlan plan = plan_of(scene, cull, time);
            int volumes = 0;
            for (const LightPass& pass : plan.lights) {
                expect_one_batch(pass);
                expect_whole_volumes(scene, cull, plan, pass);
                volumes += int(pass.shadow_volumes.size());
            }
            EXPECT_GT(volumes, 0);
        }
    }
}

TEST(ShadowBatches, UpTo127PlatesAreOneBatch) {
    for (Plates kind : {Plates::Objects, Plates::OneMesh})
        for (int n : {1, 126, 127}) {
            SCOPED_TRACE(testing::Message()
                         << n << (kind == Plates::OneMesh ? " in one mesh" : ""));
            const Scene scene = test::plate_stack(n, kind);
            const CullData cull = build_cull_data(scene);
            const FramePlan plan = plan_of(scene, cull);
            const LightPass& pass = plan.lights.at(0);
            expect_one_batch(pass);
            expect_whole_volumes(scene, cull, plan, pass);
            EXPECT_EQ(pass.shadow_volumes.size(), kind == Plates::OneMesh ? 1u : std::size_t(n));
        }
}

TEST(ShadowBatches, DeeperStacksAreCountedInBatchesOf63) {
    for (PlateLight light : {PlateLight::Point, PlateLight::Directional})
        for (Plates kind : {Plates::Objects, Plates::OneMesh})
            for (int n : {128, 129, 189, 190, 255, 256}) {
                SCOPED_TRACE(testing::Message()
                             << n << (kind == Plates::OneMesh ? " in one mesh" : "")
                             << (light == PlateLight::Directional ? ", directional" : ""));
                const Scene scene = test::plate_stack(n, kind, light);
                const CullData cull = build_cull_data(scene);
                const FramePlan plan = plan_of(scene, cull);
                const LightPass& pass = plan.lights.at(0);
                expect_batches_fit(pass);
                EXPECT_TRUE(pass.shadow_overflows.empty());
                // Each plate is a layer: n / 63 batches, rounded up (one mesh: one volume
                // per batch, of its shells).
                const std::size_t batches = std::size_t((n + 62) / 63);
                EXPECT_EQ(pass.shadow_folds.size(), batches - 1);
                EXPECT_EQ(pass.shadow_volumes.size(),
                          kind == Plates::OneMesh ? batches : std::size_t(n));
                const std::uint32_t depth = std::accumulate(
                    pass.shadow_volumes.begin(), pass.shadow_volumes.end(), 0u,
                    [](std::uint32_t sum, const ShadowVolumeDraw& v) { return sum + v.depth; });
                EXPECT_EQ(depth, std::uint32_t(n));
            }
}

TEST(ShadowBatches, ASplitMeshDrawsTheVerticesOfItsWholeVolume) {
    // Each shell's caps and sides, the caps of a batch's shells first: the same
    // triangles as the whole mesh's volume, only grouped.
    const Scene scene = test::plate_stack(200, Plates::OneMesh);
    const CullData cull = build_cull_data(scene);
    const FramePlan plan = plan_of(scene, cull);
    const LightPass& pass = plan.lights.at(0);
    ASSERT_EQ(pass.shadow_volumes.size(), 4u);
    std::vector<glm::vec4> whole;
    const ShadowVolumeDraw& first = pass.shadow_volumes[0];
    const ShadowVolumeCounts counts =
        append_shadow_volume(cull.adjacency.at(0), scene.meshes.at(1),
                             glm::vec4(first.object_light), first.depth_fail, whole);
    std::uint32_t vertices = 0, caps = 0;
    for (const ShadowVolumeDraw& v : pass.shadow_volumes) {
        EXPECT_EQ(v.object, first.object);
        EXPECT_EQ(v.depth_fail, first.depth_fail);
        vertices += v.count;
        caps += v.cap_vertices;
    }
    EXPECT_EQ(vertices, whole.size());
    EXPECT_EQ(caps, 3 * counts.cap_triangles);
    EXPECT_EQ(plan.shadow_vertices.size(), whole.size());
}

TEST(ShadowBatches, TheEconomyOffIsBatchedToo) {
    // Every volume depth-fail, with caps.
    const Scene scene = test::plate_stack(130, Plates::OneMesh);
    RenderSettings settings;
    settings.economy = false;
    const FramePlan plan = plan_of(scene, build_cull_data(scene), 0.0, settings);
    const LightPass& pass = plan.lights.at(0);
    expect_batches_fit(pass);
    EXPECT_EQ(pass.shadow_folds.size(), 2u);
    for (const ShadowVolumeDraw& v : pass.shadow_volumes)
        EXPECT_TRUE(v.depth_fail);
}

TEST(ShadowBatches, AShellTooDeepToSplitIsReported) {
    const Scene scene = test::pleated_sheet(140);
    const CullData cull = build_cull_data(scene);
    const FramePlan plan = plan_of(scene, cull);
    const LightPass& pass = plan.lights.at(0);
    ASSERT_EQ(pass.shadow_overflows.size(), 1u);
    EXPECT_EQ(scene.objects[std::size_t(pass.shadow_overflows[0].object)].name, "pleats");
    EXPECT_GE(pass.shadow_overflows[0].depth, 140u);
    // Said at the object's place in the scene, naming the light and what to change.
    FrameStats stats;
    stats.lights.resize(1);
    stats.lights[0].name = "lamp";
    stats.lights[0].shadow_overflows = pass.shadow_overflows;
    Diagnostics diag;
    shadow_overflow_warnings(scene, stats, diag);
    ASSERT_EQ(diag.warnings().size(), 1u);
    const std::string w = diag.warnings()[0].to_string();
    EXPECT_NE(w.find("/objects/1"), std::string::npos) << w;
    EXPECT_NE(w.find("light \"lamp\""), std::string::npos) << w;
    EXPECT_NE(w.find("\"pleats\""), std::string::npos) << w;
    EXPECT_NE(w.find("separate parts"), std::string::npos) << w;
    // 20 pleats fit one batch: nothing to say.
    const Scene shallow = test::pleated_sheet(20);
    EXPECT_TRUE(plan_of(shallow, build_cull_data(shallow)).lights.at(0).shadow_overflows.empty());
}

} // namespace

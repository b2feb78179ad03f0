// A light exactly on a caster (issue 19, class 1): on a vertex, on an edge, inside a
// face of a 1 m box on a floor, a spot on a vertex, a point light on a corner of a
// one-sided square (a sheet), and a light on a vertex of a turned, stretched box, where
// the light lands on the vertex only to within world-to-object rounding. Each in every
// tier against the reference; then the pipeline's image against the same light moved
// 1e-4 m off the surface, which casts the shadow the one on it must cast (the limit of
// lights approaching from outside; see geometry/contact.h).
#include "support/gl_support.h"
#include "support/spot_edges.h"

#include "reference/reference.h"
#include "renderer/renderer.h"
#include "scene/state.h"

#include <cstdio>
#include <functional>

namespace lanterne::test {
namespace {

constexpr int W = 256, H = 192;

std::string stability(const std::string& name) {
    return data_path("stability/" + name);
}

// on_vertex.json with the box turned 30 degrees about Y and stretched, the light put on
// the world position of its corner (0.5, 0.5, 0.5) as double arithmetic gives it: the
// conversion back to the mesh's float space may put it a rounding inside the box.
Scene turned_box() {
    Scene scene = load(stability("on_vertex.json"));
    Object& box = scene.objects[1];
    box.rotation_deg = {0.0, 30.0, 0.0};
    box.scale = {1.5, 0.8, 1.2};
    box.position = {0.0, 0.4, 0.0};
    scene.lights[0].position = glm::dvec3(object_transform(box) * glm::dvec4(0.5, 0.5, 0.5, 1.0));
    return scene;
}

// The corner's outward diagonal, through the turned box's model.
glm::dvec3 turned_box_outward() {
    Scene scene = turned_box();
    return glm::dmat3(object_transform(scene.objects[1])) * glm::dvec3(1.0);
}

struct Case {
    const char* name;
    std::function<Scene()> make;
    // Off the surface, toward outside (normalized where used): the direction the
    // same light is moved 1e-4 m along for the invariance.
    std::function<glm::dvec3()> outward;
    // Lowest PSNR (dB) each tier may reach: fast, tutorial, precise. Each about
    // 3 dB under the value measured on llvmpipe (Mesa 22.3.6, x86-64), written
    // beside it with the value before the fix.
    double bound[3];
};

Case file_case(const char* name, const char* file, glm::dvec3 outward, double fast, double tutorial,
               double precise) {
    return {name,
            [file] { return load(stability(file)); },
            [outward] { return outward; },
            {fast, tutorial, precise}};
}

const Case cases[] = {
    // Before: 19.50 dB in every tier, the quarter of the floor that holds the shadow
    // lit and the rest shadowed. Measured: 57.84 / 59.18 / 61.18 (base 37.38 / 59.19 /
    // 61.18: the fast tier lit the box's faces per vertex before issue 22, worse 1e-4 m
    // off them; now 59.00).
    file_case("on_vertex", "on_vertex.json", {1, 1, 1}, 54.5, 56.0, 58.0),
    // Before: 21.76 dB in every tier. Measured: 58.98 / 60.15 / 61.58.
    file_case("on_edge", "on_edge.json", {1, 1, 0}, 55.5, 57.0, 58.5),
    // Before: 24.07 dB in every tier. Measured: 59.34 / 60.04 / 61.59.
    file_case("on_face", "on_face.json", {1, 0, 0}, 56.0, 57.0, 58.5),
    // Before: 22.45 dB in every tier. Measured: 60.73 / 61.57 / 62.07.
    file_case("spot_on_vertex", "spot_on_vertex.json", {1, 1, 1}, 57.5, 58.5, 59.0),
    // A sheet has no outside: the light is taken to its front (see contact.h). Before:
    // 65.26 / 65.80 / 67.97 dB, against a reference that left 27138 of the 49152
    // pixels out. Measured: 57.84 / 59.18 / 61.18, 400 left out.
    file_case("sheet_on_vertex", "sheet_on_vertex.json", {0, 1, 0}, 54.5, 56.0, 58.0),
    // Before: 21.50 dB in every tier. Measured: 43.57 / 59.18 / 61.25 (base 39.09 in
    // the fast tier: the stretched box's faces lit per vertex; 59.10 since issue 22).
    {"turned_box_vertex", turned_box, turned_box_outward, {56.0, 56.0, 58.0}},
};

// The same scene with its light (and a spot's target, so that its axis stays) moved
// `distance` along the case's outward direction.
Scene moved_off(const Case& c, double distance) {
    Scene scene = c.make();
    const glm::dvec3 offset = glm::normalize(c.outward()) * distance;
    scene.lights[0].position += offset;
    scene.lights[0].target += offset;
    return scene;
}

const Quality all_tiers[] = {Quality::Fast, Quality::Tutorial, Quality::Precise};

void PrintTo(const Case& c, std::ostream* out) {
    *out << c.name;
}

class LightOnCaster : public ::testing::TestWithParam<Case> {};

ErrorReport against_reference(const Scene& scene, Quality quality,
                              const ReferenceImage& reference) {
    const FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    const RenderSettings settings = tier(quality);
    // NaN and Inf are counted on a float render of the same frame (the 8-bit one cannot
    // hold them), and in the reference, by the comparison.
    const std::vector<float> unclamped = render_frame_float(scene, settings, view);
    const Picture frame = render_frame(scene, settings, view);
    return compare_with_reference(frame.rgba, unclamped, reference);
}

TEST_P(LightOnCaster, EveryTierMatchesTheReference) {
    const Case& c = GetParam();
    const Scene scene = c.make();
    // The clean base: the same light 1e-4 m off the caster.
    const Scene base = moved_off(c, 1e-4);
    const CameraState camera = camera_at(scene.camera, 0.0);
    const ReferenceImage reference = render_reference(scene, camera, 0.0, W, H);
    const ReferenceImage base_reference = render_reference(base, camera, 0.0, W, H);
    for (int t = 0; t < 3; ++t) {
        SCOPED_TRACE(quality_name(all_tiers[t]));
        const ErrorReport e = against_reference(scene, all_tiers[t], reference);
        const ErrorReport b = against_reference(base, all_tiers[t], base_reference);
        std::printf("%-18s %-8s %6.2f dB (bound %.1f; base %6.2f dB), %zu black mismatches, "
                    "%zu shadow-boundary pixels (base %zu)\n",
                    c.name, quality_name(all_tiers[t]), e.psnr, c.bound[t], b.psnr,
                    e.black_mismatch_pixels, e.shadow_boundary_pixels, b.shadow_boundary_pixels);
        EXPECT_EQ(e.nan_count + e.inf_count, 0u) << "the frame";
        EXPECT_TRUE(e.valid()) << e.invalid_reason;
        EXPECT_EQ(e.reference_nan_count + e.reference_inf_count, 0u);
        EXPECT_EQ(e.black_mismatch_pixels, 0u);
        EXPECT_TRUE(within_bounds(e, c.bound[t])) << e.psnr;
        // The measure: within 8 dB of the clean base.
        EXPECT_GE(e.psnr, b.psnr - 8.0);
        // A comparison that leaves most of the image out compares nothing: the shadow's
        // edges are lines, under 1% of these images (the reference once flagged 55% for
        // the sheet, every ray ending on the edges that met at the light).
        EXPECT_LT(e.shadow_boundary_pixels, std::size_t(W) * H / 20);
    }
}

// The light on the caster against the same light 1e-4 m off it, outward: the pipeline
// draws the same image but for the pixels along the shadow's edges, which the move
// shifts (the reference's shadow-boundary pixels of either light, left out), and for a
// spot the pixels it shifts across its pyramid's edge.
TEST_P(LightOnCaster, OnTheSurfaceCastsWhatJustOutsideCasts) {
    const Case& c = GetParam();
    const Scene on = c.make(), off = moved_off(c, 1e-4);
    const FrameView view{camera_at(on.camera, 0.0), W, H, 0.0};
    const ReferenceImage on_reference = render_reference(on, view.camera, 0.0, W, H);
    const ReferenceImage off_reference = render_reference(off, view.camera, 0.0, W, H);
    const std::vector<bool> spot_edge = spot_edge_moved(on, off, W, H);
    for (Quality q : all_tiers) {
        SCOPED_TRACE(quality_name(q));
        std::vector<bool> keep(std::size_t(W) * H);
        for (std::size_t i = 0; i < keep.size(); ++i)
            keep[i] = !on_reference.shadow_boundary[i] && !off_reference.shadow_boundary[i] &&
                      !spot_edge[i];
        const Picture a = render_frame(on, tier(q), view), b = render_frame(off, tier(q), view);
        // Two levels: the move changes the light's vectors by 1e-4 m, a hundredth of a
        // level, which float rounding may carry across a level boundary.
        const Difference d = compare(a, b, 2, &keep);
        std::printf("%-18s %-8s on against off: %.4f%% of pixels beyond 2 levels, %zu "
                    "differing, max %d\n",
                    c.name, quality_name(q), 100.0 * d.fraction_over, d.pixels_changed, d.max);
        EXPECT_EQ(d.fraction_over, 0.0) << d.pixels_changed << " pixels differ, max " << d.max;
        if (d.fraction_over > 0.0) {
            save(a, std::string("shadow_edges_on_") + c.name + "_" + quality_name(q));
            save(b, std::string("shadow_edges_off_") + c.name + "_" + quality_name(q));
        }
    }
}

// The economy builds the closed box's volume depth-pass without caps where the near
// plane is clear of it, and culls by the light's reach around the moved point: the
// same image as every volume depth-fail with caps.
TEST_P(LightOnCaster, TheEconomyIsInvisible) {
    const Case& c = GetParam();
    const Scene scene = c.make();
    const FrameView view{camera_at(scene.camera, 0.0), W, H, 0.0};
    for (Quality q : all_tiers) {
        SCOPED_TRACE(quality_name(q));
        RenderSettings off = tier(q);
        off.economy = false;
        const Picture a = render_frame(scene, tier(q), view), b = render_frame(scene, off, view);
        // One level: the two draw the same triangles in another order and with other
        // programs (see Shadows.DepthFailAndDepthPassDrawTheSameImage).
        EXPECT_EQ(compare(a, b, 1).fraction_over, 0.0);
    }
}

INSTANTIATE_TEST_SUITE_P(ShadowEdges, LightOnCaster, ::testing::ValuesIn(cases),
                         [](const ::testing::TestParamInfo<Case>& info) {
                             return std::string(info.param.name);
                         });

} // namespace
} // namespace lanterne::test

// The reference with a light exactly on a caster (issue 19, class 1): on a vertex, an
// edge or a face of a 1 m box, a spot on a vertex, a light on a corner of a one-sided
// square (tests/data/stability/). What it must draw is what the same light just off the
// surface draws (the limit from outside, geometry/contact.h): the same colors off the
// shadow's edges (and, for the spot, off the pixels the move carries across its
// pyramid's edge), and those edges left out of comparisons as they are for the light
// just off. From the light itself, every face of the box holding it or turned from it,
// no edge was a silhouette and no pixel along the shadow's edges was left out.
#include "io/io.h"
#include "reference/reference.h"
#include "scene/state.h"
#include "support/spot_edges.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace lanterne;

namespace {

constexpr int kWidth = 128, kHeight = 96;

Scene load_stability(const std::string& name) {
    Diagnostics diag;
    Scene scene = load_scene(std::string(LANTERNE_TEST_DATA) + "/stability/" + name, diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    return scene;
}

ReferenceImage render(const Scene& scene) {
    ReferenceOptions options;
    options.threads = 2;
    return render_reference(scene, camera_at(scene.camera, 0.0), 0.0, kWidth, kHeight, options);
}

void expect_as_just_off(const std::string& file, const glm::dvec3& outward) {
    SCOPED_TRACE(file);
    const Scene on = load_stability(file);
    Scene off = on;
    off.lights[0].position += glm::normalize(outward) * 1e-4;
    off.lights[0].target += glm::normalize(outward) * 1e-4;
    const ReferenceImage a = render(on), b = render(off);
    const std::vector<bool> spot_edge = test::spot_edge_moved(on, off, kWidth, kHeight);
    std::size_t boundary_a = 0, boundary_b = 0, both = 0, differing = 0;
    double largest = 0.0;
    for (std::size_t i = 0; i < a.shadow_boundary.size(); ++i) {
        // The shadow's edges on the floor (object 0). On the caster, the faces that hold
        // the light get none of it on the surface and a grazing 1e-4 of it off: the
        // boundary test runs only where light arrives, so their flags may differ.
        if (a.object[i] == 0 && b.object[i] == 0) {
            boundary_a += a.shadow_boundary[i] != 0;
            boundary_b += b.shadow_boundary[i] != 0;
            both += a.shadow_boundary[i] && b.shadow_boundary[i];
        }
        if (a.shadow_boundary[i] || b.shadow_boundary[i] || spot_edge[i])
            continue;
        for (int c = 0; c < 3; ++c) {
            const double d = std::abs(a.rgb[3 * i + c] - b.rgb[3 * i + c]);
            largest = std::max(largest, d);
            // 1e-3: the move changes the light's distance and angle by 1e-4 m over
            // meters, a relative 1e-4 of a value at most 1.
            differing += d > 1e-3;
        }
    }
    EXPECT_EQ(differing, 0u) << "largest difference " << largest;
    // The shadow's edges are there, and they are the same pixels but for the few the
    // move shifts across the band's border (a tenth: the band is 3 pixels wide).
    // (On the floor at this size: 38 for the spot, whose pyramid holds a part of the
    // shadow, 200 to 300 for the others.)
    EXPECT_GT(boundary_b, 20u);
    EXPECT_GE(double(both), 0.9 * double(boundary_b)) << boundary_a << " against " << boundary_b;
    EXPECT_GE(double(both), 0.9 * double(boundary_a)) << boundary_a << " against " << boundary_b;
}

TEST(ReferenceLightOnCaster, OnAVertexAnEdgeOrAFaceItDrawsWhatJustOffDraws) {
    expect_as_just_off("on_vertex.json", {1, 1, 1});
    expect_as_just_off("on_edge.json", {1, 1, 0});
    expect_as_just_off("on_face.json", {1, 0, 0});
    expect_as_just_off("spot_on_vertex.json", {1, 1, 1});
}

TEST(ReferenceLightOnCaster, OnASheetsCornerItDrawsWhatJustInFrontDraws) {
    expect_as_just_off("sheet_on_vertex.json", {0, 1, 0});
}

} // namespace

// A light exactly on a caster (issue 19, class 1), without a GL context: the shadow
// volume the front end plans for a light on a vertex, an edge or a face of a 1 m box
// (tests/data/stability/on_*.json: the box spans [-0.5, 0.5] x [0, 1] x [-0.5, 0.5]),
// a spot on a vertex and a light on a corner of a one-sided square, is closed and holds
// the shadow that lights approaching from outside cast: its winding number, the count
// the stencil keeps, is 1 at floor points in that shadow and 0 elsewhere. Built on the
// light itself, a vertex at the light extruded to (0, 0, 0, 0) and faces edge-on to it
// left holes, and the counts came out 0 in the shadow or 1 outside it.
#include "frontend/plan.h"
#include "io/io.h"
#include "scene/state.h"
#include "support/winding.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace lanterne;

namespace {

Scene load_stability(const std::string& name) {
    Diagnostics diag;
    Scene scene = load_scene(std::string(LANTERNE_TEST_DATA) + "/stability/" + name, diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    return scene;
}

// Without the economy every volume is depth-fail, with both caps: closed.
FramePlan plan_of(const Scene& scene) {
    RenderSettings settings = settings_of(scene);
    settings.economy = false;
    FrameView view;
    view.camera = camera_at(scene.camera, 0.0);
    view.width = 128;
    view.height = 96;
    return plan_frame(scene, build_cull_data(scene), settings, view, {});
}

// The winding number of the caster's volume around world point `p` (support/winding.h),
// in the caster's space, from the light in float, as the vertex program gets it.
double winding(const Scene& scene, const FramePlan& plan, const glm::dvec3& p) {
    const ShadowVolumeDraw& v = plan.lights.at(0).shadow_volumes.at(0);
    const glm::dmat4 model = object_transform(scene.objects[std::size_t(v.object)]);
    const glm::dvec3 local = glm::dvec3(glm::inverse(model) * glm::dvec4(p, 1.0));
    const std::vector<glm::vec4> volume(plan.shadow_vertices.begin() + v.first,
                                        plan.shadow_vertices.begin() + v.first + v.count);
    return test::volume_winding(volume, glm::dvec3(glm::vec3(v.object_light)), local);
}

struct Probe {
    glm::dvec3 point;
    double count; // the limit's: 1 in the shadow
};

void expect_counts(const std::string& file, const std::vector<Probe>& probes) {
    SCOPED_TRACE(file);
    const Scene scene = load_stability(file);
    const FramePlan plan = plan_of(scene);
    ASSERT_EQ(plan.lights.at(0).shadow_volumes.size(), 1u);
    // The vertex program extrudes a w = 0 vertex to (p - light, 0), in float: at the
    // light, that is (0, 0, 0, 0), no point at all, and the GPU draws its triangles as
    // it likes. The winding numbers below cannot see it (their far copy of it is the
    // light, a point): count them.
    const ShadowVolumeDraw& v = plan.lights[0].shadow_volumes[0];
    const glm::vec3 light(v.object_light);
    int at_light = 0;
    for (std::uint32_t k = v.first; k < v.first + v.count; ++k)
        at_light += plan.shadow_vertices[k].w == 0.0f &&
                    glm::vec3(plan.shadow_vertices[k]) - light == glm::vec3(0.0f);
    EXPECT_EQ(at_light, 0);
    for (const Probe& probe : probes) {
        SCOPED_TRACE(testing::Message()
                     << "at " << probe.point.x << ", " << probe.point.y << ", " << probe.point.z);
        // 1e-6: the sides extruded a billion times the box (support/winding.h), the
        // solid angles of a few dozen triangles summed in double.
        EXPECT_NEAR(winding(scene, plan, probe.point), probe.count, 1e-6);
    }
}

// Floor points 1 cm up, 2 to 3 m out (none inside the box: a closed caster's volume
// starts at its faces turned from the light, and its inside is not in it, whatever
// the light): the shadow's edges are the box's edges that do
// not meet the light, projected from it, and the planes through the light of the faces
// that hold it.
TEST(LightOnCaster, OnAVertexTheBoxShadowsTheQuarterBehindIt) {
    // (0.5, 1, 0.5): the shadow is where x < 0.5 and z < 0.5.
    const std::vector<Probe> probes = {
        {{-2, 0.01, -2}, 1.0}, {{0.3, 0.01, -3}, 1.0}, {{-3, 0.01, 0.3}, 1.0}, {{-2, 0.01, 2}, 0.0},
        {{2, 0.01, -2}, 0.0},  {{2, 0.01, 2}, 0.0},    {{0.5, 2, 0.5}, 0.0}};
    expect_counts("on_vertex.json", probes);
    expect_counts("spot_on_vertex.json", probes);
}

TEST(LightOnCaster, OnAnEdgeTheBoxShadowsTheHalfBeyondIt) {
    // (0.5, 1, 0.125) on the top edge along z: where x < 0.5, whatever z.
    expect_counts("on_edge.json", {{{-2, 0.01, 3}, 1.0},
                                   {{-2, 0.01, -3}, 1.0},
                                   {{0.45, 0.01, 2}, 1.0},
                                   {{2, 0.01, 0}, 0.0},
                                   {{2, 0.01, -3}, 0.0},
                                   {{0, 1.5, 0}, 0.0}});
}

TEST(LightOnCaster, OnAFaceTheBoxShadowsTheHalfSpaceBehindIt) {
    // (0.5, 0.625, 0.125) inside the +x face: where x < 0.5, at any height.
    expect_counts("on_face.json", {{{-2, 0.01, 3}, 1.0},
                                   {{-3, 0.01, -3}, 1.0},
                                   {{-1, 3, 0}, 1.0},
                                   {{3, 0.01, 0}, 0.0},
                                   {{1, 3, 0}, 0.0}});
}

TEST(LightOnCaster, OnASheetsCornerTheSheetShadowsFromItsFront) {
    // The square faces up at y = 1; from above its corner (0.5, 1, 0.5) it hides the
    // quarter below where x < 0.5 and z < 0.5 (from below, it would hide the one above).
    expect_counts("sheet_on_vertex.json", {{{-2, 0.01, -2}, 1.0},
                                           {{0.3, 0.01, -3}, 1.0},
                                           {{2, 0.01, -2}, 0.0},
                                           {{-2, 0.01, 2}, 0.0},
                                           {{-2, 2, -2}, 0.0}});
}

TEST(LightOnCaster, ALightOffEveryCasterIsNotMoved) {
    // 0.1 m over the box's top: the volume is extruded from the light itself.
    Scene scene = load_stability("on_vertex.json");
    scene.lights[0].position = {0.25, 1.1, 0.125};
    const FramePlan plan = plan_of(scene);
    ASSERT_EQ(plan.lights[0].shadow_volumes.size(), 1u);
    const glm::dvec4 expected = glm::inverse(object_transform(scene.objects[1])) *
                                glm::dvec4(scene.lights[0].position, 1.0);
    EXPECT_EQ(plan.lights[0].shadow_volumes[0].object_light, expected);
}

} // namespace

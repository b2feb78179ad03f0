// Shadow volumes: closed and facing out whatever the mesh (closed, open, folded), and
// holding exactly the points the mesh hides from the light. Points at infinity are
// brought to a finite distance along the same direction, which keeps the surface
// closed, so the winding number (the count the stencil test keeps) can be computed.
#include "content/content.h"
#include "geometry/volume.h"

#include "support/quad_mesh.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <cmath>
#include <map>
#include <tuple>

using namespace lanterne;
using lanterne::test::mesh_of;

namespace {

// A unit square in the z = 0 plane facing +Z.
Mesh square() {
    return mesh_of({{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0}},
                   {0, 1, 2, 0, 2, 3});
}

struct Volume {
    std::vector<glm::dvec3> points; // three per triangle, extruded to a finite distance
    ShadowVolumeCounts counts;
};

Volume volume_of(const Mesh& mesh, const glm::vec3& light, bool caps = true,
                 double extrusion = 1000.0) {
    std::vector<glm::vec4> raw;
    Volume v;
    v.counts = append_shadow_volume(build_edge_adjacency(mesh), mesh, light, caps, raw);
    for (const glm::vec4& p : raw) {
        glm::dvec3 q(p);
        // What the vertex program does, with a finite far point.
        if (p.w == 0.0f)
            q = glm::dvec3(light) + (q - glm::dvec3(light)) * extrusion;
        v.points.push_back(q);
    }
    return v;
}

// Every directed edge is matched by its reverse as often: a closed, consistently
// oriented surface.
bool closed(const Volume& v) {
    using Key = std::tuple<double, double, double, double, double, double>;
    std::map<Key, int> balance;
    auto key = [](const glm::dvec3& a, const glm::dvec3& b) {
        return Key(a.x, a.y, a.z, b.x, b.y, b.z);
    };
    for (std::size_t t = 0; t < v.points.size(); t += 3)
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 &a = v.points[t + k], &b = v.points[t + (k + 1) % 3];
            ++balance[key(a, b)];
            --balance[key(b, a)];
        }
    for (const auto& entry : balance)
        if (entry.second != 0)
            return false;
    return true;
}

// The winding number of the surface around `p`: the sum of the triangles' solid
// angles over 4 pi (Van Oosterom and Strackee). Faces out: +1 inside one volume.
double winding(const Volume& v, const glm::dvec3& p) {
    double total = 0.0;
    for (std::size_t t = 0; t < v.points.size(); t += 3) {
        const glm::dvec3 a = v.points[t] - p, b = v.points[t + 1] - p, c = v.points[t + 2] - p;
        const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
        const double numerator = glm::dot(a, glm::cross(b, c));
        const double denominator =
            la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
        total += 2.0 * std::atan2(numerator, denominator);
    }
    return total / (4.0 * 3.14159265358979323846);
}

} // namespace

TEST(ShadowVolume, ACubeCastsAClosedVolumeBehindItself) {
    const Mesh cube = content::to_mesh(content::cube(2)); // 8 triangles a face, seams split
    const glm::vec3 light(0, 5, 0);
    const Volume v = volume_of(cube, light);
    EXPECT_TRUE(closed(v));
    // Straight above, only the top faces the light (it is inside the column the
    // sides bound): the other five faces, 40 triangles, make each cap, and the
    // top's border, 8 segments, is the silhouette.
    EXPECT_EQ(v.counts.cap_triangles, 2u * 40u);
    EXPECT_EQ(v.counts.side_triangles, 2u * 8u);
    EXPECT_NEAR(winding(v, {0, -2, 0}), 1.0, 1e-9);    // under the cube: shadowed
    EXPECT_NEAR(winding(v, {0, -2, 0.45}), 1.0, 1e-9); // still inside the shadow's width
    EXPECT_NEAR(winding(v, {2, -2, 0}), 0.0, 1e-9);    // beside it
    EXPECT_NEAR(winding(v, {0, 2, 0}), 0.0, 1e-9);     // between the light and the cube
    // The lit top is outside its own volume: the light pass lights it.
    EXPECT_NEAR(winding(v, {0.1, 0.4999, 0.1}), 0.0, 1e-9);
}

TEST(ShadowVolume, ALightAtACornerSeesAHexagon) {
    const Mesh cube = content::to_mesh(content::cube(1));
    const glm::vec3 light(3, 4, 5);
    const Volume v = volume_of(cube, light);
    EXPECT_TRUE(closed(v));
    EXPECT_EQ(v.counts.side_triangles, 2u * 6u);
    const glm::dvec3 behind = -glm::normalize(glm::dvec3(light)) * 3.0;
    EXPECT_NEAR(winding(v, behind), 1.0, 1e-9);
    EXPECT_NEAR(winding(v, -behind), 0.0, 1e-9);
}

TEST(ShadowVolume, AnOpenSquareBlocksLightFromEitherSide) {
    for (float side : {1.0f, -1.0f}) {
        SCOPED_TRACE(side);
        const glm::vec3 light(0.1f, 0.2f, 4.0f * side);
        const Volume v = volume_of(square(), light);
        EXPECT_TRUE(closed(v));
        EXPECT_EQ(v.counts.cap_triangles, 4u);
        EXPECT_EQ(v.counts.side_triangles, 8u); // four open edges
        EXPECT_NEAR(winding(v, {0, 0, -2.0 * side}), 1.0, 1e-9);
        EXPECT_NEAR(winding(v, {0, 0, 2.0 * side}), 0.0, 1e-9);
        EXPECT_NEAR(winding(v, {3, 0, -2.0 * side}), 0.0, 1e-9);
    }
}

TEST(ShadowVolume, AFoldedSheetShadowsWithBothHalves) {
    // Two squares meeting along x = 0 at a sharp fold (a V opening up, wound
    // consistently): lit from the side, the light sees the front of one half and
    // the back of the other, and the fold is on the silhouette.
    const Mesh v_shape = mesh_of(
        {{-1, 1, -0.5f}, {0, 0, -0.5f}, {0, 0, 0.5f}, {-1, 1, 0.5f}, {1, 1, -0.5f}, {1, 1, 0.5f}},
        {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2});
    // Lit from the left, above both rims: the light sees the outside of the left
    // half and the inside of the right one, so the fold is on the silhouette.
    const glm::vec3 light(-6, 1.2f, 0);
    const Volume v = volume_of(v_shape, light);
    EXPECT_TRUE(closed(v));
    // The ray from the light to (3, -0.3) crosses both halves (at x = -0.24 and
    // 0.17); the one to (3, -0.9) passes below the fold; the one to (0.5, 0.55),
    // inside the V, crosses the left half only; the one to (3, 1.5) passes over both.
    EXPECT_NEAR(winding(v, {3, -0.3, 0}), 2.0, 1e-9);
    EXPECT_NEAR(winding(v, {3, -0.9, 0}), 0.0, 1e-9);
    EXPECT_NEAR(winding(v, {0.5, 0.55, 0}), 1.0, 1e-9);
    EXPECT_NEAR(winding(v, {3, 1.5, 0}), 0.0, 1e-9);
    EXPECT_NEAR(winding(v, {-3, 1.0, 0}), 0.0, 1e-9);
}

TEST(ShadowVolume, AnOpenBoxShadowsThroughBothWalls) {
    // The cube without its top face: a sheet, two walls thick between the light at
    // the side and the points beyond.
    Mesh cube = content::to_mesh(content::cube(1));
    Mesh open;
    open.vertices = cube.vertices;
    for (std::size_t t = 0; t < cube.triangle_count(); ++t) {
        bool top = true;
        for (int k = 0; k < 3; ++k)
            top = top && cube.vertices[cube.indices[3 * t + k]].position.y > 0.4f;
        if (!top)
            for (int k = 0; k < 3; ++k)
                open.indices.push_back(cube.indices[3 * t + k]);
    }
    const Volume v = volume_of(open, glm::vec3(5, 0, 0));
    ASSERT_EQ(volume_shape(build_edge_adjacency(open)), VolumeShape::Sheet);
    EXPECT_TRUE(closed(v));
    EXPECT_NEAR(winding(v, {-3, 0, 0}), 2.0, 1e-9); // behind both walls
    EXPECT_NEAR(winding(v, {0, 0, 0}), 1.0, 1e-9);  // inside, behind the near wall
    EXPECT_NEAR(winding(v, {3, 0, 0}), 0.0, 1e-9);
}

TEST(ShadowVolume, WithoutCapsOnlyTheSidesRemain) {
    const Mesh cube = content::to_mesh(content::cube(1));
    const Volume v = volume_of(cube, glm::vec3(0, 5, 0), false);
    EXPECT_EQ(v.counts.cap_triangles, 0u);
    EXPECT_EQ(v.counts.side_triangles, 8u);
    EXPECT_EQ(v.points.size(), 3u * 8u);
}

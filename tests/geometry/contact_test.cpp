// A light on a caster's surface moved off it (issue 19): where move_light_off_surface
// puts a light on a vertex, an edge or a face of a cube, of a concave solid and of a
// sheet; that every triangle it touched then faces it clearly (faces_light never
// decides a zero) and the shadow volume from there is closed and holds the shadow of a
// light just outside; and that lights off the surface stay where they are.
#include "content/content.h"
#include "geometry/contact.h"
#include "geometry/volume.h"
#include "support/winding.h"

#include "support/quad_mesh.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <cmath>
#include <vector>

using namespace lanterne;
using lanterne::test::mesh_of;

namespace {

// The unit cube centered at the origin, two triangles a face.
Mesh cube() {
    return content::to_mesh(content::cube(1));
}

// The light's signed distance from triangle t's plane, along its unit normal.
double plane_distance(const Mesh& mesh, std::size_t t, const glm::dvec3& light) {
    const glm::dvec3 p0(mesh.vertices[mesh.indices[3 * t]].position);
    const glm::dvec3 p1(mesh.vertices[mesh.indices[3 * t + 1]].position);
    const glm::dvec3 p2(mesh.vertices[mesh.indices[3 * t + 2]].position);
    return glm::dot(glm::normalize(glm::cross(p1 - p0, p2 - p0)), light - p0);
}

// Whether the triangle's closed surface holds `p` (to 1e-12): in its plane and inside
// its three edges.
bool on_triangle(const Mesh& mesh, std::size_t t, const glm::dvec3& p) {
    glm::dvec3 q[3];
    for (int k = 0; k < 3; ++k)
        q[k] = glm::dvec3(mesh.vertices[mesh.indices[3 * t + k]].position);
    const glm::dvec3 n = glm::cross(q[1] - q[0], q[2] - q[0]);
    if (std::abs(glm::dot(glm::normalize(n), p - q[0])) > 1e-12)
        return false;
    for (int k = 0; k < 3; ++k)
        if (glm::dot(glm::cross(q[(k + 1) % 3] - q[k], p - q[k]), n) < -1e-12)
            return false;
    return true;
}

// Moves `light` and checks what every move must give: moved by the step, every
// triangle that held it now facing it by more than the tolerance.
glm::dvec3 moved(const Mesh& mesh, const glm::dvec3& light) {
    glm::dvec3 out = light;
    EXPECT_TRUE(move_light_off_surface(mesh, out));
    const double scale = mesh_scale(mesh);
    const double distance = glm::length(out - light);
    EXPECT_GE(distance, kLightContactStep * scale * (1.0 - 1e-9));
    EXPECT_LE(distance, 1e-3 * scale);
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
        if (on_triangle(mesh, t, light)) {
            EXPECT_GT(plane_distance(mesh, t, out), kLightContactTolerance * scale) << t;
            EXPECT_TRUE(faces_light(build_edge_adjacency(mesh), mesh, t, glm::vec3(out))) << t;
        }
    return out;
}

glm::dvec3 direction(const glm::dvec3& from, const glm::dvec3& to) {
    return glm::normalize(to - from);
}

TEST(LightContact, OnAVertexAnEdgeOrAFaceOfACubeItMovesOutward) {
    const Mesh box = cube();
    // A vertex: out along the diagonal, where all three faces face it.
    const glm::dvec3 corner(0.5, 0.5, 0.5);
    EXPECT_NEAR(glm::dot(direction(corner, moved(box, corner)), glm::dvec3(1.0) / std::sqrt(3.0)),
                1.0, 1e-12);
    // An edge: out between its two faces.
    const glm::dvec3 edge(0.5, 0.5, 0.125);
    EXPECT_NEAR(glm::dot(direction(edge, moved(box, edge)), glm::dvec3(1, 1, 0) / std::sqrt(2.0)),
                1.0, 1e-12);
    // Inside a face and on the diagonal between its two triangles: along its normal.
    for (const glm::dvec3 face : {glm::dvec3(0.5, 0.125, 0.25), glm::dvec3(0.5, 0.0, 0.0)})
        EXPECT_NEAR(direction(face, moved(box, face)).x, 1.0, 1e-12);
}

TEST(LightContact, ALightARoundingInsideIsOnTheSurface) {
    // A light put on a vertex in world space lands a float rounding or two either side
    // of it in the mesh's space: inside too, it is on the surface, and moved out.
    const Mesh box = cube();
    const glm::dvec3 corner(0.5, 0.5, 0.5);
    for (double inside : {6e-8, 3e-7}) {
        const glm::dvec3 out = moved(box, corner - glm::dvec3(inside));
        EXPECT_GT(out.x, 0.5);
        EXPECT_GT(out.y, 0.5);
        EXPECT_GT(out.z, 0.5);
    }
}

TEST(LightContact, ALightOffTheSurfaceStays) {
    const Mesh box = cube();
    // Outside the box, inside it, 1e-4 off a face, in a face's plane but off the face,
    // and 1.5 tolerances off a face.
    const double tolerance = kLightContactTolerance * mesh_scale(box);
    for (const glm::dvec3 light :
         {glm::dvec3(3, 4, 5), glm::dvec3(0.1, 0.2, 0.3), glm::dvec3(0.5 + 1e-4, 0.2, 0.1),
          glm::dvec3(0.7, 0.5, 0.0), glm::dvec3(0.5 + 1.5 * tolerance, 0.2, 0.1)}) {
        glm::dvec3 out = light;
        EXPECT_FALSE(move_light_off_surface(box, out));
        EXPECT_EQ(out, light);
    }
}

TEST(LightContact, OnAConcaveEdgeItMovesIntoTheOpening) {
    // An L-shaped prism: [0, 2] x [0, 1] and [0, 1] x [1, 2] in x, y, from z = 0 to 1,
    // its faces counter-clockwise from outside. Its concave edge runs along z at (1, 1).
    const std::vector<glm::vec3> outline = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0},
                                            {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
    std::vector<glm::vec3> positions;
    for (const glm::vec3& p : outline)
        positions.push_back(p);
    for (const glm::vec3& p : outline)
        positions.push_back(p + glm::vec3(0, 0, 1));
    std::vector<std::uint32_t> indices;
    // The ends, as fans from the concave corner (3) over the convex outline.
    const std::uint32_t fan[][3] = {{3, 4, 5}, {3, 5, 0}, {3, 0, 1}, {3, 1, 2}};
    for (const auto& f : fan) {
        indices.insert(indices.end(), {f[0], f[2], f[1]});             // z = 0, facing -z
        indices.insert(indices.end(), {f[0] + 6, f[1] + 6, f[2] + 6}); // z = 1, facing +z
    }
    for (std::uint32_t k = 0; k < 6; ++k) { // the walls, outward
        const std::uint32_t a = k, b = (k + 1) % 6;
        indices.insert(indices.end(), {a, b, b + 6, a, b + 6, a + 6});
    }
    const Mesh l_shape = mesh_of(positions, indices);
    ASSERT_EQ(volume_shape(build_edge_adjacency(l_shape)), VolumeShape::Closed);
    const glm::dvec3 edge(1.0, 1.0, 0.5);
    const glm::dvec3 u = direction(edge, moved(l_shape, edge));
    EXPECT_NEAR(glm::dot(u, glm::dvec3(1, 1, 0) / std::sqrt(2.0)), 1.0, 1e-12);
}

TEST(LightContact, AtABladesTipItFindsTheSideAllItsFacesShare) {
    // Three triangles meeting at the origin whose normals all lean 0.05 toward +z but
    // nearly cancel across x: their sum points to -x, which the first faces from
    // behind; only a direction near +z faces all three.
    const glm::dvec3 normals[] = {{1, 0, 0.05}, {-1, 0.2, 0.05}, {-1, -0.2, 0.05}};
    std::vector<glm::vec3> positions = {{0, 0, 0}};
    std::vector<std::uint32_t> indices;
    for (const glm::dvec3& normal : normals) {
        const glm::dvec3 n = glm::normalize(normal);
        const glm::dvec3 b = glm::normalize(glm::cross(n, glm::dvec3(0, 1, 0)));
        const glm::dvec3 c = glm::cross(n, b); // b x c = n: counter-clockwise about n
        const std::uint32_t first = std::uint32_t(positions.size());
        positions.push_back(glm::vec3(b));
        positions.push_back(glm::vec3(c));
        indices.insert(indices.end(), {0, first, first + 1});
    }
    const Mesh blade = mesh_of(positions, indices);
    const glm::dvec3 out = moved(blade, glm::dvec3(0.0));
    EXPECT_GT(glm::normalize(out).z, 0.9);
}

TEST(LightContact, OnASheetItMovesToTheFront) {
    // A square facing +z, then turned over: the light goes to the side it faces.
    for (float side : {1.0f, -1.0f}) {
        SCOPED_TRACE(side);
        std::vector<std::uint32_t> indices = {0, 1, 2, 0, 2, 3};
        if (side < 0.0f)
            indices = {0, 2, 1, 0, 3, 2};
        const Mesh square = mesh_of({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, indices);
        for (const glm::dvec3 light :
             {glm::dvec3(1, 1, 0), glm::dvec3(0, -1, 0), glm::dvec3(0.25, 0.5, 0)}) {
            const glm::dvec3 u = direction(light, moved(square, light));
            EXPECT_NEAR(u.z, side, 1e-12);
        }
    }
}

TEST(LightContact, OnAFaceAndItsReversedCopyItLeavesThePlane) {
    // Both windings of one square: no side faces both. The light leaves the plane to
    // one side, where one copy faces it and the other turns away, both clearly.
    const Mesh both = mesh_of({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}},
                              {0, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2});
    glm::dvec3 light(0.25, 0.5, 0.0);
    EXPECT_TRUE(move_light_off_surface(both, light));
    EXPECT_GT(std::abs(light.z), kLightContactTolerance * mesh_scale(both));
}

// ---- the volume from where it moved ----

double winding(const std::vector<glm::vec4>& raw, const glm::dvec3& light, const glm::dvec3& p) {
    return test::volume_winding(raw, light, p);
}

TEST(LightContact, TheVolumeFromAVertexHoldsTheOctantBehindIt) {
    const Mesh box = cube();
    const glm::dvec3 corner(0.5, 0.5, 0.5);
    const glm::vec3 from(moved(box, corner));
    std::vector<glm::vec4> raw;
    append_shadow_volume(build_edge_adjacency(box), box, from, true, raw);
    // The octant beyond the cube from the corner is shadowed, the rest is not.
    EXPECT_NEAR(winding(raw, glm::dvec3(from), {-2, -2, -2}), 1.0, 1e-6);
    EXPECT_NEAR(winding(raw, glm::dvec3(from), {-3, -0.5, 0.25}), 1.0, 1e-6);
    EXPECT_NEAR(winding(raw, glm::dvec3(from), {-2, -2, 2}), 0.0, 1e-6);
    EXPECT_NEAR(winding(raw, glm::dvec3(from), {2, -2, -2}), 0.0, 1e-6);
    EXPECT_NEAR(winding(raw, glm::dvec3(from), {2, 2, 2}), 0.0, 1e-6);
}

// ---- directional lights have no analogue ----

TEST(LightContact, ADirectionalLightAlongFacesNeedsNoMove) {
    // A sun straight down on the cube sees its four sides edge-on (faces_light decides
    // a zero: not facing) but projects from infinity, where no triangle holds it: each
    // side's copy is the side moved along the light, and the volume stays closed.
    const Mesh box = cube();
    const glm::vec4 sun(0, 1, 0, 0); // toward the light
    std::vector<glm::vec4> raw;
    append_shadow_volume(build_edge_adjacency(box), box, sun, true, raw);
    // The directional program sends every w = 0 vertex to the one point at infinity,
    // -sun; a finite stand-in: each moved far down along the light.
    std::vector<glm::vec4> finite;
    for (const glm::vec4& p : raw)
        finite.push_back(p.w == 0.0f ? glm::vec4(glm::vec3(p) - 1e6f * glm::vec3(sun), 1.0f) : p);
    const auto column = [&](const glm::dvec3& p) {
        return winding(finite, glm::dvec3(std::nan(""), 0, 0), p);
    };
    EXPECT_NEAR(column({0.2, -3, 0.1}), 1.0, 1e-6);
    EXPECT_NEAR(column({0.49, -3, -0.49}), 1.0, 1e-6);
    EXPECT_NEAR(column({0.6, -3, 0.0}), 0.0, 1e-6);
    EXPECT_NEAR(column({0.0, 3, 0.0}), 0.0, 1e-6);
}

} // namespace

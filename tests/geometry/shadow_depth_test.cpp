// The depth bound of a shadow volume (issue 19, class 3) against the volume itself:
// the winding number of the volume append_shadow_volume builds, computed from its
// triangles' solid angles at points far along rays from the light, never exceeds the
// bound (soundness), and for the shapes a scene is made of the bound is what a ray
// can really cross (tightness): 1 for a convex shell or a flat sheet, n for n plates.
#include "content/content.h"
#include "geometry/shadow_depth.h"
#include "geometry/volume.h"
#include "support/plate_stack.h"
#include "support/quad_mesh.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

using namespace lanterne;
using lanterne::test::mesh_of;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The volume's triangles with the points at infinity brought to `extrusion` from the
// light (a point light) or swept `extrusion` along the light's travel (directional).
std::vector<glm::dvec3> extruded_volume(const Mesh& mesh, const glm::vec4& light,
                                        double extrusion = 1e4) {
    std::vector<glm::vec4> raw;
    append_shadow_volume(build_edge_adjacency(mesh), mesh, light, true, raw);
    std::vector<glm::dvec3> out;
    for (const glm::vec4& p : raw) {
        glm::dvec3 q(p);
        if (p.w == 0.0f)
            q = light.w != 0.0f ? glm::dvec3(light) + (q - glm::dvec3(light)) * extrusion
                                : q - glm::normalize(glm::dvec3(light)) * extrusion;
        out.push_back(q);
    }
    return out;
}

// Van Oosterom and Strackee: the winding number of the closed surface around p.
double winding(const std::vector<glm::dvec3>& v, const glm::dvec3& p) {
    double total = 0.0;
    for (std::size_t t = 0; t < v.size(); t += 3) {
        const glm::dvec3 a = v[t] - p, b = v[t + 1] - p, c = v[t + 2] - p;
        const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
        const double numerator = glm::dot(a, glm::cross(b, c));
        const double denominator =
            la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
        total += 2.0 * std::atan2(numerator, denominator);
    }
    return total / (4.0 * kPi);
}

// The largest winding number found at `samples` points far from the mesh (100 times
// its size) along random rays from the light, or across a directional light's beam,
// plus those along `aimed` rays (directions from a point light; ignored otherwise).
int deepest_sampled(const Mesh& mesh, const glm::vec4& light, int samples,
                    const std::vector<glm::dvec3>& aimed = {}) {
    const std::vector<glm::dvec3> volume = extruded_volume(mesh, light);
    glm::dvec3 center = 0.5 * (glm::dvec3(mesh.bounds_min) + glm::dvec3(mesh.bounds_max));
    const double size = glm::length(glm::dvec3(mesh.bounds_max) - glm::dvec3(mesh.bounds_min));
    std::mt19937_64 rng(19);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    int deepest = 0;
    auto sample = [&](const glm::dvec3& p) {
        deepest = std::max(deepest, int(std::lround(winding(volume, p))));
    };
    for (int i = 0; i < samples; ++i) {
        if (light.w != 0.0f) {
            const glm::dvec3 d = glm::normalize(glm::dvec3(normal(rng), normal(rng), normal(rng)));
            sample(glm::dvec3(light) + d * 100.0 * size);
        } else {
            // Across the beam at the mesh, then far down it.
            const glm::dvec3 axis = glm::normalize(glm::dvec3(light));
            glm::dvec3 offset(uniform(rng), uniform(rng), uniform(rng));
            offset -= axis * glm::dot(axis, offset);
            sample(center + offset * size - axis * 100.0 * size);
        }
    }
    if (light.w != 0.0f)
        for (const glm::dvec3& d : aimed)
            sample(glm::dvec3(light) + glm::normalize(d) * 100.0 * size);
    return deepest;
}

std::uint32_t bound_of(const Mesh& mesh, const glm::vec4& light) {
    return shadow_depth_bound(build_edge_adjacency(mesh), mesh, light);
}

// Indexed shapes whose vertices are shared, not duplicated along a seam (content's
// sphere and torus are sheets: their seams' positions differ in the last bit).
// A geodesic sphere of radius 1: an icosahedron with each face split in 4, twice.
Mesh closed_sphere() {
    const float g = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<glm::vec3> p = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                                {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                                {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    std::vector<std::uint32_t> faces = {0, 11, 5, 0, 5,  1,  0,  1,  7,  0,  7, 10, 0, 10, 11,
                                        1, 5,  9, 5, 11, 4,  11, 10, 2,  10, 7, 6,  7, 1,  8,
                                        3, 9,  4, 3, 4,  2,  3,  2,  6,  3,  6, 8,  3, 8,  9,
                                        4, 9,  5, 2, 4,  11, 6,  2,  10, 8,  6, 7,  9, 8,  1};
    for (glm::vec3& v : p)
        v = glm::normalize(v);
    for (int level = 0; level < 2; ++level) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> middle;
        auto mid = [&](std::uint32_t a, std::uint32_t b) {
            auto [it, added] = middle.emplace(std::minmax(a, b), std::uint32_t(p.size()));
            if (added)
                p.push_back(glm::normalize(p[a] + p[b]));
            return it->second;
        };
        std::vector<std::uint32_t> finer;
        for (std::size_t t = 0; t < faces.size(); t += 3) {
            const std::uint32_t a = faces[t], b = faces[t + 1], c = faces[t + 2];
            const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
            finer.insert(finer.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
        }
        faces = std::move(finer);
    }
    Mesh mesh = mesh_of(p, faces);
    compute_bounds(mesh);
    return mesh;
}

// A torus around Y (major radius 0.4, minor 0.15), `seg` x `sides` quads.
Mesh closed_torus(int seg, int sides) {
    std::vector<glm::vec3> p;
    std::vector<std::uint32_t> index;
    for (int i = 0; i < seg; ++i)
        for (int j = 0; j < sides; ++j) {
            const double u = 2.0 * kPi * i / seg, v = 2.0 * kPi * j / sides;
            const double r = 0.4 + 0.15 * std::cos(v);
            p.push_back(
                glm::vec3(glm::dvec3(r * std::cos(u), 0.15 * std::sin(v), -r * std::sin(u))));
        }
    auto at = [&](int i, int j) { return std::uint32_t((i % seg) * sides + j % sides); };
    for (int i = 0; i < seg; ++i)
        for (int j = 0; j < sides; ++j)
            index.insert(index.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j),
                                       at(i + 1, j + 1), at(i, j + 1)});
    Mesh mesh = mesh_of(p, index);
    compute_bounds(mesh);
    return mesh;
}

Mesh square() {
    return mesh_of({{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0}},
                   {0, 1, 2, 0, 2, 3});
}

// Points around a shape: outside it in every direction, and two inside.
std::vector<glm::vec4> lights_around() {
    std::vector<glm::vec4> lights;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal;
    for (int i = 0; i < 24; ++i) {
        const glm::dvec3 d = glm::normalize(glm::dvec3(normal(rng), normal(rng), normal(rng)));
        lights.push_back(glm::vec4(glm::vec3(d * (i % 2 ? 3.0 : 40.0)), 1.0f));
        lights.push_back(glm::vec4(glm::vec3(d), 0.0f)); // directional, from d
    }
    lights.push_back({0.01f, 0.02f, 0.03f, 1.0f});
    lights.push_back({0.0f, 5.0f, 0.0f, 1.0f}); // straight above, along an axis
    // In the plane of a unit cube's top face (its caps there are edge-on: flat prisms,
    // no layer), on the line of one of its edges, and far away.
    lights.push_back({3.0f, 0.5f, 0.2f, 1.0f});
    lights.push_back({3.0f, 0.5f, 0.5f, 1.0f});
    lights.push_back({-2.0f, 6000.0f, 0.0f, 1.0f});
    lights.push_back({0.0f, 1.0f, 0.0f, 0.0f});
    return lights;
}

TEST(ShadowDepth, AConvexShellIsOneLayerWhereverTheLightIs) {
    for (const Mesh& mesh : {content::to_mesh(content::cube(1)), content::to_mesh(content::cube(3)),
                             closed_sphere()}) {
        ASSERT_EQ(volume_shape(build_edge_adjacency(mesh)), VolumeShape::Closed);
        for (const glm::vec4& light : lights_around()) {
            SCOPED_TRACE(testing::Message()
                         << light.x << ", " << light.y << ", " << light.z << ", " << light.w);
            EXPECT_EQ(bound_of(mesh, light), 1u);
        }
    }
}

TEST(ShadowDepth, AFlatSheetIsOneLayerFromEitherSide) {
    for (const glm::vec4& light : lights_around()) {
        if (light.z == 0.0f)
            continue; // in its plane: see ALightInTheSheetsPlaneCountsItsFaces
        SCOPED_TRACE(testing::Message() << light.x << ", " << light.y << ", " << light.z);
        EXPECT_EQ(bound_of(square(), light), 1u);
    }
}

TEST(ShadowDepth, ALightInTheSheetsPlaneCountsItsFaces) {
    // Edge-on, every cap's prism is flat and holds nothing, but a ray along the plane
    // cannot tell: each face counts, which is safe.
    EXPECT_LE(bound_of(square(), {3.0f, 0.2f, 0.0f, 1.0f}), 2u);
}

TEST(ShadowDepth, NothingFacingAwayIsNoLayer) {
    // A room seen from inside: every face turned to the light, no cap, no volume.
    Mesh room = content::to_mesh(content::room());
    EXPECT_EQ(bound_of(room, {0.3f, 2.0f, 0.1f, 1.0f}), 0u);
}

TEST(ShadowDepth, StackedPlatesInOneMeshAreAsManyLayers) {
    for (int n : {1, 2, 5, 64, 128}) {
        SCOPED_TRACE(n);
        const Mesh plates = content::to_mesh(test::plate_mesh(n));
        // The scenes' light and its directional counterpart: every plate's shadow
        // holds the core, so a ray crosses all n there.
        for (const glm::vec4& light :
             {glm::vec4(-2.0f, 5.0f, 0.0f, 1.0f), glm::vec4(-1.0f, 1.0f, 0.0f, 0.0f)}) {
            EXPECT_EQ(bound_of(plates, light), std::uint32_t(n));
        }
    }
}

TEST(ShadowDepth, TheBoundHoldsTheDeepestPointOfTheVolume) {
    // Shapes whose rays cross several layers: a torus, a zig-zag sheet (one shell,
    // folded back and forth under the light), plates, and a soup of triangles.
    Mesh zigzag;
    {
        std::vector<glm::vec3> p;
        std::vector<std::uint32_t> index;
        for (int k = 0; k <= 8; ++k) {
            const float x = (k % 2) ? 0.5f : -0.5f, y = 0.1f * float(k);
            p.push_back({x, y, -0.5f});
            p.push_back({x, y, 0.5f});
        }
        for (std::uint32_t k = 0; k < 8; ++k) {
            const std::uint32_t a = 2 * k;
            index.insert(index.end(), {a, a + 2, a + 3, a, a + 3, a + 1});
        }
        zigzag = mesh_of(p, index);
        compute_bounds(zigzag);
    }
    Mesh soup;
    {
        std::mt19937_64 rng(3);
        std::uniform_real_distribution<float> u(-0.5f, 0.5f);
        std::vector<glm::vec3> p;
        std::vector<std::uint32_t> index;
        for (std::uint32_t t = 0; t < 40; ++t) {
            for (int k = 0; k < 3; ++k)
                p.push_back({u(rng), u(rng), u(rng)});
            index.insert(index.end(), {3 * t, 3 * t + 1, 3 * t + 2});
        }
        soup = mesh_of(p, index);
        compute_bounds(soup);
    }
    // Content's torus is a sheet (its seams do not weld); the closed one is not.
    const Mesh sheet_torus = content::to_mesh(content::torus(24, 12));
    const Mesh torus = closed_torus(24, 12);
    const Mesh plates = content::to_mesh(test::plate_mesh(6));
    const Mesh sphere = closed_sphere();
    std::uint32_t torus_worst = 0;
    for (const Mesh* mesh :
         std::vector<const Mesh*>{&sheet_torus, &torus, &zigzag, &plates, &sphere, &soup}) {
        for (const glm::vec4& light : lights_around()) {
            SCOPED_TRACE(testing::Message()
                         << mesh->triangle_count() << " triangles, light " << light.x << ", "
                         << light.y << ", " << light.z << ", " << light.w);
            const std::uint32_t bound = bound_of(*mesh, light);
            EXPECT_LE(deepest_sampled(*mesh, light, 300), int(bound));
            if (mesh == &torus)
                torus_worst = std::max(torus_worst, bound);
        }
    }
    // Loose where the outline folds: a meridian crosses a torus's outline up to 12
    // times where a ray crosses 2 layers at most (measured: 5 over these lights).
    EXPECT_LE(torus_worst, 5u);
    std::printf("closed torus: bound at most %u\n", torus_worst);
}

TEST(ShadowDepth, ATorusSeenEdgeOnIsTwoLayers) {
    // From far out in its plane a ray through the hole passes through both sides of
    // the ring; from straight above, through one. The outline of its inner side adds
    // meridian crossings: the bound is 3.
    const Mesh torus = closed_torus(32, 16);
    ASSERT_EQ(volume_shape(build_edge_adjacency(torus)), VolumeShape::Closed);
    const glm::vec4 side(20.0f, 0.01f, 0.02f, 1.0f);
    EXPECT_EQ(deepest_sampled(torus, side, 0, {glm::dvec3(-1.0, 0.0, 0.0)}), 2);
    EXPECT_GE(bound_of(torus, side), 2u);
    EXPECT_LE(bound_of(torus, side), 3u);
    EXPECT_LE(bound_of(torus, {0.0f, 3.0f, 0.0f, 1.0f}), 2u);
}

TEST(ShadowDepth, ConvexShellsAreKnownAtLoad) {
    auto convex = [](const Mesh& mesh) {
        return convex_closed_shell(build_edge_adjacency(mesh), mesh);
    };
    EXPECT_TRUE(convex(content::to_mesh(content::cube(1))));
    EXPECT_TRUE(convex(content::to_mesh(content::cube(3)))); // faces split in 18 coplanar
    EXPECT_TRUE(convex(closed_sphere()));
    Mesh plate = content::to_mesh(test::plate_mesh(1)); // 1 m wide, 0.5 mm thick
    EXPECT_TRUE(convex(plate));
    // Not: a torus, a sheet, two shells, a cube with a corner pushed in.
    EXPECT_FALSE(convex(closed_torus(24, 12)));
    EXPECT_FALSE(convex(square()));
    EXPECT_FALSE(convex(content::to_mesh(test::plate_mesh(2))));
    Mesh dented = content::to_mesh(content::cube(1));
    for (Vertex& v : dented.vertices)
        if (v.position == glm::vec3(0.5f))
            v.position = glm::vec3(0.3f);
    EXPECT_FALSE(convex(dented));
    // Within 1e-6 of its size (1.73 m): the middle vertex of a cube(2) face moved out
    // by 5e-7 m (its ring's edges turn that concave) is flat, moved in by 5e-6 m not.
    for (const auto& [offset, flat] : {std::pair(5e-7f, true), {-5e-6f, false}}) {
        Mesh moved = content::to_mesh(content::cube(2));
        for (Vertex& v : moved.vertices)
            if (v.position == glm::vec3(0.0f, 0.0f, 0.5f))
                v.position.z += offset;
        EXPECT_EQ(convex(moved), flat) << offset;
    }
    // A cube wound inside out: every edge concave.
    Mesh inside_out = content::to_mesh(content::cube(1));
    for (std::size_t t = 0; t < inside_out.indices.size(); t += 3)
        std::swap(inside_out.indices[t + 1], inside_out.indices[t + 2]);
    EXPECT_FALSE(convex(inside_out));
    // An octahedron is; written twice, it is two layers deep (and two shells: its
    // copies pair their own edges).
    const std::vector<glm::vec3> octahedron = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                               {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    std::vector<std::uint32_t> faces = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4,
                                        2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    const std::vector<std::uint32_t> once = faces;
    faces.insert(faces.end(), once.begin(), once.end());
    Mesh twice = mesh_of(octahedron, faces);
    EXPECT_TRUE(convex(mesh_of(octahedron, once)));
    EXPECT_FALSE(convex(twice));
}

TEST(ShadowDepth, ShellsAreTheConnectedPartsOfTheMesh) {
    const Mesh plates = content::to_mesh(test::plate_mesh(128));
    const EdgeAdjacency adjacency = build_edge_adjacency(plates);
    const MeshShells shells = mesh_shells(adjacency, plates);
    ASSERT_EQ(shells.count(), 128u);
    for (std::size_t s = 0; s < shells.count(); ++s)
        EXPECT_EQ(shells.first[s + 1] - shells.first[s], 12u);
    // A cube's faces have their own vertices (UV seams) but share positions: one shell.
    const Mesh cube = content::to_mesh(content::cube(2));
    EXPECT_EQ(mesh_shells(build_edge_adjacency(cube), cube).count(), 1u);
    // Each plate's mesh is a closed box, its volume one layer, and the volumes of all
    // the shells together are the whole mesh's, vertex for vertex.
    const glm::vec4 light(-2.0f, 5.0f, 0.0f, 1.0f);
    std::vector<glm::vec4> whole, parts;
    append_shadow_volume(adjacency, plates, light, true, whole);
    for (std::size_t s = 0; s < shells.count(); ++s) {
        const Mesh part = shell_mesh(plates, shells, s);
        const EdgeAdjacency part_adjacency = build_edge_adjacency(part);
        EXPECT_EQ(volume_shape(part_adjacency), VolumeShape::Closed);
        EXPECT_EQ(shadow_depth_bound(part_adjacency, part, light), 1u);
        append_shadow_volume(part_adjacency, part, light, true, parts);
    }
    EXPECT_EQ(parts.size(), whole.size());
}

TEST(ShadowDepth, DegenerateTrianglesAreInNoShell) {
    // The square and a triangle whose corners weld into two: 2 triangles in 1 shell.
    Mesh mesh = mesh_of(
        {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0}, {0.5f, 0.5f, 0}},
        {0, 1, 2, 0, 2, 3, 2, 4, 1});
    const MeshShells shells = mesh_shells(build_edge_adjacency(mesh), mesh);
    ASSERT_EQ(shells.count(), 1u);
    EXPECT_EQ(shells.triangles.size(), 2u);
}

} // namespace

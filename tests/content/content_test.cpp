// engine/content's generators: every mesh is closed where it should be, finite,
// wound with its normals, with unit tangent frames and the triangle count its
// parameters promise; to_mesh keeps the polygon mesh's vertices and fans.
#include "content/content.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

using namespace lanterne;
using namespace lanterne::content;

namespace {

using Outward = std::function<glm::dvec3(const glm::dvec3&)>;

const Outward from_origin = [](const glm::dvec3& c) { return c; };

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void expect_finite_with_unit_frames(const Mesh& mesh, const std::string& name) {
    ASSERT_FALSE(mesh.vertices.empty()) << name;
    for (const Vertex& v : mesh.vertices) {
        ASSERT_TRUE(finite(v.position) && finite(v.normal)) << name;
        ASSERT_TRUE(std::isfinite(v.uv.x) && std::isfinite(v.uv.y)) << name;
        glm::vec3 t(v.tangent);
        ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-5f) << name;
        ASSERT_NEAR(glm::length(t), 1.0f, 1e-5f) << name;
        ASSERT_NEAR(glm::dot(t, v.normal), 0.0f, 1e-4f) << name;
        ASSERT_TRUE(v.tangent.w == 1.0f || v.tangent.w == -1.0f) << name;
    }
    for (std::uint32_t i : mesh.indices)
        ASSERT_LT(i, mesh.vertices.size()) << name;
    for (const Vertex& v : mesh.vertices)
        for (int k = 0; k < 3; ++k) {
            ASSERT_GE(v.position[k], mesh.bounds_min[k]) << name;
            ASSERT_LE(v.position[k], mesh.bounds_max[k]) << name;
        }
}

// Closed: every directed edge, between positions rounded to 1e-5 (seams and poles
// duplicate vertices), is matched by the reverse edge of another triangle.
bool closed(const Mesh& mesh) {
    using Key = std::tuple<long, long, long>;
    auto key = [&](std::uint32_t i) {
        const glm::vec3& p = mesh.vertices[i].position;
        return Key(std::lround(p.x * 1e5), std::lround(p.y * 1e5), std::lround(p.z * 1e5));
    };
    std::map<std::pair<Key, Key>, int> edges;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
        for (int e = 0; e < 3; ++e) {
            Key a = key(mesh.indices[3 * t + e]), b = key(mesh.indices[3 * t + (e + 1) % 3]);
            if (a != b)
                ++edges[{a, b}];
        }
    for (const auto& [edge, count] : edges) {
        auto reverse = edges.find({edge.second, edge.first});
        if (reverse == edges.end() || reverse->second != count)
            return false;
    }
    return true;
}

struct Case {
    std::string name;
    std::function<PolyMesh()> make;
    std::size_t triangles;
    bool closed;
    Outward outward;
};

std::vector<Case> cases() {
    return {
        {"cube(4)", [] { return cube(4); }, 192, true, from_origin},
        {"cube(8)", [] { return cube(8); }, 768, true, from_origin},
        {"sphere(24, 12)", [] { return sphere(24, 12); }, 528, true, from_origin},
        {"sphere(32, 16)", [] { return sphere(32, 16); }, 960, true, from_origin},
        {"pillar(16, 6)", [] { return pillar(16, 6); }, 224, true,
         [](const glm::dvec3& c) { return glm::dvec3(c.x, c.y - 1.5, c.z); }},
        {"pillar(24, 6)", [] { return pillar(24, 6); }, 336, true,
         [](const glm::dvec3& c) { return glm::dvec3(c.x, c.y - 1.5, c.z); }},
        {"torus(32, 16)", [] { return torus(32, 16); }, 1024, true,
         [](const glm::dvec3& c) { return c - glm::normalize(glm::dvec3(c.x, 0, c.z)) * 0.4; }},
        {"room", [] { return room(); }, 768, true,
         [](const glm::dvec3& c) { return glm::dvec3(0, 2, 0) - c; }},
        {"hall_floor", [] { return hall_floor(); }, 12800, false,
         [](const glm::dvec3&) { return glm::dvec3(0, 1, 0); }},
        {"hall_wall", [] { return hall_wall(); }, 1280, false,
         [](const glm::dvec3&) { return glm::dvec3(0, 0, 1); }},
        {"relief(5000)", [] { return relief(5000); }, 5000, false,
         [](const glm::dvec3&) { return glm::dvec3(0, 1, 0); }},
    };
}

} // namespace

TEST(Content, EveryGeneratorGivesAFiniteMeshWithUnitFrames) {
    for (const Case& c : cases()) {
        Mesh mesh = to_mesh(c.make());
        expect_finite_with_unit_frames(mesh, c.name);
        ASSERT_EQ(mesh.submeshes.size(), 1u) << c.name;
        EXPECT_EQ(mesh.submeshes[0].index_count, mesh.indices.size()) << c.name;
        EXPECT_EQ(mesh.submeshes[0].mtl_material, -1) << c.name;
    }
}

TEST(Content, TriangleCountsAreThoseDocumented) {
    for (const Case& c : cases())
        EXPECT_EQ(to_mesh(c.make()).triangle_count(), c.triangles) << c.name;
}

TEST(Content, SolidsAreClosed) {
    for (const Case& c : cases()) {
        if (c.closed) {
            EXPECT_TRUE(closed(to_mesh(c.make()))) << c.name;
        }
    }
    // A grid has a border: the check can fail.
    EXPECT_FALSE(closed(to_mesh(hall_wall())));
}

TEST(Content, WindingAgreesWithNormals) {
    for (const Case& c : cases())
        EXPECT_TRUE(winding_agrees(c.make(), c.outward)) << c.name;
    // A flipped polygon is caught.
    PolyMesh flipped = cube(2);
    std::swap(flipped.polygons[3].corners[1], flipped.polygons[3].corners[3]);
    EXPECT_FALSE(winding_agrees(flipped, from_origin));
}

TEST(Content, ReliefIsWithinTwoPercentOfTheRequest) {
    for (int request : {1250, 2000, 10007, 123456, 1000000}) {
        double triangles = static_cast<double>(to_mesh(relief(request)).triangle_count());
        EXPECT_NEAR(triangles, request, 0.02 * request) << request;
    }
}

TEST(Content, CubeFacesCarryGroupsAndMaterials) {
    PolyMesh crate = cube(2, [](int face) { return face == 4 ? "panel" : "stone"; });
    ASSERT_EQ(crate.polygons.size(), 24u);
    for (std::size_t i = 0; i < crate.polygons.size(); ++i) {
        EXPECT_EQ(crate.polygons[i].group, cube_faces[i / 4].name);
        EXPECT_EQ(crate.polygons[i].material, i / 4 == 4 ? "panel" : "stone");
    }
}

TEST(Content, ToMeshKeepsVerticesAndSplitsPolygonsIntoFans) {
    PolyMesh poly;
    for (int i = 0; i < 5; ++i) {
        double a = 2.0 * 3.14159265358979 * i / 5;
        poly.vertex({std::cos(a), std::sin(a), 0}, {std::cos(a), std::sin(a)}, {0, 0, 2});
    }
    poly.polygon({0, 1, 2, 3, 4});
    Mesh mesh = to_mesh(poly);
    ASSERT_EQ(mesh.vertices.size(), 5u);
    EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
    EXPECT_EQ(mesh.vertices[2].position, glm::vec3(poly.positions[2]));
    EXPECT_EQ(mesh.vertices[2].normal, glm::vec3(0, 0, 1)); // normalized by vertex()
}

TEST(Content, ToMeshRejectsCornersWithSeparateIndices) {
    PolyMesh poly = cube(1);
    poly.polygons[0].corners[0].n = -1; // a corner without a normal (an OBJ's, not vertex()'s)
    EXPECT_THROW(to_mesh(poly), std::invalid_argument);
}

TEST(Content, GeneratorsAreDeterministic) {
    for (const Case& c : cases()) {
        Mesh a = to_mesh(c.make()), b = to_mesh(c.make());
        ASSERT_EQ(a.vertices.size(), b.vertices.size()) << c.name;
        EXPECT_EQ(a.indices, b.indices) << c.name;
        for (std::size_t i = 0; i < a.vertices.size(); ++i) {
            ASSERT_EQ(a.vertices[i].position, b.vertices[i].position) << c.name;
            ASSERT_EQ(a.vertices[i].tangent, b.vertices[i].tangent) << c.name;
        }
    }
}

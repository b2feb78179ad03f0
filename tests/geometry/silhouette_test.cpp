// Edge adjacency and light silhouettes (the edges a shadow volume extrudes): a closed
// mesh stays closed across UV seams, a light sees the outline of what faces it, and
// open edges are always on the silhouette so that every volume is closed.
#include "content/content.h"
#include "geometry/silhouette.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <map>
#include <utility>

using namespace lanterne;

namespace {

// A quad in the z = 0 plane, facing +Z, as two triangles with shared corners.
Mesh quad() {
    Mesh mesh;
    for (glm::vec3 p :
         {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(1, 1, 0), glm::vec3(0, 1, 0)}) {
        Vertex v;
        v.position = p;
        mesh.vertices.push_back(v);
    }
    mesh.indices = {0, 1, 2, 0, 2, 3};
    return mesh;
}

// Each directed edge of a closed outline appears once as a start and once as an end.
bool is_closed_loop(const std::vector<SilhouetteEdge>& edges) {
    auto key = [](const glm::vec3& p) { return std::make_tuple(p.x, p.y, p.z); };
    std::map<std::tuple<float, float, float>, int> balance;
    for (const SilhouetteEdge& e : edges) {
        ++balance[key(e.a)];
        --balance[key(e.b)];
    }
    return std::all_of(balance.begin(), balance.end(), [](const auto& b) { return b.second == 0; });
}

TEST(Silhouette, ACubeWithSeamsAtEveryEdgeIsClosed) {
    const Mesh cube = content::to_mesh(content::cube(1));
    // 24 vertices (4 per face, for its UVs and normal), 8 corners once welded.
    ASSERT_EQ(cube.vertices.size(), 24u);
    const EdgeAdjacency adjacency = build_edge_adjacency(cube);
    EXPECT_EQ(adjacency.positions.size(), 8u);
    EXPECT_EQ(adjacency.edges.size(), 18u); // 12 triangles * 3 / 2
    EXPECT_EQ(adjacency.open_edges, 0u);
}

TEST(Silhouette, ALightOnAnAxisSeesTheOutlineOfOneFace) {
    const Mesh cube = content::to_mesh(content::cube(2)); // 8 triangles a face
    const EdgeAdjacency adjacency = build_edge_adjacency(cube);
    const std::vector<SilhouetteEdge> edges = silhouette(adjacency, cube, glm::vec3(10, 0, 0));
    // The +X face's border, 2 segments a side; its inner edges lie between two
    // facing triangles and are not on the silhouette.
    ASSERT_EQ(edges.size(), 8u);
    for (const SilhouetteEdge& e : edges) {
        EXPECT_FLOAT_EQ(e.a.x, 0.5f);
        EXPECT_FLOAT_EQ(e.b.x, 0.5f);
        EXPECT_TRUE(std::max(std::abs(e.a.y), std::abs(e.a.z)) == 0.5f) << e.a.y << " " << e.a.z;
    }
    EXPECT_TRUE(is_closed_loop(edges));
    // In the facing face's winding: counter-clockwise seen from the light.
    glm::vec3 sum(0.0f);
    for (const SilhouetteEdge& e : edges)
        sum += glm::cross(e.a, e.b);
    EXPECT_GT(sum.x, 0.0f);
}

TEST(Silhouette, ALightOnADiagonalSeesSixEdges) {
    const Mesh cube = content::to_mesh(content::cube(1));
    const std::vector<SilhouetteEdge> edges =
        silhouette(build_edge_adjacency(cube), cube, glm::vec3(5, 5, 5));
    EXPECT_EQ(edges.size(), 6u); // the hexagon around the three faces it sees
    EXPECT_TRUE(is_closed_loop(edges));
}

TEST(Silhouette, OpenEdgesAreOnTheSilhouetteFromEitherSide) {
    const Mesh mesh = quad();
    const EdgeAdjacency adjacency = build_edge_adjacency(mesh);
    EXPECT_EQ(adjacency.edges.size(), 5u);
    EXPECT_EQ(adjacency.open_edges, 4u);
    for (float z : {1.0f, -1.0f}) {
        const std::vector<SilhouetteEdge> edges =
            silhouette(adjacency, mesh, glm::vec3(0.5f, 0.5f, z));
        ASSERT_EQ(edges.size(), 4u) << z; // the border, not the diagonal
        EXPECT_TRUE(is_closed_loop(edges));
        // Wound as seen from the light in both cases: flipped when the quad faces away.
        glm::vec3 sum(0.0f);
        for (const SilhouetteEdge& e : edges)
            sum += glm::cross(e.a - glm::vec3(0.5f, 0.5f, 0), e.b - glm::vec3(0.5f, 0.5f, 0));
        EXPECT_GT(sum.z * z, 0.0f) << z;
    }
}

TEST(Silhouette, InconsistentWindingAndThirdTrianglesLeaveEdgesOpen) {
    Mesh mesh = quad();
    // A second triangle over 0-1-2 wound the same way: it cannot be 0-1-2's neighbour.
    mesh.indices.insert(mesh.indices.end(), {0, 1, 2});
    const EdgeAdjacency adjacency = build_edge_adjacency(mesh);
    EXPECT_EQ(adjacency.open_edges, 7u);
    // A triangle that welds to a line bounds nothing and is left out.
    Mesh degenerate = quad();
    Vertex twin = degenerate.vertices[1];
    degenerate.vertices.push_back(twin);
    degenerate.indices.insert(degenerate.indices.end(), {0, 1, 4});
    EXPECT_EQ(build_edge_adjacency(degenerate).edges.size(), 5u);
}

TEST(Silhouette, ATriangleFacesTheLightOnTheSideItsWindingPointsTo) {
    const Mesh mesh = quad();
    const EdgeAdjacency adjacency = build_edge_adjacency(mesh);
    EXPECT_TRUE(faces_light(adjacency, mesh, 0, glm::vec3(0.5f, 0.5f, 1e-3f)));
    EXPECT_FALSE(faces_light(adjacency, mesh, 0, glm::vec3(0.5f, 0.5f, -1e-3f)));
}

} // namespace

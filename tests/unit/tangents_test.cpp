#include "assets/assets.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

using namespace lanterne;

namespace {

constexpr float kEps = 1e-5f;

void expect_vec(const glm::vec3& actual, const glm::vec3& expected, float eps = kEps) {
    EXPECT_NEAR(actual.x, expected.x, eps);
    EXPECT_NEAR(actual.y, expected.y, eps);
    EXPECT_NEAR(actual.z, expected.z, eps);
}

bool finite(const glm::vec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// Every vertex: finite unit normal, finite unit tangent orthogonal to it, w = +-1.
void expect_valid_frames(const Mesh& mesh) {
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        SCOPED_TRACE("vertex " + std::to_string(i));
        const Vertex& v = mesh.vertices[i];
        ASSERT_TRUE(finite(glm::vec4(v.normal, 0.0f)));
        ASSERT_TRUE(finite(v.tangent));
        glm::vec3 t(v.tangent);
        EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::length(t), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(t, v.normal), 0.0f, 1e-5f);
        EXPECT_TRUE(v.tangent.w == 1.0f || v.tangent.w == -1.0f) << v.tangent.w;
    }
}

glm::vec3 bitangent(const Vertex& v) {
    return v.tangent.w * glm::cross(v.normal, glm::vec3(v.tangent));
}

// Unit quad in the XY plane facing +Z; `uv(x, y)` gives each corner's UVs.
template <typename F> Mesh quad(F uv) {
    Mesh m;
    const glm::vec2 corners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (const glm::vec2& c : corners) {
        Vertex v;
        v.position = glm::vec3(c, 0.0f);
        v.normal = {0, 0, 1};
        v.uv = uv(c.x, c.y);
        m.vertices.push_back(v);
    }
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

Mesh uv_sphere(int slices, int stacks) {
    const float pi = 3.14159265358979f;
    Mesh m;
    for (int j = 0; j <= stacks; ++j) {
        float theta = pi * j / stacks; // from +Y down
        for (int i = 0; i <= slices; ++i) {
            float phi = 2.0f * pi * i / slices;
            Vertex v;
            v.position = {std::sin(theta) * std::cos(phi), std::cos(theta),
                          -std::sin(theta) * std::sin(phi)};
            v.normal = v.position;
            v.uv = {float(i) / slices, 1.0f - float(j) / stacks};
            m.vertices.push_back(v);
        }
    }
    for (int j = 0; j < stacks; ++j) {
        for (int i = 0; i < slices; ++i) {
            std::uint32_t a = j * (slices + 1) + i, b = a + 1, c = a + slices + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, c, b, b, c, d}); // counter-clockwise outside
        }
    }
    return m;
}

} // namespace

TEST(Tangents, QuadWithStandardUVs) {
    Mesh m = quad([](float x, float y) { return glm::vec2(x, y); });
    compute_tangents(m);
    expect_valid_frames(m);
    for (const Vertex& v : m.vertices) {
        expect_vec(glm::vec3(v.tangent), {1, 0, 0});
        EXPECT_EQ(v.tangent.w, 1.0f);
        expect_vec(bitangent(v), {0, 1, 0});
    }
}

TEST(Tangents, MirroredUGivesNegativeHandedness) {
    Mesh m = quad([](float x, float y) { return glm::vec2(1.0f - x, y); });
    compute_tangents(m);
    expect_valid_frames(m);
    for (const Vertex& v : m.vertices) {
        expect_vec(glm::vec3(v.tangent), {-1, 0, 0});
        EXPECT_EQ(v.tangent.w, -1.0f);
        expect_vec(bitangent(v), {0, 1, 0}); // still dP/dv
    }
}

TEST(Tangents, MirroredVGivesNegativeHandedness) {
    Mesh m = quad([](float x, float y) { return glm::vec2(x, 1.0f - y); });
    compute_tangents(m);
    for (const Vertex& v : m.vertices) {
        expect_vec(glm::vec3(v.tangent), {1, 0, 0});
        EXPECT_EQ(v.tangent.w, -1.0f);
        expect_vec(bitangent(v), {0, -1, 0});
    }
}

TEST(Tangents, UVScaleAndRotationWithinTheQuad) {
    // UVs rotated by 90 degrees: u grows along +Y, v along -X.
    Mesh m = quad([](float x, float y) { return glm::vec2(3.0f * y, -3.0f * x); });
    compute_tangents(m);
    for (const Vertex& v : m.vertices) {
        expect_vec(glm::vec3(v.tangent), {0, 1, 0});
        EXPECT_EQ(v.tangent.w, 1.0f);
        expect_vec(bitangent(v), {-1, 0, 0});
    }
}

TEST(Tangents, RotatedQuadFollowsRotation) {
    glm::mat4 r = glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(glm::vec3(1, 2, 3)));
    glm::mat3 r3(r);
    Mesh m = quad([](float x, float y) { return glm::vec2(x, y); });
    for (Vertex& v : m.vertices) {
        v.position = r3 * v.position + glm::vec3(4, -2, 1);
        v.normal = r3 * v.normal;
    }
    compute_tangents(m);
    expect_valid_frames(m);
    for (const Vertex& v : m.vertices) {
        expect_vec(glm::vec3(v.tangent), r3 * glm::vec3(1, 0, 0));
        EXPECT_EQ(v.tangent.w, 1.0f);
        expect_vec(bitangent(v), r3 * glm::vec3(0, 1, 0));
    }
}

TEST(Tangents, UVSphereFramesAreOrthonormal) {
    Mesh m = uv_sphere(24, 12);
    compute_tangents(m);
    expect_valid_frames(m);
    for (const Vertex& v : m.vertices) {
        if (std::abs(v.normal.y) > 0.99f)
            continue; // poles: any frame is fine
        // u grows with phi: the tangent is dP/dphi, along (z, 0, -x).
        glm::vec3 east = glm::normalize(glm::vec3(v.position.z, 0.0f, -v.position.x));
        EXPECT_GT(glm::dot(glm::vec3(v.tangent), east), 0.98f);
        EXPECT_EQ(v.tangent.w, 1.0f); // v grows towards +Y (north): right-handed
    }
}

TEST(Tangents, DegenerateUVsGiveValidFrames) {
    Mesh m = quad([](float, float) { return glm::vec2(0.5f, 0.5f); });
    compute_tangents(m);
    expect_valid_frames(m);
    for (const Vertex& v : m.vertices) {
        expect_vec(v.normal, {0, 0, 1});
        EXPECT_EQ(v.tangent.w, 1.0f);
    }

    // Collinear UVs (zero determinant, non-zero deltas).
    Mesh line = quad([](float x, float y) { return glm::vec2(x + y, x + y); });
    compute_tangents(line);
    expect_valid_frames(line);
}

TEST(Tangents, ZeroAreaTrianglesGiveValidFrames) {
    Mesh m;
    for (int i = 0; i < 3; ++i) {
        Vertex v;
        v.position = {1, 1, 1}; // all at one point
        v.uv = {float(i), float(i * i)};
        v.normal = {0, 1, 0};
        m.vertices.push_back(v);
    }
    for (int i = 0; i < 3; ++i) {
        Vertex v;
        v.position = {float(i), 2.0f * i, 0}; // collinear
        v.uv = {float(i), float(i * i)};
        v.normal = glm::normalize(glm::vec3(1, 1, 1));
        m.vertices.push_back(v);
    }
    m.indices = {0, 1, 2, 3, 4, 5};
    compute_tangents(m);
    expect_valid_frames(m);
}

TEST(Tangents, ZeroNormalUsesFaceNormal) {
    Mesh m = quad([](float x, float y) { return glm::vec2(x, y); });
    for (Vertex& v : m.vertices)
        v.normal = glm::vec3(0.0f);
    m.vertices[1].normal = glm::vec3(NAN, 0.0f, 0.0f);
    compute_tangents(m);
    expect_valid_frames(m);
    for (const Vertex& v : m.vertices) {
        expect_vec(v.normal, {0, 0, 1});
        expect_vec(glm::vec3(v.tangent), {1, 0, 0});
    }

    // An isolated vertex with no normal and no triangle gets +Z.
    Mesh lone;
    lone.vertices.resize(1);
    lone.vertices[0].normal = glm::vec3(0.0f);
    compute_tangents(lone);
    expect_valid_frames(lone);
    expect_vec(lone.vertices[0].normal, {0, 0, 1});
}

TEST(Tangents, TangentParallelToNormalFallsBack) {
    // Normals along +X, the UV tangent also +X: derived from the bitangent instead.
    Mesh m = quad([](float x, float y) { return glm::vec2(x, y); });
    for (Vertex& v : m.vertices)
        v.normal = {1, 0, 0};
    compute_tangents(m);
    expect_valid_frames(m);
    for (const Vertex& v : m.vertices)
        expect_vec(bitangent(v), {0, 1, 0});
}

TEST(Tangents, IndicesOutOfRangeAreIgnored) {
    Mesh m = quad([](float x, float y) { return glm::vec2(x, y); });
    m.indices.insert(m.indices.end(), {0, 1, 99});
    compute_tangents(m);
    generate_normals(m);
    expect_valid_frames(m);
}

TEST(Normals, CubeNormalsPointOutward) {
    Mesh m;
    for (int i = 0; i < 8; ++i) {
        Vertex v;
        v.position = {i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f};
        v.normal = glm::vec3(0.0f);
        m.vertices.push_back(v);
    }
    // Six faces as quads (counter-clockwise from outside), split into triangles.
    const std::uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces)
        m.indices.insert(m.indices.end(), {f[0], f[1], f[2], f[0], f[2], f[3]});
    generate_normals(m);
    compute_tangents(m);
    expect_valid_frames(m);
    for (const Vertex& v : m.vertices) {
        // Each component has the sign of the corner's position.
        for (int k = 0; k < 3; ++k)
            EXPECT_GT(v.normal[k] * v.position[k], 0.1f);
        EXPECT_GT(glm::dot(v.normal, glm::normalize(v.position)), 0.9f);
    }
}

TEST(Normals, AreaWeightedOnAFan) {
    Mesh m;
    const glm::vec3 p[5] = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const glm::vec3& q : p) {
        Vertex v;
        v.position = q;
        m.vertices.push_back(v);
    }
    // Triangle A: area 2, normal +Z. Triangle B: area 0.5, normal +X.
    m.indices = {0, 1, 2, 0, 3, 4};
    generate_normals(m);
    expect_vec(m.vertices[0].normal, glm::normalize(glm::vec3(1, 0, 4)));
    expect_vec(m.vertices[1].normal, {0, 0, 1});
    expect_vec(m.vertices[2].normal, {0, 0, 1});
    expect_vec(m.vertices[3].normal, {1, 0, 0});
    expect_vec(m.vertices[4].normal, {1, 0, 0});
}

TEST(Normals, VertexInOnlyZeroAreaTrianglesGetsZ) {
    Mesh m;
    m.vertices.resize(3);
    m.indices = {0, 1, 2};
    generate_normals(m);
    for (const Vertex& v : m.vertices)
        expect_vec(v.normal, {0, 0, 1});
}

TEST(Bounds, MinMax) {
    Mesh m = uv_sphere(8, 4);
    for (Vertex& v : m.vertices)
        v.position = v.position * 2.0f + glm::vec3(1, 2, 3);
    compute_bounds(m);
    expect_vec(m.bounds_min, {-1, 0, 1}, 1e-5f);
    expect_vec(m.bounds_max, {3, 4, 5}, 1e-5f);

    Mesh empty;
    compute_bounds(empty);
    expect_vec(empty.bounds_min, {0, 0, 0});
    expect_vec(empty.bounds_max, {0, 0, 0});
}

#include "geometry/mesh.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>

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

// dP/du of triangle `t` and the sign of its UV determinant, or false when the
// triangle has an index out of range, (nearly) zero area or degenerate UVs.
bool triangle_dpdu(const Mesh& m, std::size_t t, glm::vec3& dpdu, float& sign) {
    const std::uint32_t* idx = &m.indices[3 * t];
    for (int k = 0; k < 3; ++k)
        if (idx[k] >= m.vertices.size())
            return false;
    const Vertex &v0 = m.vertices[idx[0]], &v1 = m.vertices[idx[1]], &v2 = m.vertices[idx[2]];
    const glm::vec3 e1 = v1.position - v0.position, e2 = v2.position - v0.position;
    const glm::vec2 d1 = v1.uv - v0.uv, d2 = v2.uv - v0.uv;
    const float det = d1.x * d2.y - d2.x * d1.y;
    if (glm::length(glm::cross(e1, e2)) < 1e-6f || std::abs(det) < 1e-6f)
        return false;
    dpdu = glm::normalize((e1 * d2.y - e2 * d1.y) / det);
    sign = det < 0.0f ? -1.0f : 1.0f;
    return true;
}

// Every corner of every triangle with usable UVs has a tangent along that
// triangle's own dP/du and the handedness of its UV determinant; triangles for
// which `skip` is true are not checked.
template <typename Skip>
void expect_tangents_follow_triangles(const Mesh& m, float min_dot, Skip skip) {
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        glm::vec3 dpdu;
        float sign;
        if (!triangle_dpdu(m, t, dpdu, sign) || skip(t))
            continue;
        for (int k = 0; k < 3; ++k) {
            SCOPED_TRACE("triangle " + std::to_string(t) + " corner " + std::to_string(k));
            const Vertex& v = m.vertices[m.indices[3 * t + k]];
            EXPECT_GT(glm::dot(glm::vec3(v.tangent), dpdu), min_dot);
            EXPECT_EQ(v.tangent.w, sign);
        }
    }
}

void expect_tangents_follow_triangles(const Mesh& m, float min_dot) {
    expect_tangents_follow_triangles(m, min_dot, [](std::size_t) { return false; });
}

// The vertex of each triangle corner, so that a test can check that splitting
// vertices changed nothing that is drawn but the tangents.
std::vector<Vertex> corners(const Mesh& m) {
    std::vector<Vertex> out;
    for (std::uint32_t i : m.indices)
        out.push_back(i < m.vertices.size() ? m.vertices[i] : Vertex{});
    return out;
}

void expect_same_corners(const std::vector<Vertex>& before, const std::vector<Vertex>& after) {
    ASSERT_EQ(before.size(), after.size());
    for (std::size_t c = 0; c < before.size(); ++c) {
        SCOPED_TRACE("corner " + std::to_string(c));
        expect_vec(after[c].position, before[c].position, 0.0f);
        expect_vec(after[c].normal, before[c].normal, 1e-6f);
        EXPECT_EQ(after[c].uv, before[c].uv);
    }
}

// Two unit quads side by side in the XY plane facing +Z, sharing the middle column
// (vertices 1 and 4). u runs 0..1..0 across them: the right quad's UVs are the
// left's mirrored, so its triangles have the opposite handedness.
Mesh mirrored_strip() {
    Mesh m;
    for (int y = 0; y <= 1; ++y)
        for (int x = 0; x <= 2; ++x) {
            Vertex v;
            v.position = {float(x), float(y), 0.0f};
            v.normal = {0, 0, 1};
            v.uv = {x <= 1 ? float(x) : 2.0f - x, float(y)};
            m.vertices.push_back(v);
        }
    for (std::uint32_t x = 0; x < 2; ++x) {
        std::uint32_t a = x, b = x + 1, c = x + 4, d = x + 3;
        m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
    return m;
}

// `mirrored`: u runs 0..1 over the first half of the slices and back to 0 over the
// second, so the column at phi = pi is a mirrored-UV seam.
Mesh uv_sphere(int slices, int stacks, bool mirrored = false) {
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
            float u = float(i) / slices;
            v.uv = {mirrored ? 1.0f - std::abs(2.0f * u - 1.0f) : u, 1.0f - float(j) / stacks};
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

TEST(Tangents, MirroredSeamIsSplit) {
    Mesh m = mirrored_strip();
    const std::vector<Vertex> before = corners(m);
    const std::size_t vertex_count = m.vertices.size();
    compute_tangents(m);
    // Averaging +X and -X at the seam would leave no tangent there: the two seam
    // vertices are duplicated instead, one copy per side.
    EXPECT_EQ(m.vertices.size(), vertex_count + 2);
    expect_same_corners(before, corners(m));
    expect_tangents_follow_triangles(m, 0.99f);
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const float w = t < 2 ? 1.0f : -1.0f;
        for (int k = 0; k < 3; ++k) {
            const Vertex& v = m.vertices[m.indices[3 * t + k]];
            expect_vec(glm::vec3(v.tangent), {w, 0, 0});
            EXPECT_EQ(v.tangent.w, w);
            expect_vec(bitangent(v), {0, 1, 0});
        }
    }
}

TEST(Tangents, NoMirroredSeamKeepsVertices) {
    Mesh sphere = uv_sphere(24, 12);
    const std::vector<std::uint32_t> indices = sphere.indices;
    const std::size_t vertex_count = sphere.vertices.size();
    compute_tangents(sphere);
    EXPECT_EQ(sphere.vertices.size(), vertex_count);
    EXPECT_EQ(sphere.indices, indices);

    // All triangles of negative handedness: nothing to split either.
    Mesh mirrored = quad([](float x, float y) { return glm::vec2(1.0f - x, y); });
    compute_tangents(mirrored);
    EXPECT_EQ(mirrored.vertices.size(), 4u);
    EXPECT_EQ(mirrored.indices, std::vector<std::uint32_t>({0, 1, 2, 0, 2, 3}));
}

TEST(Tangents, MirroredSphereSeamGivesValidFrames) {
    const int slices = 24, stacks = 12;
    Mesh m = uv_sphere(slices, stacks, true);
    const std::vector<Vertex> before = corners(m);
    const std::size_t vertex_count = m.vertices.size();
    compute_tangents(m);
    expect_valid_frames(m);
    expect_same_corners(before, corners(m));
    // At least the seam column between the poles is split.
    EXPECT_GE(m.vertices.size(), vertex_count + stacks - 1);
    // Triangles at the poles are skipped: any frame is fine there.
    expect_tangents_follow_triangles(m, 0.95f, [&](std::size_t t) {
        for (int k = 0; k < 3; ++k)
            if (std::abs(m.vertices[m.indices[3 * t + k]].normal.y) > 0.99f)
                return true;
        return false;
    });
}

TEST(Tangents, DegenerateUVTriangleDoesNotSplit) {
    Mesh m = mirrored_strip();
    // Triangles with constant or (nearly) collinear UVs, no handedness, on a corner of each
    // side of the seam: vertex 0 (the other triangles there are right-handed) and
    // vertex 2 (left-handed).
    auto add_vertex = [&](glm::vec3 p, glm::vec2 uv) {
        Vertex v;
        v.position = p;
        v.normal = {0, 0, 1};
        v.uv = uv;
        m.vertices.push_back(v);
        return static_cast<std::uint32_t>(m.vertices.size() - 1);
    };
    std::uint32_t a = add_vertex({-1, 0, 0}, m.vertices[0].uv);
    std::uint32_t b = add_vertex({0, -1, 0}, m.vertices[0].uv);
    // A determinant of +2^-26, far below the UVs' scale: degenerate, though positive.
    std::uint32_t c = add_vertex({3, 0, 0}, {0.5f, std::nextafter(0.5f, 0.0f)});
    std::uint32_t d = add_vertex({2, -1, 0}, {-0.5f, -0.5f});
    m.indices.insert(m.indices.end(), {0, a, b, 2, d, c});
    m.indices.insert(m.indices.end(), {2, 5, 99}); // out of range: ignored, left as is
    const std::vector<std::uint32_t> tail(m.indices.end() - 9, m.indices.end());
    const std::size_t vertex_count = m.vertices.size();

    compute_tangents(m);
    // Only the two seam vertices are split.
    EXPECT_EQ(m.vertices.size(), vertex_count + 2);
    EXPECT_EQ(std::vector<std::uint32_t>(m.indices.end() - 9, m.indices.end()), tail);
    expect_valid_frames(m);
    expect_tangents_follow_triangles(m, 0.99f);
    expect_vec(glm::vec3(m.vertices[0].tangent), {1, 0, 0});
    EXPECT_EQ(m.vertices[0].tangent.w, 1.0f);
    expect_vec(glm::vec3(m.vertices[2].tangent), {-1, 0, 0});
    EXPECT_EQ(m.vertices[2].tangent.w, -1.0f);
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

// ---------------------------------------------------------------- UVs without area

namespace {

// A torus of `rings` x `sides` quads, smooth normals, every UV given by `uv_of`
// (ring, side): its normals cover the whole sphere of directions.
Mesh torus(int rings, int sides, glm::vec2 (*uv_of)(int, int)) {
    Mesh m;
    const float pi = 3.14159265f;
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < sides; ++j) {
            const float a = 2 * pi * i / rings, b = 2 * pi * j / sides;
            Vertex v;
            v.normal = {std::cos(b) * std::cos(a), std::cos(b) * std::sin(a), std::sin(b)};
            v.position = glm::vec3(2 * std::cos(a), 2 * std::sin(a), 0) + 0.5f * v.normal;
            v.uv = uv_of(i, j);
            m.vertices.push_back(v);
        }
    auto at = [&](int i, int j) { return std::uint32_t((i % rings) * sides + j % sides); };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < sides; ++j)
            m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j),
                                               at(i + 1, j + 1), at(i, j + 1)});
    return m;
}

// How far a flat normal map (tangent-space normal (0, 0, 1)) shades from the vertex
// normal, as the reference interpolates the frame: at each triangle's centroid, the
// three vectors interpolated and normalized, the light vector taken into that frame,
// n.l / |l| there against the interpolated normal's n.l, the largest over a few light
// directions (0: the frame does not matter, as it must not). Returns the fraction of
// triangles where that is over 0.01 (2.5 levels of 255).
double flat_map_error(const Mesh& m) {
    const glm::dvec3 lights[] = {{1, 2, 3}, {-3, 1, 0.5}, {0.2, -1, -2}};
    std::size_t over = 0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        double worst = 0.0;
        glm::dvec3 tan(0.0), bit(0.0), n(0.0);
        for (int k = 0; k < 3; ++k) {
            const Vertex& v = m.vertices[m.indices[3 * t + k]];
            tan += glm::dvec3(glm::vec3(v.tangent));
            bit += glm::dvec3(bitangent(v));
            n += glm::dvec3(v.normal);
        }
        tan = glm::normalize(tan), bit = glm::normalize(bit), n = glm::normalize(n);
        for (glm::dvec3 l : lights) {
            l = glm::normalize(l);
            const glm::dvec3 l_ts(glm::dot(l, tan), glm::dot(l, bit), glm::dot(l, n));
            worst = std::max(worst, std::abs(l_ts.z / glm::length(l_ts) - glm::dot(n, l)));
        }
        over += worst > 0.01 ? 1 : 0;
    }
    return double(over) / double(m.triangle_count());
}

} // namespace

// Every UV the same (or on one line, as in a public knot model whose every vt is 0 or
// 0.1): no triangle has UV area, so the frames come from the normals, one smooth field,
// and a flat normal map shades like the vertex normal. Before issue 21 each vertex took
// the axis least aligned with its own normal: frames 90 degrees apart on neighbouring
// vertices, a flat-map error over 0.01 on 10.7% of this torus's triangles (16.0% with
// the knot's few UV triangles below), lumpy shading (35 dB against the reference on
// tests/data/content/knot.json).
TEST(Tangents, UVsWithoutAreaGiveFramesFromTheNormalsThatShadeLikeThem) {
    for (auto uv_of : {+[](int, int) { return glm::vec2(0.0f); },
                       +[](int i, int j) { return glm::vec2(0.1f * float((i + j) % 2)); }}) {
        Mesh m = torus(96, 32, uv_of);
        const std::size_t vertices = m.vertices.size();
        const TangentStats stats = compute_tangents(m);
        expect_valid_frames(m);
        EXPECT_EQ(m.vertices.size(), vertices); // no seam to split
        EXPECT_EQ(stats.triangles, 96u * 32u * 2u);
        EXPECT_EQ(stats.without_uv_area, stats.triangles);
        EXPECT_TRUE(stats.from_normals);
        // 2%: the frame turns fast around the two poles of the projected axis (x here,
        // two vertices of the torus); measured 0.33% (good UVs: 0.16%).
        std::printf("flat-map error over 0.01 on %.2f%% of the triangles\n",
                    100 * flat_map_error(m));
        EXPECT_LT(flat_map_error(m), 0.02);
    }
}

// A few triangles with UV area among many without (the knot's rare (0, 0.1) corner):
// their arbitrary frames are not trusted; the whole mesh takes the normals' frames.
TEST(Tangents, MostlyAreaLessUVsAreBrokenAsAWhole) {
    Mesh m = torus(96, 32, [](int i, int j) {
        return j == 0 && i % 2 == 0 ? glm::vec2(0.0f, 0.1f) : glm::vec2(0.1f * float((i + j) % 2));
    });
    const TangentStats stats = compute_tangents(m);
    expect_valid_frames(m);
    EXPECT_GT(stats.triangles - stats.without_uv_area, 0u); // some have area
    EXPECT_TRUE(stats.from_normals);
    EXPECT_LT(flat_map_error(m), 0.02); // as above
    // Good UVs keep their own frames and say so.
    Mesh good = torus(96, 32, [](int i, int j) { return glm::vec2(i / 96.0f, j / 32.0f); });
    const TangentStats ok = compute_tangents(good);
    std::printf("good UVs: flat-map error over 0.01 on %.2f%% of the triangles\n",
                100 * flat_map_error(good));
    EXPECT_FALSE(ok.from_normals);
    EXPECT_EQ(ok.without_uv_area, 0u);
}

// Loading an OBJ costs work linear in the file (issue 20): normals generated at a
// vertex of many faces, ear clipping of a polygon of many corners, lines continued
// with `\`, and the triangle limit refused before tinyobj parses. Each stage's work is
// counted (ObjLoadStats) at a size and at four times it: linear work grows about 4
// times, quadratic work 16 times, so each bound is 6. No timings. The shapes are small
// instances of tests/data/obj_growth/generate.py's, which makes them at full size.
#include "io/obj.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using namespace lanterne;
using test::TempDir;

constexpr double kPi = 3.14159265358979323846;

// Positions, triangles and their smoothing groups (0: none), as an OBJ writes them.
struct Shape {
    std::vector<glm::dvec3> v;
    std::vector<std::array<int, 3>> f; // 0-based
    std::vector<unsigned> s;

    std::string text() const {
        std::string out;
        char line[128];
        for (const glm::dvec3& p : v) {
            std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x, p.y, p.z);
            out += line;
        }
        unsigned group = 0;
        for (std::size_t t = 0; t < f.size(); ++t) {
            if (s[t] != group)
                out += s[t] == 0 ? std::string("s off\n") : "s " + std::to_string(s[t]) + "\n";
            group = s[t];
            out += "f " + std::to_string(f[t][0] + 1) + " " + std::to_string(f[t][1] + 1) + " " +
                   std::to_string(f[t][2] + 1) + "\n";
        }
        return out;
    }
};

// n faces on the same 3 vertices; every fourth one wound the other way.
Shape same_face(int n) {
    Shape s{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}, {}};
    for (int i = 0; i < n; ++i) {
        s.f.push_back(i % 4 == 3 ? std::array<int, 3>{0, 2, 1} : std::array<int, 3>{0, 1, 2});
        s.s.push_back(0);
    }
    return s;
}

// A fan of n triangles around vertex 0 at height `apex` over a circle of radius 1:
// a disc (a cylinder's cap) at 0, a cone above it. `groups`: the first half of the
// faces in smoothing group 1, the rest in group 2. Whole numbers of thousandths, in
// thousandths: tinyobj reads them exactly, so rule_normal has its very positions.
Shape fan(int n, double apex, bool groups = false) {
    Shape s;
    s.v.push_back({0, 0, std::round(1000 * apex)});
    for (int i = 0; i < n; ++i)
        s.v.push_back({std::round(1000 * std::cos(2 * kPi * i / n)),
                       std::round(1000 * std::sin(2 * kPi * i / n)), 0});
    for (int i = 0; i < n; ++i) {
        s.f.push_back({0, 1 + i, 1 + (i + 1) % n});
        s.s.push_back(groups ? (i < n / 2 ? 1u : 2u) : 0u);
    }
    return s;
}

// Half a cone: n faces around vertex 0 over half a circle of radius 1, their normals
// 35 degrees off its axis, listed from the middle face on. Every face is within 48
// degrees of the first, yet the two ends are 70 apart: not one smooth sum.
Shape half_cone_from_the_middle(int n) {
    Shape s;
    s.v.push_back({0, 0, std::round(1000 / std::tan(glm::radians(35.0)))});
    for (int i = 0; i <= n; ++i)
        s.v.push_back({std::round(1000 * std::cos(kPi * i / n - kPi / 2)),
                       std::round(1000 * std::sin(kPi * i / n - kPi / 2)), 0});
    for (int k = 0; k < n; ++k) {
        const int i = (k + n / 2) % n;
        s.f.push_back({0, 1 + i, 2 + i});
        s.s.push_back(0);
    }
    return s;
}

// A ridge at vertex 0: one flat face listed first, then 2k faces sloping 45 degrees
// up or down from it (alternately), each with two corners of its own. Every face is
// within 45 degrees of the first, but the slopes are 90 apart: each slope is smooth
// with the flat face, not with the other slope.
Shape ridge(int k) {
    Shape s{{{0, 0, 0}, {10, 0, 0}, {0, 10, 0}}, {{0, 1, 2}}, {0}};
    for (int i = 0; i < 2 * k; ++i) {
        const int first = static_cast<int>(s.v.size());
        s.v.push_back({10.0 + i, 0, 0});
        s.v.push_back({double(i), 10, i % 2 ? 10.0 : -10.0});
        s.f.push_back({0, first, first + 1});
        s.s.push_back(0);
    }
    return s;
}

// A bumpy grid of w x w squares, each split into two triangles (the diagonal turning
// with the square), at whole-number heights: ordinary vertices of six faces or fewer,
// some pairs within the crease, some not.
Shape bumpy_grid(int w) {
    Shape s;
    for (int y = 0; y <= w; ++y)
        for (int x = 0; x <= w; ++x)
            s.v.push_back({10.0 * x, 10.0 * y, double((x * 7 + y * 13) % 5 * (x % 3))});
    auto at = [w](int x, int y) { return y * (w + 1) + x; };
    for (int y = 0; y < w; ++y)
        for (int x = 0; x < w; ++x) {
            const int a = at(x, y), b = at(x + 1, y), c = at(x + 1, y + 1), d = at(x, y + 1);
            if ((x + y) % 2) {
                s.f.push_back({a, b, c});
                s.f.push_back({a, c, d});
            } else {
                s.f.push_back({a, b, d});
                s.f.push_back({b, c, d});
            }
            s.s.push_back(0);
            s.s.push_back(0);
        }
    return s;
}

// The normal of corner k of face t by the rule of issue 9, face by face, as the
// quadratic generator computed it: the faces at the corner's vertex in the corner's
// smoothing group, or without groups those within 60 degrees of the face, their
// cross products (twice their areas) summed in the file's order.
glm::dvec3 rule_normal(const Shape& s, std::size_t t, int k) {
    auto cross = [&](std::size_t u) {
        const glm::dvec3 p0 = s.v[std::size_t(s.f[u][0])];
        return glm::cross(s.v[std::size_t(s.f[u][1])] - p0, s.v[std::size_t(s.f[u][2])] - p0);
    };
    bool grouped = false;
    for (unsigned g : s.s)
        grouped = grouped || g != 0;
    if (grouped && s.s[t] == 0)
        return glm::normalize(cross(t));
    const int vertex = s.f[t][std::size_t(k)];
    const glm::dvec3 own = cross(t);
    glm::dvec3 sum(0.0);
    for (std::size_t u = 0; u < s.f.size(); ++u)
        for (int corner : s.f[u]) {
            if (corner != vertex)
                continue;
            const glm::dvec3 n = cross(u);
            if (grouped ? s.s[u] != s.s[t]
                        : !(glm::dot(n, own) >= 0.5 * glm::length(n) * glm::length(own)))
                continue;
            sum += n;
        }
    return glm::normalize(sum);
}

// The two counts in the test's XML output (--gtest_output=xml), for the record.
void record(const std::string& what, std::size_t work, std::size_t work4) {
    ::testing::Test::RecordProperty(what, std::to_string(work) + " then " + std::to_string(work4));
}

ObjLoadStats load(const std::string& text, ObjModel& model, std::size_t max_triangles = 1 << 24) {
    TempDir dir;
    Diagnostics diag;
    ObjLoadStats stats;
    EXPECT_TRUE(load_obj(dir.write("m.obj", text), "s", "", model, diag, {}, max_triangles, &stats))
        << diag.to_string();
    return stats;
}

// Each corner's normal as the rule gives it: `exact` where the generator must give the
// rule's very floats, else within `degrees`.
void expect_rule_normals(const Shape& s, const Mesh& mesh, bool exact, double degrees = 0.0) {
    ASSERT_EQ(mesh.indices.size(), 3 * s.f.size());
    int wrong = 0;
    for (std::size_t t = 0; t < s.f.size() && wrong < 5; ++t)
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 got = mesh.vertices[mesh.indices[3 * t + std::size_t(k)]].normal;
            const glm::dvec3 want = rule_normal(s, t, k);
            // As the mesh keeps it: in float, normalized again in float (compute_tangents).
            const glm::vec3 kept = glm::vec3(want) / glm::length(glm::vec3(want));
            const bool same =
                exact ? got == kept
                      : glm::dot(glm::dvec3(got), want) >= std::cos(glm::radians(degrees));
            if (!same && ++wrong <= 5)
                ADD_FAILURE() << "face " << t << " corner " << k << ": (" << got.x << ", " << got.y
                              << ", " << got.z << ") against (" << want.x << ", " << want.y << ", "
                              << want.z << ")";
        }
}

// ---------------------------------------------------------------- normals

TEST(ObjGrowth, NormalsAtAVertexOfManyFacesCostWorkLinearInThem) {
    struct Case {
        const char* name;
        Shape (*make)(int);
    };
    const Case cases[] = {
        {"same face", same_face},
        {"disc fan", [](int n) { return fan(n, 0.0); }},
        {"cone", [](int n) { return fan(n, 1.0); }},
        {"cone in two groups", [](int n) { return fan(n, 1.0, true); }},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        ObjModel small, large;
        const std::size_t work = load(c.make(1000).text(), small).normal_work;
        const std::size_t work4 = load(c.make(4000).text(), large).normal_work;
        // Linear: about 4 times the work for 4 times the faces; per corner over every
        // face at its vertex: 16 times.
        record(c.name, work, work4);
        EXPECT_LT(double(work4), 6.0 * double(work)) << work << " then " << work4;
    }
}

// What the rule gives, the generator gives: the same floats on the shapes whose faces
// at a vertex are few or all within 29 degrees of one another; on a vertex of more than
// 64 faces spread wider (a cone's apex), within 3 degrees: faces there are filed in
// direction cells of about 2.8 degrees, a cell's faces decide as one which faces are
// within the crease, and these cones put the crease (60 degrees between faces) in the
// middle of a run of faces (measured: 1.4 degrees off at most on the cone of 300, 2.3
// on the half cone).
TEST(ObjGrowth, GeneratedNormalsAreTheRulesOnCrowdedVertices) {
    struct Case {
        const char* name;
        Shape shape;
        bool exact;
    };
    const Case cases[] = {
        {"bumpy grid", bumpy_grid(12), true}, // few faces at each vertex
        {"same face, both windings", same_face(300), true},
        {"disc fan", fan(300, 0.0), true},
        {"cone of 8", fan(8, 1.0), true},   // few faces: face by face
        {"cone of 64", fan(64, 1.0), true}, // still face by face
        {"flat cone", fan(300, 0.2), true}, // faces within 29 degrees: one sum
        {"cone, two groups", fan(300, 1.0, true), true},
        {"cone of 300", fan(300, 1.0), false}, // spread: by direction cells
        {"steep cone", fan(1000, 4.0), false},
        {"half cone, from the middle", half_cone_from_the_middle(200), false},
        {"ridge", ridge(40), false},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        ObjModel model;
        load(c.shape.text(), model);
        expect_rule_normals(c.shape, model.mesh, c.exact, 3.0);
    }
}

// ---------------------------------------------------------------- ear clipping

// n corners around a circle of radius 1, every other one pulled in by `depth` times
// the corners' spacing: at 0 a convex polygon, else a gear of n / 2 teeth, every
// other corner reflex.
std::vector<glm::dvec2> gear_polygon(int n, double depth) {
    std::vector<glm::dvec2> p;
    for (int i = 0; i < n; ++i) {
        const double r = i % 2 == 0 ? 1.0 : 1.0 - depth * 2 * kPi / n;
        p.push_back({r * std::cos(2 * kPi * i / n), r * std::sin(2 * kPi * i / n)});
    }
    return p;
}

std::string polygon_text(const std::vector<glm::dvec2>& p) {
    std::string out;
    char line[96];
    for (const glm::dvec2& q : p) {
        std::snprintf(line, sizeof line, "v %.17g %.17g 0\n", q.x, q.y);
        out += line;
    }
    out += "f";
    for (std::size_t i = 1; i <= p.size(); ++i)
        out += " " + std::to_string(i);
    return out + "\n";
}

bool inside_polygon(const std::vector<glm::dvec2>& p, glm::dvec2 at) {
    bool in = false;
    for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
        if ((p[i].y > at.y) != (p[j].y > at.y) &&
            at.x < (p[j].x - p[i].x) * (at.y - p[i].y) / (p[j].y - p[i].y) + p[i].x)
            in = !in;
    return in;
}

// n - 2 triangles, wound as the polygon, inside it, covering its area.
void expect_cover(const std::vector<glm::dvec2>& p, const Mesh& mesh, bool check_inside) {
    EXPECT_EQ(mesh.triangle_count(), p.size() - 2);
    double expected = 0.0, covered = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const glm::dvec2 a = p[i], b = p[(i + 1) % p.size()];
        expected += 0.5 * (a.x * b.y - a.y * b.x);
    }
    int wrong = 0;
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
        glm::dvec2 c[3];
        for (int k = 0; k < 3; ++k)
            c[k] = glm::dvec2(glm::vec2(mesh.vertices[mesh.indices[t + std::size_t(k)]].position));
        const glm::dvec2 ab = c[1] - c[0], ac = c[2] - c[0];
        const double area = 0.5 * (ab.x * ac.y - ab.y * ac.x);
        covered += area;
        if (!(area > 0.0) && ++wrong <= 5)
            ADD_FAILURE() << "triangle " << t / 3 << " is wound against the polygon";
        if (check_inside && !inside_polygon(p, (c[0] + c[1] + c[2]) / 3.0) && ++wrong <= 5)
            ADD_FAILURE() << "triangle " << t / 3 << " lies outside the polygon";
    }
    // Float positions: the cover is the area to float precision.
    EXPECT_NEAR(covered, expected, 1e-5 * expected);
}

TEST(ObjGrowth, EarClippingCostsWorkLinearInTheCorners) {
    struct Case {
        const char* name;
        double depth; // of the teeth, in corner spacings
        // Convex: linear, 4 times the work (16 for an ear test over every corner left).
        // A gear: its reflex corners lie along a curve, so a grid cell of the ~n cells
        // holds ~sqrt(n) of them and the work grows as n^1.5: 8 times (16 before).
        double bound;
    };
    for (const Case& c :
         {Case{"convex", 0.0, 6.0}, Case{"gear", 1.0, 11.0}, Case{"deep gear", 5.0, 11.0}}) {
        SCOPED_TRACE(c.name);
        const std::vector<glm::dvec2> p = gear_polygon(1000, c.depth);
        const std::vector<glm::dvec2> p4 = gear_polygon(4000, c.depth);
        ObjModel model, model4;
        const std::size_t work = load(polygon_text(p), model).ear_work;
        const std::size_t work4 = load(polygon_text(p4), model4).ear_work;
        expect_cover(p, model.mesh, true);
        expect_cover(p4, model4.mesh, false);
        record(c.name, work, work4);
        EXPECT_LT(double(work4), c.bound * double(work)) << work << " then " << work4;
    }
}

// A star whose spikes reach half its radius: each ear is a spike, whose grid box grows
// with the polygon, not with its corners' spacing. Not linear (a known limit, see the
// README), but covered right and far below the old clipper's work.
TEST(ObjGrowth, AStarOfLongSpikesIsCoveredRight) {
    std::vector<glm::dvec2> p;
    for (int i = 0; i < 4000; ++i) {
        const double r = i % 2 == 0 ? 1.0 : 0.5;
        p.push_back({r * std::cos(2 * kPi * i / 4000), r * std::sin(2 * kPi * i / 4000)});
    }
    ObjModel model;
    const std::size_t work = load(polygon_text(p), model).ear_work;
    expect_cover(p, model.mesh, false);
    // The old clipper's work here was 8,699,177 corners visited.
    EXPECT_LT(work, 1000000u);
}

// ---------------------------------------------------------------- continued lines

TEST(ObjGrowth, ContinuedLinesAreJoinedInLinearWork) {
    auto text = [](int continued) {
        std::string out = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
        for (int i = 0; i < continued; ++i)
            out += "# a comment, continued \\\n";
        out += "its last line\nf 1 2 3\n";
        return out;
    };
    ObjModel model;
    const std::size_t work = load(text(2000), model).mended_bytes;
    EXPECT_EQ(model.mesh.triangle_count(), 1u);
    const std::size_t work4 = load(text(8000), model).mended_bytes;
    // Linear: about 4 times the bytes for 4 times the lines; the growing line copied at
    // every continuation: 16 times.
    record("continued", work, work4);
    EXPECT_LT(double(work4), 6.0 * double(work)) << work << " then " << work4;
    EXPECT_EQ(model.mesh.triangle_count(), 1u);
}

// ---------------------------------------------------------------- the triangle limit

// A file of faces past the limit is refused from the scan that counts its corners,
// before tinyobj reads any of it: no byte is parsed whatever its size.
TEST(ObjGrowth, TheTriangleLimitIsCheckedBeforeParsing) {
    for (int faces : {2000, 8000}) {
        TempDir dir;
        std::string text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
        for (int i = 0; i < faces; ++i)
            text += i % 2 ? "f 1 2 3\n" : "f 1 2 3 4\n"; // a triangle, a quad: 3 per 2
        const std::string obj = dir.write("many.obj", text);
        ObjModel model;
        Diagnostics diag;
        ObjLoadStats stats;
        EXPECT_FALSE(load_obj(obj, "scene.json", "/objects/0/mesh", model, diag, {}, 1000, &stats));
        ASSERT_EQ(diag.size(), 1u) << diag.to_string();
        EXPECT_EQ(diag.items()[0].to_string(),
                  obj + ": more than 1000 triangles, the limit of one mesh (its faces make " +
                      std::to_string(faces / 2 * 3) +
                      ")\n    the mesh of scene.json: /objects/0/mesh");
        EXPECT_EQ(stats.parsed_bytes, 0u) << faces;
    }
}

} // namespace

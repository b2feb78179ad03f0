// OBJ/MTL import (issue 9): bump maps read as height maps unless their image is a
// normal map, texture options and their UV baking, ear clipping, what exporters
// write that tinyobj refuses, keys Lanterne ignores, and the sRGB flag of MTL colors.
#include "io/image_file.h"
#include "io/io.h"
#include "io/obj.h"
#include "reference/sampling.h"
#include "scene/scene.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace lanterne;
namespace fs = std::filesystem;
using test::TempDir;

// A w x h PNG of one color.
void write_png(const std::string& path, int w, int h, glm::u8vec3 color) {
    std::vector<std::uint8_t> pixels;
    for (int i = 0; i < w * h; ++i)
        pixels.insert(pixels.end(), {color.r, color.g, color.b, 255});
    std::string error;
    ASSERT_TRUE(write_png_atomic(path, w, h, 4, pixels.data(), &error)) << error;
}

const Material* find_material(const Scene& scene, const std::string& name) {
    for (const Material& m : scene.materials)
        if (m.name == name)
            return &m;
    return nullptr;
}

const Texture& texture_of(const Scene& scene, const Slot& slot) {
    return scene.textures.at(static_cast<std::size_t>(slot.texture));
}

bool noted(const LoadRecord& record, const std::string& text) {
    for (const Diagnostic& n : record.notes)
        if (n.to_string().find(text) != std::string::npos)
            return true;
    return false;
}

const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n";

// ---------------------------------------------------------------- bump maps

// map_bump is a height map by the MTL spec (a gray image); the normal map is derived
// from it, -bm scales the derived slopes and the parallax. An RGB normal map stored
// under map_bump (mean near (0.5, 0.5, 1)) is read as the normal map it is.
TEST(MtlBump, GrayIsHeightNormalLikeIsNormal) {
    TempDir dir;
    write_png(dir.path("gray.png"), 4, 4, {128, 128, 128});
    write_png(dir.path("nm.png"), 4, 4, {128, 128, 250});
    write_png(dir.path("kn.png"), 4, 4, {128, 128, 255});
    const std::string mtl = dir.write("m.mtl", "newmtl h\n"
                                               "map_bump -bm 0.5 gray.png\n"
                                               "newmtl n\n"
                                               "bump nm.png\n"
                                               "newmtl k\n"
                                               "map_Kn kn.png\n");
    dir.write("m.obj", std::string("mtllib m.mtl\n") + kTriangle +
                           "usemtl h\nf 1/1 2/2 3/3\nusemtl n\nf 1/1 3/3 2/2\n"
                           "usemtl k\nf 2/2 3/3 1/1\n");
    const std::string file = dir.write("scene.json", R"({"objects": [{"mesh": "m.obj"}]})");
    Diagnostics diag;
    LoadRecord record;
    Scene s = load_scene(file, diag, {}, &record);
    ASSERT_TRUE(diag.empty()) << diag.to_string();

    const Material* h = find_material(s, "m/h");
    ASSERT_TRUE(h);
    ASSERT_TRUE(h->height.is_texture());
    EXPECT_FALSE(texture_of(s, h->height).from_height);
    EXPECT_EQ(texture_of(s, h->height).path, dir.path("gray.png"));
    ASSERT_TRUE(h->normal.is_texture());
    const Texture& derived = texture_of(s, h->normal);
    EXPECT_TRUE(derived.from_height);
    EXPECT_FLOAT_EQ(derived.height_strength, 1.0f); // 2 x -bm 0.5
    EXPECT_FLOAT_EQ(h->parallax_scale, Material{}.parallax_scale * 0.5f);
    EXPECT_FLOAT_EQ(h->parallax_bias, Material{}.parallax_bias * 0.5f);
    // Flat gray: the derived normal map is (0.5, 0.5, 1), not the gray itself.
    ASSERT_FALSE(derived.image.empty());
    EXPECT_GT(derived.image.rgba[2], 250);
    EXPECT_FALSE(texture_of(s, h->height).srgb);

    const Material* n = find_material(s, "m/n");
    ASSERT_TRUE(n);
    ASSERT_TRUE(n->normal.is_texture());
    EXPECT_FALSE(texture_of(s, n->normal).from_height);
    EXPECT_EQ(texture_of(s, n->normal).path, dir.path("nm.png"));
    EXPECT_FALSE(n->height.present());

    const Material* k = find_material(s, "m/k");
    ASSERT_TRUE(k);
    ASSERT_TRUE(k->normal.is_texture());
    EXPECT_EQ(texture_of(s, k->normal).path, dir.path("kn.png"));

    EXPECT_TRUE(noted(record, mtl + ":2: map_bump \"gray.png\" read as a height map"));
    EXPECT_TRUE(noted(record, mtl + ":4: bump \"nm.png\" read as a normal map (its mean color is "
                                    "(0.50, 0.50, 0.98))"));
}

// ---------------------------------------------------------------- options

TEST(MtlOptions, ClampBumpMultiplierScaleOffsetAndWarnings) {
    TempDir dir;
    const std::string mtl = dir.write("o.mtl", "newmtl a\n"
                                               "map_Kd -clamp on -s 2 3 -o 0.25 0.5 d.png\n"
                                               "map_bump -bm 0.5 -foo 3 -mm 0 1 h.png\n"
                                               "map_Ks -s 4 4 g.png\n"
                                               "map_Ke -foo e.png\n");
    const std::string obj =
        dir.write("o.obj", std::string("mtllib o.mtl\n") + kTriangle + "usemtl a\nf 1/1 2/2 3/3\n");
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(obj, "s", "", model, diag)) << diag.to_string();
    ASSERT_EQ(model.materials.size(), 1u);
    const MtlMaterial& a = model.materials[0];
    EXPECT_TRUE(a.diffuse_map.clamp);
    EXPECT_EQ(a.diffuse_map.path, dir.path("d.png"));
    EXPECT_EQ(a.diffuse_map.uv_scale, glm::vec2(2, 3));
    EXPECT_EQ(a.diffuse_map.uv_offset, glm::vec2(0.25f, 0.5f));
    EXPECT_FALSE(a.bump_map.clamp);
    EXPECT_FLOAT_EQ(a.bump_map.bump_multiplier, 0.5f);
    EXPECT_EQ(a.bump_map.name, "h.png"); // not "-foo 3 -mm 0 1 h.png", as tinyobj reads it
    EXPECT_EQ(a.emissive_map.name, "e.png");
    EXPECT_EQ(a.uv_scale, glm::vec2(2, 3)); // the diffuse map's
    EXPECT_EQ(a.uv_offset, glm::vec2(0.25f, 0.5f));

    // -s/-o baked on request: uv * (2, 3) + (0.25, 0.5).
    for (const Vertex& v : model.mesh.vertices)
        EXPECT_EQ(v.uv, glm::vec2(v.position));
    EXPECT_TRUE(apply_mtl_uv_transforms(model.materials, model.mesh));
    for (const Vertex& v : model.mesh.vertices) {
        const glm::vec2 original = glm::vec2(v.position); // positions equal the UVs here
        EXPECT_EQ(v.uv, original * glm::vec2(2, 3) + glm::vec2(0.25f, 0.5f));
    }

    std::string warnings = diag.warnings_to_string();
    EXPECT_NE(warnings.find(mtl + ":3: unknown texture option -foo; ignored (2 times)"),
              std::string::npos)
        << warnings;
    EXPECT_NE(warnings.find(mtl + ":3: texture option -mm is not supported; ignored"),
              std::string::npos)
        << warnings;
    // Every other map of the material disagrees with map_Kd's transform.
    EXPECT_NE(warnings.find(mtl + ":4: the -s/-o of map_Ks differ from those of map_Kd (line 2)"),
              std::string::npos)
        << warnings;
}

// A vertex shared by submeshes whose materials transform UVs differently is
// duplicated; one whose material does not transform keeps its UVs.
TEST(MtlOptions, UvBakingDuplicatesSharedVertices) {
    TempDir dir;
    dir.write("u.mtl", "newmtl plain\nKd 1 1 1\nnewmtl tiled\nmap_Kd -s 2 2 -o 1 0 t.png\n");
    const std::string obj = dir.write("u.obj", "mtllib u.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\n"
                                               "v 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                               "usemtl plain\nf 1/1 2/2 3/3\n"
                                               "usemtl tiled\nf 1/1 3/3 4/4\n");
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(obj, "s", "", model, diag)) << diag.to_string();
    EXPECT_EQ(model.mesh.vertices.size(), 4u);
    ASSERT_TRUE(apply_mtl_uv_transforms(model.materials, model.mesh));
    const Mesh& m = model.mesh;
    ASSERT_EQ(m.submeshes.size(), 2u);
    EXPECT_EQ(m.vertices.size(), 6u); // 4 corners, the 2 shared ones copied
    auto uvs_of = [&](const Submesh& sub) {
        std::vector<std::pair<glm::vec2, glm::vec2>> out; // (position.xy, uv)
        for (std::uint32_t k = sub.first_index; k < sub.first_index + sub.index_count; ++k) {
            const Vertex& v = m.vertices[m.indices[k]];
            out.emplace_back(glm::vec2(v.position), v.uv);
        }
        return out;
    };
    for (auto [xy, uv] : uvs_of(m.submeshes[0]))
        EXPECT_EQ(uv, xy);
    for (auto [xy, uv] : uvs_of(m.submeshes[1]))
        EXPECT_EQ(uv, xy * 2.0f + glm::vec2(1, 0));
}

// The MTL's -s/-o are its materials': an object drawn with the MTL materials gets
// them, one with a JSON material the file's UVs, whichever comes first.
TEST(MtlOptions, UvTransformsReachOnlyTheObjectsDrawnWithTheMtl) {
    TempDir dir;
    write_png(dir.path("t.png"), 2, 2, {200, 100, 50});
    dir.write("u.mtl", "newmtl tiled\nmap_Kd -s 2 2 -o 1 0 t.png\n");
    dir.write("u.obj", std::string("mtllib u.mtl\n") + kTriangle + "usemtl tiled\nf 1/1 2/2 3/3\n");
    for (bool mtl_first : {true, false}) {
        const std::string mtl_object = R"({"mesh": "u.obj", "name": "mtl"})";
        const std::string own_object = R"({"mesh": "u.obj", "name": "own", "material": "m"})";
        const std::string file =
            dir.write("scene.json", R"({"materials": {"m": {"diffuse": "t.png"}}, "objects": [)" +
                                        (mtl_first ? mtl_object + ", " + own_object
                                                   : own_object + ", " + mtl_object) +
                                        "]}");
        Diagnostics diag;
        Scene s;
        ASSERT_NO_THROW(s = load_scene(file, diag)) << "MTL object first: " << mtl_first;
        ASSERT_TRUE(diag.empty()) << diag.to_string();
        ASSERT_EQ(s.meshes.size(), 2u);
        for (const Object& o : s.objects) {
            const Mesh& mesh = s.meshes.at(std::size_t(o.mesh));
            const bool transformed = o.name == "mtl";
            for (const Vertex& v : mesh.vertices) {
                const glm::vec2 file_uv(v.position); // positions equal the UVs here
                EXPECT_EQ(v.uv, transformed ? file_uv * 2.0f + glm::vec2(1, 0) : file_uv)
                    << o.name << ", MTL object first: " << mtl_first;
            }
        }
    }
    // With no object of its own material, the one mesh is transformed in place.
    const std::string file = dir.write("alone.json", R"({"objects": [{"mesh": "u.obj"}]})");
    Diagnostics diag;
    Scene s = load_scene(file, diag);
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].vertices[1].uv, glm::vec2(3, 0));
}

// MTL -clamp on reaches the scene's Texture; the reference then clamps to the edge.
TEST(MtlOptions, ClampReachesTheTextureAndTheReferenceClamps) {
    TempDir dir;
    write_png(dir.path("c.png"), 2, 2, {200, 100, 50});
    dir.write("c.mtl", "newmtl a\nmap_Kd -clamp on c.png\n");
    dir.write("c.obj", std::string("mtllib c.mtl\n") + kTriangle + "usemtl a\nf 1/1 2/2 3/3\n");
    const std::string file = dir.write("scene.json", R"({"objects": [{"mesh": "c.obj"}]})");
    Diagnostics diag;
    Scene s = load_scene(file, diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    const Material* a = find_material(s, "c/a");
    ASSERT_TRUE(a && a->diffuse.is_texture());
    EXPECT_TRUE(texture_of(s, a->diffuse).clamp);

    // Left column black, right column white: at u = 0 the repeating sampler blends
    // in the right edge, the clamping one does not.
    Image image;
    image.width = 2;
    image.height = 1;
    image.rgba = {0, 0, 0, 255, 255, 255, 255, 255};
    EXPECT_NEAR(reference::sample_texture(&image, {0.0, 0.5}).r, 0.5, 1e-9);
    EXPECT_NEAR(reference::sample_texture(&image, {0.0, 0.5}, {false, true}).r, 0.0, 1e-9);
    EXPECT_NEAR(reference::sample_texture(&image, {1.0, 0.5}, {false, true}).r, 1.0, 1e-9);
}

// ---------------------------------------------------------------- ear clipping

double area_of(const Mesh& m, glm::dvec3* winding) {
    double area = 0.0;
    *winding = glm::dvec3(0.0);
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        glm::dvec3 p[3];
        for (int k = 0; k < 3; ++k)
            p[k] = glm::dvec3(m.vertices[m.indices[3 * t + k]].position);
        glm::dvec3 c = glm::cross(p[1] - p[0], p[2] - p[0]);
        area += glm::length(c) / 2.0;
        *winding += c;
    }
    return area;
}

// The polygon's own area and normal (Newell), from the OBJ's positions in order.
double polygon_area(const std::vector<glm::dvec3>& points, glm::dvec3* normal) {
    *normal = glm::dvec3(0.0);
    for (std::size_t i = 0; i < points.size(); ++i)
        *normal += glm::cross(points[i], points[(i + 1) % points.size()]);
    double twice = glm::length(*normal);
    *normal /= twice;
    return twice / 2.0;
}

void expect_exact_cover(const Mesh& m, const std::vector<glm::dvec3>& points) {
    glm::dvec3 normal;
    const double expected = polygon_area(points, &normal);
    glm::dvec3 winding;
    EXPECT_NEAR(area_of(m, &winding), expected, 1e-6 * expected);
    // n - 2, less one for each vertex that became flat as ears were cut (its
    // triangle would have no area).
    EXPECT_LE(m.triangle_count(), points.size() - 2);
    EXPECT_GE(m.triangle_count(), 1u);
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        glm::dvec3 p[3];
        for (int k = 0; k < 3; ++k)
            p[k] = glm::dvec3(m.vertices[m.indices[3 * t + k]].position);
        EXPECT_GT(glm::dot(glm::cross(p[1] - p[0], p[2] - p[0]), normal), 0.0)
            << "triangle " << t << " is wound against the polygon";
    }
}

TEST(ObjEarClipping, ConcavePolygonsAreCoveredExactlyInTheirWinding) {
    TempDir dir;
    // A comb (deep notches, reflex vertices) and a concave quad (a dart), in the XZ
    // plane and wound clockwise seen from +Y, so no axis-aligned shortcut applies.
    const std::vector<glm::dvec3> comb = {{0, 0, 0}, {0, 0, 3}, {1, 0, 3}, {1, 0, 1},
                                          {2, 0, 1}, {2, 0, 3}, {3, 0, 3}, {3, 0, 1},
                                          {4, 0, 1}, {4, 0, 3}, {5, 0, 3}, {5, 0, 0}};
    const std::vector<glm::dvec3> dart = {{0, 0, 0}, {2, 0, 1}, {0, 0, 2}, {0.5, 0, 1}};
    for (const auto* points : {&comb, &dart}) {
        std::string text;
        for (const glm::dvec3& p : *points)
            text += "v " + std::to_string(p.x) + " " + std::to_string(p.y) + " " +
                    std::to_string(p.z) + "\n";
        text += "f";
        for (std::size_t i = 1; i <= points->size(); ++i)
            text += " " + std::to_string(i);
        ObjModel model;
        Diagnostics diag;
        ASSERT_TRUE(load_obj(dir.write("p.obj", text + "\n"), "s", "", model, diag))
            << diag.to_string();
        SCOPED_TRACE(points->size());
        expect_exact_cover(model.mesh, *points);
    }
}

// Zero-width parts (a spike out and back along one line, a repeated corner, a
// straight run) cover nothing: no triangle may reach outside the polygon for them.
TEST(ObjEarClipping, ZeroWidthSpikesAndRepeatedCornersCoverNothing) {
    const std::vector<std::vector<glm::dvec2>> polygons = {
        {{0, 0}, {2, 0}, {2, 2}, {1, 2}, {1, 4}, {1, 2}, {0, 2}},         // an antenna
        {{0, 0}, {2, 0}, {2, 1}, {3, 1}, {2, 1}, {2, 2}, {0, 2}},         // a spike to the side
        {{0, 0}, {1, 0}, {2, 0}, {2, 2}, {2, 2}, {1, 1}, {0, 2}, {0, 1}}, // straight runs, a repeat
    };
    TempDir dir;
    for (const std::vector<glm::dvec2>& polygon : polygons) {
        std::string text;
        double expected = 0.0; // shoelace
        for (std::size_t i = 0; i < polygon.size(); ++i) {
            const glm::dvec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
            expected += 0.5 * (a.x * b.y - a.y * b.x);
            text += "v " + std::to_string(a.x) + " " + std::to_string(a.y) + " 0\n";
        }
        text += "f";
        for (std::size_t i = 1; i <= polygon.size(); ++i)
            text += " " + std::to_string(i);
        ObjModel model;
        Diagnostics diag;
        ASSERT_TRUE(load_obj(dir.write("spike.obj", text + "\n"), "s", "", model, diag))
            << diag.to_string();
        const Mesh& m = model.mesh;
        double covered = 0.0;
        for (std::size_t t = 0; t < m.indices.size(); t += 3) {
            const glm::vec3 a = m.vertices[m.indices[t]].position;
            const glm::vec3 b = m.vertices[m.indices[t + 1]].position;
            const glm::vec3 c = m.vertices[m.indices[t + 2]].position;
            const double area = 0.5 * glm::cross(b - a, c - a).z;
            EXPECT_GT(area, 0.0) << "triangle " << t / 3 << " of " << polygon.size() << "-gon";
            covered += std::abs(area);
        }
        EXPECT_NEAR(covered, expected, 1e-6) << polygon.size() << "-gon";
    }
}

// tinyobj stores a face's corner count in a byte: polygons of 256 corners and more
// must still be read whole, and the faces after them left intact.
TEST(ObjEarClipping, PolygonsOfMoreThan255Corners) {
    for (int corners : {255, 256, 300}) {
        std::string text;
        for (int i = 0; i < corners; ++i) {
            const double a = 2.0 * 3.14159265358979 * i / corners;
            text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
        }
        text += "v 5 0 0\nv 6 0 0\nv 5 1 0\nf";
        for (int i = 1; i <= corners; ++i)
            text += " " + std::to_string(i);
        text += "\nf " + std::to_string(corners + 1) + " " + std::to_string(corners + 2) + " " +
                std::to_string(corners + 3) + "\n";
        TempDir dir;
        ObjModel model;
        Diagnostics diag;
        ASSERT_TRUE(load_obj(dir.write("big.obj", text), "s", "", model, diag))
            << corners << ": " << diag.to_string();
        const Mesh& m = model.mesh;
        EXPECT_EQ(m.triangle_count(), std::size_t(corners - 2 + 1)) << corners;
        // The last triangle is the separate one, whole.
        const std::size_t last = m.indices.size() - 3;
        double area = 0.0;
        for (std::size_t t = 0; t < last; t += 3) {
            const glm::vec3 a = m.vertices[m.indices[t]].position;
            const glm::vec3 b = m.vertices[m.indices[t + 1]].position;
            const glm::vec3 c = m.vertices[m.indices[t + 2]].position;
            area += 0.5 * glm::cross(b - a, c - a).z;
        }
        EXPECT_NEAR(area, 0.5 * corners * std::sin(2.0 * 3.14159265358979 / corners), 1e-4)
            << corners;
        for (int k = 0; k < 3; ++k)
            EXPECT_GE(m.vertices[m.indices[last + k]].position.x, 5.0f) << corners;
    }
}

// Debian's assimp-testmodels: a concave 66-gon from LightWave.
TEST(ObjEarClipping, AssimpConcavePolygon) {
    const std::string path = "/usr/share/assimp/models/OBJ/concave_polygon.obj";
    if (!fs::exists(path))
        GTEST_SKIP() << path << " is not installed (assimp-testmodels)";
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(path, "s", "", model, diag)) << diag.to_string();
    std::vector<glm::dvec3> points;
    std::ifstream in(path);
    std::string line;
    std::vector<glm::dvec3> positions;
    std::vector<int> face;
    while (std::getline(in, line)) {
        std::istringstream words(line);
        std::string key;
        words >> key;
        if (key == "v") {
            glm::dvec3 p;
            words >> p.x >> p.y >> p.z;
            positions.push_back(p);
        } else if (key == "f") {
            std::string corner;
            while (words >> corner)
                face.push_back(std::stoi(corner));
        }
    }
    for (int index : face)
        points.push_back(positions[static_cast<std::size_t>(index - 1)]);
    ASSERT_EQ(points.size(), 66u);
    expect_exact_cover(model.mesh, points);
}

// ---------------------------------------------------------------- what exporters write

TEST(ObjText, ContinuationLinesAndTrailingSlashesAreRead) {
    TempDir dir;
    const std::string obj = dir.write("x.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                               "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                               "f 1/1/ 2/2/ \\\n  3/3/ \\\n 4/4/\n"
                                               "f 1/1 3/3 0\n");
    ObjModel model;
    Diagnostics diag;
    EXPECT_FALSE(load_obj(obj, "s", "", model, diag));
    // tinyobj's own message names the line: the file's line, continuations counted.
    EXPECT_TRUE(diag.contains("line 12")) << diag.to_string();

    dir.write("x.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                       "f 1/1/ 2/2/ \\\n  3/3/ \\\n 4/4/\n");
    Diagnostics ok;
    ASSERT_TRUE(load_obj(obj, "s", "", model, ok)) << ok.to_string();
    EXPECT_EQ(model.mesh.triangle_count(), 2u);
    for (const Vertex& v : model.mesh.vertices)
        EXPECT_EQ(v.uv, glm::vec2(v.position));
}

// ---------------------------------------------------------------- ignored keys

TEST(MtlIgnored, OneNotePerKeyPerFileWithFirstLineAndCount) {
    TempDir dir;
    const std::string mtl = dir.write("i.mtl", "newmtl a\nKa 1 1 1\nd 1\nillum 2\nPr 0.5\n"
                                               "newmtl b\nKa 0 0 0\nmap_d alpha.png\nKd 1 0 0\n");
    const std::string obj =
        dir.write("i.obj", std::string("mtllib i.mtl\n") + kTriangle + "usemtl a\nf 1 2 3\n");
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(obj, "s", "", model, diag)) << diag.to_string();
    EXPECT_TRUE(diag.warnings().empty()) << diag.warnings_to_string();
    std::vector<std::string> notes;
    for (const Diagnostic& n : model.notes)
        notes.push_back(n.to_string());
    EXPECT_EQ(notes, (std::vector<std::string>{
                         mtl + ":2: Ka is not used by Lanterne; ignored (2 times)",
                         mtl + ":5: Pr is not used by Lanterne; ignored",
                         mtl + ":3: d is not used by Lanterne; ignored",
                         mtl + ":4: illum is not used by Lanterne; ignored",
                         mtl + ":8: map_d is not used by Lanterne; ignored",
                     }));
}

// ---------------------------------------------------------------- sRGB

// Color maps from an MTL follow the scene's texture encoding; normal and height
// maps are data, never sRGB.
TEST(MtlColor, ColorSlotsFollowTheSceneEncoding) {
    TempDir dir;
    for (const char* name : {"d.png", "s.png", "e.png", "h.png"})
        write_png(dir.path(name), 2, 2, {90, 90, 90});
    dir.write("c.mtl", "newmtl a\nmap_Kd d.png\nmap_Ks s.png\nmap_Ke e.png\nbump h.png\n");
    dir.write("c.obj", std::string("mtllib c.mtl\n") + kTriangle + "usemtl a\nf 1/1 2/2 3/3\n");
    const std::string file = dir.write("scene.json", R"({"objects": [{"mesh": "c.obj"}]})");
    for (ColorEncoding encoding : {ColorEncoding::Linear, ColorEncoding::Srgb}) {
        Diagnostics diag;
        LoadRecord record;
        Scene s = parse_scene(file, diag, {}, &record);
        s.color.textures = encoding;
        load_scene_assets(s, diag, record);
        ASSERT_TRUE(diag.empty()) << diag.to_string();
        const Material* a = find_material(s, "c/a");
        ASSERT_TRUE(a);
        const bool srgb = encoding == ColorEncoding::Srgb;
        for (const Slot* slot : {&a->diffuse, &a->gloss, &a->emissive}) {
            ASSERT_TRUE(slot->is_texture());
            EXPECT_EQ(texture_of(s, *slot).srgb, srgb);
        }
        EXPECT_FALSE(texture_of(s, a->height).srgb);
        EXPECT_FALSE(texture_of(s, a->normal).srgb);
    }
}

// ---------------------------------------------------------------- vertex colours

// `v x y z r g b` (MeshLab, trimesh, scanners): one colour per vertex, kept in the
// mesh; `v x y z r g b a`: the alpha ignored; `v x y z w`: a weight, no colour.
// Before issue 21 every colour was dropped.
TEST(ObjColors, SixAndSevenNumbersAreAColourFourAreAWeight) {
    TempDir dir;
    const std::string six = dir.write("six.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 0.5\n"
                                                 "f 1 2 3\n");
    const std::string seven =
        dir.write("seven.obj", "v 0 0 0 1 0 0 1\nv 1 0 0 0 1 0 0.5\nv 0 1 0 0 0 0.5 0\n"
                               "f 1 2 3\n");
    for (const std::string& obj : {six, seven}) {
        SCOPED_TRACE(obj);
        ObjModel model;
        Diagnostics diag;
        ASSERT_TRUE(load_obj(obj, "s", "", model, diag)) << diag.to_string();
        EXPECT_TRUE(diag.warnings().empty()) << diag.to_string();
        const Mesh& mesh = model.mesh;
        ASSERT_TRUE(mesh.has_colors());
        ASSERT_EQ(mesh.colors.size(), mesh.vertices.size());
        for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
            const glm::vec3 p = mesh.vertices[i].position;
            const glm::vec3 expected = p == glm::vec3(0, 0, 0)   ? glm::vec3(1, 0, 0)
                                       : p == glm::vec3(1, 0, 0) ? glm::vec3(0, 1, 0)
                                                                 : glm::vec3(0, 0, 0.5f);
            EXPECT_EQ(mesh.colors[i], expected) << i;
        }
    }
    const std::string weight = dir.write("w.obj", "v 0 0 0 1\nv 1 0 0 1\nv 0 1 0 1\nf 1 2 3\n");
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(weight, "s", "", model, diag)) << diag.to_string();
    EXPECT_FALSE(model.mesh.has_colors());
    EXPECT_TRUE(diag.warnings().empty()) << diag.to_string();
    // And a file without colours carries none: its programs are those of before.
    const std::string plain = dir.write("p.obj", std::string(kTriangle) + "f 1/1 2/2 3/3\n");
    ASSERT_TRUE(load_obj(plain, "s", "", model, diag)) << diag.to_string();
    EXPECT_FALSE(model.mesh.has_colors());
}

// Some vertices with a colour, some without: the missing ones are white, and the
// load says so at the first one's line.
TEST(ObjColors, MissingColoursAreWhiteWithAWarningAtTheFirst) {
    TempDir dir;
    const std::string obj = dir.write("partial.obj", "v 0 0 0 0.2 0.4 0.6\nv 1 0 0\nv 0 1 0 1 1 0\n"
                                                     "v 1 1 0\nf 1 2 3\nf 2 4 3\n");
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(obj, "s", "", model, diag)) << diag.to_string();
    ASSERT_EQ(diag.warnings().size(), 1u) << diag.to_string();
    const std::string w = diag.warnings()[0].to_string();
    EXPECT_NE(w.find(obj + ":2"), std::string::npos) << w;
    EXPECT_NE(w.find("2 of 4 vertices have no colour (the first, vertex 2, here) where the others "
                     "have one; they are white"),
              std::string::npos)
        << w;
    const Mesh& mesh = model.mesh;
    ASSERT_EQ(mesh.colors.size(), mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const glm::vec3 p = mesh.vertices[i].position;
        const glm::vec3 expected = p == glm::vec3(0, 0, 0)   ? glm::vec3(0.2f, 0.4f, 0.6f)
                                   : p == glm::vec3(0, 1, 0) ? glm::vec3(1, 1, 0)
                                                             : glm::vec3(1.0f);
        EXPECT_EQ(mesh.colors[i], expected) << i;
    }
}

// A colour that is not a number has nothing to clamp to: the load is refused as for a
// position, but the message says it is the colour, of which vertex, at which line
// (before: "has a coordinate that is not a finite number at line 3 (nan)").
TEST(ObjColors, ANonFiniteColourIsRefusedWithItsVertexAndLine) {
    TempDir dir;
    for (const char* bad : {"nan", "inf", "-inf"}) {
        SCOPED_TRACE(bad);
        const std::string obj =
            dir.write("nan.obj", std::string("# scanned\nv 0 0 0 1 1 1\nv 1 0 0 1 ") + bad +
                                     " 1\nv 0 1 0 1 1 1\nf 1 2 3\n");
        ObjModel model;
        Diagnostics diag;
        EXPECT_FALSE(load_obj(obj, "s", "", model, diag));
        EXPECT_TRUE(diag.contains("vertex 2 has a colour that is not a finite number (" +
                                  std::string(bad) + ")"))
            << diag.to_string();
        EXPECT_FALSE(diag.contains("coordinate")) << diag.to_string();
    }
    // A position's is the position's, at its line.
    const std::string obj =
        dir.write("p.obj", "v 0 nan 0 1 1 1\nv 1 0 0 1 1 1\nv 0 1 0 1 1 1\nf 1 2 3\n");
    ObjModel model;
    Diagnostics diag;
    EXPECT_FALSE(load_obj(obj, "s", "", model, diag));
    EXPECT_TRUE(diag.contains("p.obj:1: a coordinate is not a finite number (nan)"))
        << diag.to_string();
    EXPECT_FALSE(diag.contains("colour")) << diag.to_string();
}

// Beyond 0..1 by more than half an 8-bit step: clamped, and warned with the first
// vertex and a hint when the file looks written in 0..255. Within it: silent.
TEST(ObjColors, ColoursOutsideZeroToOneAreClampedWithAWarning) {
    TempDir dir;
    const std::string obj =
        dir.write("c.obj", "v 0 0 0 1.001 0 -0.001\nv 1 0 0 1.01 0 0\nv 0 1 0 255 128 0\n"
                           "v 1 1 0 0 0 200\nf 1 2 3\nf 2 4 3\n");
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(obj, "s", "", model, diag)) << diag.to_string();
    ASSERT_EQ(diag.warnings().size(), 1u) << diag.to_string();
    const std::string w = diag.warnings()[0].to_string();
    EXPECT_NE(w.find(obj + ":2"), std::string::npos) << w;
    EXPECT_NE(w.find("3 vertices have a colour outside 0..1 (the first, vertex 2, here); clamped "
                     "(written as 0..255? OBJ colours are 0..1)"),
              std::string::npos)
        << w;
    for (const glm::vec3& c : model.mesh.colors) {
        EXPECT_GE(std::min({c.r, c.g, c.b}), 0.0f);
        EXPECT_LE(std::max({c.r, c.g, c.b}), 1.0f);
    }
}

// OBJ colours are display colours: decoded from sRGB when the scene's colour textures
// are sRGB, taken as they are when linear (the reference reads the same mesh).
TEST(ObjColors, ColoursFollowTheSceneTextureEncoding) {
    TempDir dir;
    dir.write("c.obj", "v 0 0 0 0.5 0.5 0.5\nv 1 0 0 0.5 0.5 0.5\nv 0 1 0 0.5 0.5 0.5\nf 1 2 3\n");
    for (const char* encoding : {"linear", "srgb"}) {
        SCOPED_TRACE(encoding);
        const std::string file = dir.write(
            "scene.json",
            std::string(R"({"color": {"textures": ")") + encoding +
                R"("}, "objects": [{"mesh": "c.obj"}], "lights": [{"position": [0, 0, 1]}], "camera": {"position": [0, 0, 3], "target": [0, 0, 0]}})");
        Diagnostics diag;
        Scene s = load_scene(file, diag);
        ASSERT_TRUE(diag.empty()) << diag.to_string();
        ASSERT_EQ(s.meshes.size(), 1u);
        ASSERT_TRUE(s.meshes[0].has_colors());
        const float expected = std::string(encoding) == "srgb" ? 0.21404114f : 0.5f;
        for (const glm::vec3& c : s.meshes[0].colors)
            EXPECT_NEAR(c.g, expected, 1e-6f);
    }
}

} // namespace

#include "io/image_file.h"
#include "io/obj.h"

#include <gtest/gtest.h>

// The compiled libstb carries the implementation: never define STB_*_IMPLEMENTATION.
#include <stb/stb_image_write.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <tuple>

#include <unistd.h>

using namespace lanterne;
namespace fs = std::filesystem;

namespace {

const fs::path kAssets = fs::path(LANTERNE_TEST_DATA) / "assets";

// A fresh directory per test, removed afterwards.
class AssetsTemp : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("lanterne_assets_" + std::to_string(::getpid()) + "_" +
                                            info->test_suite_name() + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    std::string write_text(const std::string& name, const std::string& text) const {
        std::ofstream(path(name), std::ios::binary) << text;
        return path(name);
    }
    fs::path dir_;
};

std::vector<char> read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<char>((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
}

void expect_vec(const glm::vec3& actual, const glm::vec3& expected, float eps = 1e-5f) {
    EXPECT_NEAR(actual.x, expected.x, eps);
    EXPECT_NEAR(actual.y, expected.y, eps);
    EXPECT_NEAR(actual.z, expected.z, eps);
}

Image make_image(int w, int h) {
    Image img;
    img.width = w;
    img.height = h;
    img.rgba.assign(static_cast<std::size_t>(w) * h * 4, 255);
    return img;
}

glm::vec3 decode_normal(const Image& img, int x, int y) {
    return glm::vec3(img.texel(x, y)) * 2.0f - 1.0f;
}

} // namespace

// ---------------------------------------------------------------- images

using ImageTest = AssetsTemp;

TEST_F(ImageTest, LoadsRgbPngAsRgbaTopRowFirst) {
    const std::uint8_t rgb[] = {255, 0,  0,  0,  255, 0,  0,  0,  255, // top row
                                10,  20, 30, 40, 50,  60, 70, 80, 90};
    ASSERT_TRUE(stbi_write_png(path("rgb.png").c_str(), 3, 2, 3, rgb, 9));
    Diagnostics diag;
    Image img = load_image(path("rgb.png"), "scene.json", "/materials/a/diffuse", diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    ASSERT_EQ(img.width, 3);
    ASSERT_EQ(img.height, 2);
    ASSERT_EQ(img.rgba.size(), 24u);
    const std::vector<std::uint8_t> expected = {255, 0,  0,   255, 0,  255, 0,  255,
                                                0,   0,  255, 255, 10, 20,  30, 255,
                                                40,  50, 60,  255, 70, 80,  90, 255};
    EXPECT_EQ(img.rgba, expected);
    EXPECT_EQ(img.texel(0, 0), glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(img.texel(2, 0), glm::vec4(0, 0, 1, 1));
}

TEST_F(ImageTest, GrayAndGrayAlphaExpandToRgba) {
    const std::uint8_t gray[] = {0, 128, 255, 7};
    ASSERT_TRUE(stbi_write_png(path("g.png").c_str(), 2, 2, 1, gray, 2));
    const std::uint8_t ga[] = {100, 50};
    ASSERT_TRUE(stbi_write_png(path("ga.png").c_str(), 1, 1, 2, ga, 2));
    Diagnostics diag;
    Image g = load_image(path("g.png"), "f", "", diag);
    Image a = load_image(path("ga.png"), "f", "", diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    EXPECT_EQ(g.rgba, (std::vector<std::uint8_t>{0, 0, 0, 255, 128, 128, 128, 255, 255, 255, 255,
                                                 255, 7, 7, 7, 255}));
    EXPECT_EQ(a.rgba, (std::vector<std::uint8_t>{100, 100, 100, 50}));
}

TEST_F(ImageTest, MissingFileIsReported) {
    Diagnostics diag;
    std::string missing = path("nope.png");
    Image img = load_image(missing, "scene.json", "/materials/wall/normal", diag);
    EXPECT_TRUE(img.empty());
    ASSERT_EQ(diag.size(), 1u);
    EXPECT_EQ(diag.items()[0].file, "scene.json");
    EXPECT_EQ(diag.items()[0].path, "/materials/wall/normal");
    EXPECT_EQ(diag.items()[0].message, "cannot read image \"" + missing + "\": no such file");
}

TEST_F(ImageTest, DirectoryIsReported) {
    Diagnostics diag;
    EXPECT_TRUE(load_image(dir_.string(), "f", "", diag).empty());
    EXPECT_TRUE(diag.contains("cannot read image")) << diag.to_string();
}

TEST_F(ImageTest, TruncatedPngCannotBeDecoded) {
    std::vector<std::uint8_t> pixels(64 * 64 * 3);
    for (std::size_t i = 0; i < pixels.size(); ++i)
        pixels[i] = static_cast<std::uint8_t>(i * 7 + i / 13);
    ASSERT_TRUE(stbi_write_png(path("full.png").c_str(), 64, 64, 3, pixels.data(), 64 * 3));
    std::vector<char> bytes = read_bytes(path("full.png"));
    ASSERT_GT(bytes.size(), 100u);
    std::ofstream(path("cut.png"), std::ios::binary).write(bytes.data(), bytes.size() / 2);

    Diagnostics diag;
    Image img = load_image(path("cut.png"), "scene.json", "/x", diag);
    EXPECT_TRUE(img.empty());
    ASSERT_EQ(diag.size(), 1u);
    EXPECT_TRUE(diag.contains("cannot decode image \"" + path("cut.png") + "\": "))
        << diag.to_string();
}

TEST_F(ImageTest, NotAnImageOrEmptyCannotBeDecoded) {
    Diagnostics diag;
    EXPECT_TRUE(load_image(write_text("text.png", "hello, not a png\n"), "f", "", diag).empty());
    EXPECT_TRUE(load_image(write_text("empty.png", ""), "f", "", diag).empty());
    ASSERT_EQ(diag.size(), 2u);
    EXPECT_NE(diag.items()[0].message.find("cannot decode image"), std::string::npos);
    EXPECT_NE(diag.items()[1].message.find("cannot decode image"), std::string::npos);
}

TEST(ImageOps, TexelClampsCoordinates) {
    Image img = make_image(2, 2);
    img.rgba = {0, 0, 0, 0, 255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 51};
    EXPECT_EQ(img.texel(-5, -5), glm::vec4(0, 0, 0, 0));
    EXPECT_EQ(img.texel(9, 0), glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(img.texel(-1, 7), glm::vec4(0, 1, 0, 1));
    EXPECT_EQ(img.texel(1, 1), glm::vec4(0, 0, 1, 0.2f));
    EXPECT_EQ(Image{}.texel(0, 0), glm::vec4(0.0f));
}

TEST(ImageOps, FlipGreen) {
    Image img = make_image(2, 1);
    img.rgba = {1, 2, 3, 4, 5, 255, 7, 8};
    flip_green(img);
    EXPECT_EQ(img.rgba, (std::vector<std::uint8_t>{1, 253, 3, 4, 5, 0, 7, 8}));
}

TEST(ImageOps, DownscaledToFitHalvesOnlyTheLongAxes) {
    // 5x2 texels, red = 10 * x, green = 100 * y: a device limit of 2 halves the
    // width twice (5 -> 3 -> 2, the odd edge texel repeated) and leaves the height.
    Image image;
    image.width = 5;
    image.height = 2;
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 5; ++x)
            image.rgba.insert(image.rgba.end(),
                              {std::uint8_t(10 * x), std::uint8_t(100 * y), 7, 255});
    Image fitted = downscaled_to_fit(image, 2);
    ASSERT_EQ(fitted.width, 2);
    ASSERT_EQ(fitted.height, 2);
    // First halving: reds (0+10)/2=5, (20+30)/2=25, (40+40)/2=40; second: 15, 40.
    EXPECT_EQ(fitted.rgba[0], 15);
    EXPECT_EQ(fitted.rgba[4], 40);
    EXPECT_EQ(fitted.rgba[1], 0);
    EXPECT_EQ(fitted.rgba[8 + 1], 100); // second row keeps its own green
    EXPECT_EQ(fitted.rgba[2], 7);
    EXPECT_EQ(fitted.rgba[3], 255);
    // Already within the limit: unchanged.
    Image same = downscaled_to_fit(image, 8);
    EXPECT_EQ(same.width, 5);
    EXPECT_EQ(same.rgba, image.rgba);
}

TEST(ImageOps, NormalMapFromFlatHeightPointsUp) {
    Image h = make_image(4, 4);
    for (std::size_t i = 0; i < h.rgba.size(); ++i)
        h.rgba[i] = 100;
    Image n = normal_map_from_height(h);
    ASSERT_EQ(n.width, 4);
    ASSERT_EQ(n.height, 4);
    for (std::size_t i = 0; i < n.rgba.size(); i += 4) {
        EXPECT_EQ(n.rgba[i + 0], 128);
        EXPECT_EQ(n.rgba[i + 1], 128);
        EXPECT_EQ(n.rgba[i + 2], 255);
        EXPECT_EQ(n.rgba[i + 3], 255);
    }
}

TEST(ImageOps, NormalMapFromRampTiltsAgainstTheSlope) {
    // Height grows to the right (+u): the surface faces -u.
    const int w = 8, hgt = 8;
    Image right = make_image(w, hgt);
    Image down = make_image(w, hgt);
    for (int y = 0; y < hgt; ++y)
        for (int x = 0; x < w; ++x) {
            right.rgba[(y * w + x) * 4] = static_cast<std::uint8_t>(x * 30);
            down.rgba[(y * w + x) * 4] = static_cast<std::uint8_t>(y * 30); // grows downward = -v
        }
    const float strength = 2.0f;
    Image nr = normal_map_from_height(right, strength);
    Image nd = normal_map_from_height(down, strength);
    // Expected interior normal: slope 30/255 per texel, n = normalize(-s * strength, 0, 1).
    const float slope = 30.0f / 255.0f;
    glm::vec3 expected_r = glm::normalize(glm::vec3(-slope * strength, 0, 1));
    glm::vec3 expected_d = glm::normalize(glm::vec3(0, slope * strength, 1)); // faces +v (up)
    for (int y = 0; y < hgt; ++y)
        for (int x = 0; x < w; ++x) {
            glm::vec3 a = decode_normal(nr, x, y), b = decode_normal(nd, x, y);
            EXPECT_NEAR(glm::length(a), 1.0f, 0.02f);
            EXPECT_NEAR(glm::length(b), 1.0f, 0.02f);
            EXPECT_EQ(nr.rgba[(y * w + x) * 4 + 3], 255);
            if (x > 0 && x < w - 1)
                expect_vec(a, expected_r, 0.01f);
            if (y > 0 && y < hgt - 1)
                expect_vec(b, expected_d, 0.01f);
        }
    // Wrap-around: at the right edge the next texel is column 0 (a big drop), so the
    // surface there tilts towards +u.
    EXPECT_GT(decode_normal(nr, w - 1, 3).x, 0.5f);
    EXPECT_GT(decode_normal(nr, 0, 3).x, 0.5f);
    EXPECT_LT(decode_normal(nd, 3, 0).y, -0.5f);
    // Exact encoding of the interior value.
    EXPECT_EQ(nr.rgba[(3 * w + 3) * 4 + 0],
              static_cast<std::uint8_t>(std::round((expected_r.x * 0.5f + 0.5f) * 255.0f)));
    EXPECT_TRUE(normal_map_from_height(Image{}).empty());
}

TEST_F(ImageTest, WritePngAtomicLeavesNoTemporary) {
    const std::uint8_t px[] = {1, 2, 3, 4, 5, 6, 7, 8};
    std::string error = "stale";
    std::string out = path("out.png");
    ASSERT_TRUE(write_png_atomic(out, 2, 1, 4, px, &error)) << error;
    EXPECT_TRUE(error.empty());
    EXPECT_TRUE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out + ".tmp"));
    // Overwrites an existing file.
    const std::uint8_t px2[] = {9, 9, 9, 9, 9, 9, 9, 9};
    ASSERT_TRUE(write_png_atomic(out, 2, 1, 4, px2, &error)) << error;
    Diagnostics diag;
    Image img = load_image(out, "f", "", diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    EXPECT_EQ(img.rgba, std::vector<std::uint8_t>(px2, px2 + 8));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(ImageTest, WritePngAtomicReportsFailure) {
    const std::uint8_t px[] = {1, 2, 3};
    std::string error;
    std::string out = path("no/such/dir/out.png");
    EXPECT_FALSE(write_png_atomic(out, 1, 1, 3, px, &error));
    EXPECT_NE(error.find("out.png"), std::string::npos) << error;
    EXPECT_FALSE(fs::exists(out + ".tmp"));
    error.clear();
    EXPECT_FALSE(write_png_atomic(path("x.png"), 0, 1, 3, px, &error));
    EXPECT_FALSE(error.empty());
    EXPECT_FALSE(write_png_atomic(path("x.png"), 1, 1, 5, px, nullptr));
    EXPECT_FALSE(fs::exists(path("x.png")));
}

// ---------------------------------------------------------------- OBJ

using ObjTest = AssetsTemp;

TEST(Obj, ShapesGroupsAndMaterials) {
    const std::string obj = (kAssets / "asset_shapes.obj").string();
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(obj, "scene.json", "/objects/0/mesh", model, diag)) << diag.to_string();
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    const Mesh& m = model.mesh;

    // Two quads (2 triangles each) and a triangle, from three groups, merged.
    EXPECT_EQ(m.triangle_count(), 5u);
    EXPECT_EQ(m.vertices.size(), 11u); // deduplicated by (v, vt, vn)
    for (std::uint32_t i : m.indices)
        EXPECT_LT(i, m.vertices.size());

    ASSERT_EQ(model.materials.size(), 2u);
    EXPECT_EQ(model.materials[0].name, "stone");
    EXPECT_EQ(model.materials[1].name, "brass");

    // One contiguous run per material: both stone quads together.
    ASSERT_EQ(m.submeshes.size(), 2u);
    EXPECT_EQ(m.submeshes[0].mtl_material, 0);
    EXPECT_EQ(m.submeshes[0].first_index, 0u);
    EXPECT_EQ(m.submeshes[0].index_count, 12u);
    EXPECT_EQ(m.submeshes[1].mtl_material, 1);
    EXPECT_EQ(m.submeshes[1].first_index, 12u);
    EXPECT_EQ(m.submeshes[1].index_count, 3u);
    // The brass run is the triangle at x in [2, 3].
    for (std::uint32_t k = 12; k < 15; ++k)
        EXPECT_GE(m.vertices[m.indices[k]].position.x, 2.0f);

    for (const Vertex& v : m.vertices) {
        expect_vec(v.normal, {0, 0, 1});
        expect_vec(glm::vec3(v.tangent), {1, 0, 0});
        EXPECT_EQ(v.tangent.w, 1.0f);
    }
    expect_vec(m.bounds_min, {0, 0, 0});
    expect_vec(m.bounds_max, {3, 1, 1});
}

TEST(Obj, MtlFieldsAndResolvedPaths) {
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj((kAssets / "asset_shapes.obj").string(), "s", "", model, diag))
        << diag.to_string();
    ASSERT_EQ(model.materials.size(), 2u);
    auto resolved = [](const std::string& rel) {
        return (kAssets / rel).lexically_normal().string();
    };

    const MtlMaterial& stone = model.materials[0];
    expect_vec(stone.diffuse, {0.5f, 0.4f, 0.3f});
    expect_vec(stone.specular, {0.1f, 0.2f, 0.3f});
    expect_vec(stone.emissive, {0, 0, 0});
    EXPECT_FLOAT_EQ(stone.shininess, 32.0f);
    EXPECT_EQ(stone.diffuse_map.path, resolved("textures/stone_diffuse.png"));
    EXPECT_EQ(stone.normal_map.path, resolved("textures/stone_normal.png")); // norm
    EXPECT_EQ(stone.bump_map.path, resolved("textures/stone_bump.png"));     // a height map
    EXPECT_EQ(stone.bump_map.key, "map_bump");
    EXPECT_EQ(stone.bump_map.line, 7);
    EXPECT_EQ(stone.specular_map.path, resolved("textures/stone_gloss.png"));
    EXPECT_TRUE(stone.emissive_map.empty());
    EXPECT_EQ(stone.height_map.path, resolved("textures/stone_height.png"));

    const MtlMaterial& brass = model.materials[1];
    expect_vec(brass.diffuse, {0.8f, 0.6f, 0.2f});
    expect_vec(brass.specular, {1.0f, 0.9f, 0.5f});
    expect_vec(brass.emissive, {0.1f, 0.05f, 0.0f});
    EXPECT_FLOAT_EQ(brass.shininess, 64.0f);
    EXPECT_TRUE(brass.diffuse_map.empty());
    // `bump` is a height map by the MTL spec; phase 2 decides from the image.
    EXPECT_TRUE(brass.normal_map.empty());
    EXPECT_EQ(brass.bump_map.path, resolved("textures/brass_normal.png"));
    EXPECT_EQ(brass.bump_map.key, "bump");
    EXPECT_EQ(brass.emissive_map.path, resolved("textures/brass_glow.png")); // backslash
    EXPECT_TRUE(brass.height_map.empty());
}

// Without normals and without smoothing groups, faces meeting at more than the
// crease angle (60 degrees) keep their own normals: a cube is flat-sided.
TEST(Obj, CubeWithoutNormalsOrGroupsHasFlatSides) {
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj((kAssets / "asset_cube_uv.obj").string(), "s", "", model, diag))
        << diag.to_string();
    const Mesh& m = model.mesh;
    EXPECT_EQ(m.triangle_count(), 12u);
    EXPECT_EQ(m.vertices.size(), 24u); // 4 per side
    ASSERT_EQ(m.submeshes.size(), 1u);
    EXPECT_EQ(m.submeshes[0].mtl_material, -1);
    EXPECT_EQ(m.submeshes[0].index_count, 36u);
    EXPECT_TRUE(model.materials.empty());
    for (const Vertex& v : m.vertices) {
        // The normal is the axis of the side: the coordinate at +-1 that it points along.
        int axis = std::abs(v.normal.x) > 0.5f ? 0 : std::abs(v.normal.y) > 0.5f ? 1 : 2;
        glm::vec3 expected(0.0f);
        expected[axis] = v.position[axis];
        expect_vec(v.normal, expected, 1e-6f);
        EXPECT_NEAR(glm::dot(glm::vec3(v.tangent), v.normal), 0.0f, 1e-5f);
    }
    expect_vec(m.bounds_min, {-1, -1, -1});
    expect_vec(m.bounds_max, {1, 1, 1});
}

// With a smoothing group (`s 1`), the file says the cube is smooth: the faces that
// share a position share its area-weighted normal, whatever the angle.
TEST_F(ObjTest, ASmoothingGroupSmoothsAcrossAnyAngle) {
    std::ifstream in(kAssets / "asset_cube_uv.obj");
    std::string cube((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(write_text("smooth.obj", "s 1\n" + cube), "s", "", model, diag))
        << diag.to_string();
    const Mesh& m = model.mesh;
    EXPECT_GT(m.vertices.size(), 8u); // UVs differ per face: corners are split
    std::map<std::tuple<float, float, float>, glm::vec3> normal_at;
    for (const Vertex& v : m.vertices) {
        EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-5f);
        for (int k = 0; k < 3; ++k)
            EXPECT_GT(v.normal[k] * v.position[k], 0.1f);
        auto [it, inserted] =
            normal_at.emplace(std::make_tuple(v.position.x, v.position.y, v.position.z), v.normal);
        if (!inserted)
            expect_vec(v.normal, it->second, 1e-6f); // same position, same normal
    }
    EXPECT_EQ(normal_at.size(), 8u);

    // `s off` (group 0) among grouped faces is flat.
    ASSERT_TRUE(load_obj(write_text("off.obj", "s 1\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 1\n"
                                               "f 1 2 3\ns off\nf 1 3 4\n"),
                         "s", "", model, diag))
        << diag.to_string();
    EXPECT_EQ(model.mesh.vertices.size(), 6u);
}

// A coarse round shape (a 12-sided prism's sides: 30 degrees apart) without
// normals is smooth: one normal per position, pointing out from the axis (within
// the tilt that area weighting of the quads' two triangles gives, about 5 degrees).
TEST_F(ObjTest, ACoarseRoundShapeWithoutNormalsIsSmooth) {
    std::string text;
    const int sides = 12;
    for (int i = 0; i < sides; ++i) {
        const double a = 2.0 * 3.14159265358979 * i / sides;
        for (double y : {0.0, 1.0})
            text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(y) + " " +
                    std::to_string(-std::sin(a)) + "\n";
    }
    for (int i = 0; i < sides; ++i) {
        const int a = 2 * i + 1, b = 2 * ((i + 1) % sides) + 1; // bottom corners, 1-based
        text += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(b + 1) +
                " " + std::to_string(a + 1) + "\n";
    }
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(write_text("prism.obj", text), "s", "", model, diag)) << diag.to_string();
    EXPECT_EQ(model.mesh.vertices.size(), std::size_t(2 * sides));
    for (const Vertex& v : model.mesh.vertices) {
        const glm::vec3 out = glm::normalize(glm::vec3(v.position.x, 0.0f, v.position.z));
        EXPECT_GT(glm::dot(v.normal, out), std::cos(glm::radians(6.0f)));
        EXPECT_NEAR(v.normal.y, 0.0f, 1e-6f);
    }
}

TEST_F(ObjTest, PolygonsAreTriangulatedAndRelativeIndicesWork) {
    std::string obj = write_text("poly.obj", "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\n"
                                             "f -5 -4 -3 -2 -1\n");
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(obj, "s", "", model, diag)) << diag.to_string();
    EXPECT_EQ(model.mesh.triangle_count(), 3u);
    EXPECT_EQ(model.mesh.vertices.size(), 5u);
    for (const Vertex& v : model.mesh.vertices) {
        expect_vec(v.normal, {0, 0, 1});
        EXPECT_EQ(v.uv, glm::vec2(0.0f)); // no texcoords
        EXPECT_NEAR(glm::dot(glm::vec3(v.tangent), v.normal), 0.0f, 1e-6f);
    }
}

TEST_F(ObjTest, MixedFacesWithAndWithoutNormals) {
    std::string obj = write_text("mixed.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 1 0\n"
                                              "f 1//1 2//1 3//1\nf 1 3 4\n");
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(obj, "s", "", model, diag)) << diag.to_string();
    // (v, vt, vn) differ between the faces: 3 vertices with the file's normal, 3 without.
    ASSERT_EQ(model.mesh.vertices.size(), 6u);
    int from_file = 0, generated = 0;
    for (const Vertex& v : model.mesh.vertices) {
        if (std::abs(v.normal.y - 1.0f) < 1e-6f)
            ++from_file;
        else if (std::abs(v.normal.z - 1.0f) < 1e-6f)
            ++generated;
    }
    EXPECT_EQ(from_file, 3);
    EXPECT_EQ(generated, 3); // smooth over both triangles: +Z
}

TEST(Obj, MissingFileIsAnError) {
    ObjModel model;
    Diagnostics diag;
    std::string obj = (kAssets / "asset_does_not_exist.obj").string();
    EXPECT_FALSE(load_obj(obj, "scene.json", "/objects/2/mesh", model, diag));
    ASSERT_EQ(diag.size(), 1u);
    EXPECT_EQ(diag.items()[0].to_string(),
              "scene.json: /objects/2/mesh: cannot read OBJ \"" + obj + "\": no such file");
}

TEST(Obj, IndexOutOfRangeIsAnError) {
    ObjModel model;
    Diagnostics diag;
    std::string obj = (kAssets / "asset_bad_index.obj").string();
    EXPECT_FALSE(load_obj(obj, "s", "", model, diag));
    EXPECT_TRUE(diag.contains(obj + ":5: face corner 3: v index 7 is out of range (the file has 3 "
                                    "vertices)"))
        << diag.to_string();
}

// The line of the first bad face, counted in the file as written (continuation lines
// included), and how many more there are.
TEST_F(ObjTest, IndexOutOfRangeNamesTheLine) {
    std::string obj = write_text("lines.obj", "v 0 0 0\nv 1 0 0\\\n\nv 0 1 0\nf 1 2 3\n"
                                              "f 1 \\\n 2 7\nf 1 2 3\nf -4 1 2\n");
    ObjModel model;
    Diagnostics diag;
    EXPECT_FALSE(load_obj(obj, "scene.json", "/objects/0/mesh", model, diag));
    ASSERT_EQ(diag.size(), 1u) << diag.to_string();
    EXPECT_EQ(diag.items()[0].to_string(),
              obj + ":6: face corner 3: v index 7 is out of range (the file has 3 vertices); 1 "
                    "more line has an index out of range\n    the mesh of scene.json: "
                    "/objects/0/mesh");
}

TEST_F(ObjTest, OtherBadIndicesAreErrors) {
    const char* cases[] = {
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 9 4\n", // quad: tinyobj would drop it
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n",         // relative, before the first
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//3\n",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n", // one good face, one bad
    };
    int i = 0;
    for (const char* text : cases) {
        SCOPED_TRACE(text);
        ObjModel model;
        Diagnostics diag;
        EXPECT_FALSE(
            load_obj(write_text("bad" + std::to_string(i++) + ".obj", text), "s", "", model, diag));
        EXPECT_TRUE(diag.contains("out of range") || diag.contains("cannot parse"))
            << diag.to_string();
    }
}

TEST_F(ObjTest, GarbageAndEmptyFilesAreErrors) {
    std::string bytes;
    for (int i = 0; i < 4096; ++i)
        bytes.push_back(static_cast<char>((i * 2654435761u) >> 13));
    bytes += "\nf 1 2 3\n\x01\x02 v\n";
    std::vector<std::pair<std::string, std::string>> files = {
        {"garbage.obj", bytes},
        {"empty.obj", ""},
        {"points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
        {"words.obj", "this is not\nan OBJ file at all\n"},
    };
    for (const auto& [name, text] : files) {
        SCOPED_TRACE(name);
        ObjModel model;
        Diagnostics diag;
        EXPECT_FALSE(load_obj(write_text(name, text), "s", "", model, diag));
        EXPECT_FALSE(diag.empty());
    }
    ObjModel model;
    Diagnostics diag;
    EXPECT_FALSE(load_obj(path("points.obj"), "s", "", model, diag));
    EXPECT_TRUE(diag.contains(path("points.obj") + ": the file has no faces")) << diag.to_string();
}

TEST_F(ObjTest, NonFiniteCoordinatesAreErrors) {
    ObjModel model;
    Diagnostics diag;
    EXPECT_FALSE(load_obj(write_text("inf.obj", "v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), "s",
                          "", model, diag));
    EXPECT_TRUE(diag.contains("not a finite number")) << diag.to_string();
}

TEST_F(ObjTest, DirectoryIsAnError) {
    ObjModel model;
    Diagnostics diag;
    EXPECT_FALSE(load_obj(dir_.string(), "s", "", model, diag));
    EXPECT_TRUE(diag.contains("cannot read OBJ")) << diag.to_string();
}

// A missing MTL file is a warning at its mtllib line, no longer an error: the faces
// that use its materials get the default material, so the model still renders.
TEST_F(ObjTest, MissingMaterialLibrary) {
    for (const char* faces : {"f 1 2 3\n", "usemtl rock\nf 1 2 3\n"}) {
        SCOPED_TRACE(faces);
        ObjModel model;
        Diagnostics diag;
        std::string obj = write_text("gone.obj", std::string("v 0 0 0\nmtllib gone.mtl\nv 1 0 0\n"
                                                             "v 0 1 0\n") +
                                                     faces);
        EXPECT_TRUE(load_obj(obj, "s", "/objects/0/mesh", model, diag)) << diag.to_string();
        EXPECT_TRUE(diag.empty()) << diag.to_string();
        ASSERT_EQ(diag.warnings().size(), 1u) << diag.warnings_to_string();
        const Diagnostic& w = diag.warnings()[0];
        EXPECT_EQ(w.file, obj);
        EXPECT_EQ(w.line, 2);
        EXPECT_NE(w.message.find("cannot read material library \"" + path("gone.mtl") + "\""),
                  std::string::npos)
            << w.message;
        ASSERT_EQ(model.mesh.submeshes.size(), 1u);
        EXPECT_EQ(model.mesh.submeshes[0].mtl_material, -1); // the default material
    }
    // No library at all (exporters write `usemtl Default`): a warning, the default material.
    {
        ObjModel model;
        Diagnostics diag;
        std::string obj =
            write_text("none.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl Default\nf 1 2 3\n");
        EXPECT_TRUE(load_obj(obj, "s", "", model, diag)) << diag.to_string();
        ASSERT_EQ(diag.warnings().size(), 1u);
        EXPECT_EQ(diag.warnings()[0].line, 4);
        EXPECT_EQ(model.mesh.submeshes[0].mtl_material, -1);
    }
    // Library present, material not in it (assimp's cube_usemtl.obj names one its
    // MTL lacks): a warning at the usemtl line with the closest name, and the faces
    // get the default material, so the model still renders.
    {
        write_text("lib.mtl", "newmtl rock\nKd 1 0 0\n");
        ObjModel model;
        Diagnostics diag;
        std::string obj = write_text("typo.obj", "mtllib lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                 "usemtl rok\nf 1 2 3\n");
        EXPECT_TRUE(load_obj(obj, "s", "", model, diag)) << diag.to_string();
        ASSERT_EQ(diag.warnings().size(), 1u);
        EXPECT_EQ(diag.warnings()[0].file, obj);
        EXPECT_EQ(diag.warnings()[0].line, 5);
        EXPECT_NE(diag.warnings()[0].message.find("\"rok\""), std::string::npos);
        EXPECT_NE(diag.warnings()[0].message.find("did you mean \"rock\"?"), std::string::npos)
            << diag.warnings()[0].message;
        ASSERT_EQ(model.mesh.submeshes.size(), 1u);
        EXPECT_EQ(model.mesh.submeshes[0].mtl_material, -1);
    }
}

// Some Windows tools write OBJ and MTL files in UTF-16 (assimp's box_UTF16BE.obj):
// both byte orders are read, and a UTF-8 byte-order mark is skipped.
TEST_F(ObjTest, Utf16AndByteOrderMarksAreRead) {
    auto utf16 = [](const std::string& ascii, bool big) {
        std::string out = big ? std::string("\xFE\xFF") : std::string("\xFF\xFE");
        for (char c : ascii) {
            out += big ? std::string(1, '\0') + c : std::string(1, c) + '\0';
        }
        return out;
    };
    const std::string obj = "mtllib u.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";
    for (bool big : {true, false}) {
        write_text("u.mtl", utf16("newmtl red\nKd 1 0 0\n", big));
        ObjModel model;
        Diagnostics diag;
        ASSERT_TRUE(load_obj(write_text("u.obj", utf16(obj, big)), "s", "", model, diag))
            << diag.to_string();
        EXPECT_TRUE(diag.warnings().empty()) << diag.warnings_to_string();
        EXPECT_EQ(model.mesh.triangle_count(), 1u);
        ASSERT_EQ(model.materials.size(), 1u);
        EXPECT_EQ(model.materials[0].diffuse, glm::vec3(1, 0, 0));
    }
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(write_text("bom.obj", "\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
                         "s", "", model, diag))
        << diag.to_string();
    EXPECT_EQ(model.mesh.triangle_count(), 1u);
}

// tinyobj reads `v nan` as 0 and lets an index beyond 32 bits wrap to another,
// valid one: both would draw a different model than the file's, so both are errors
// at their line.
TEST_F(ObjTest, NonFiniteCoordinatesAndIndicesBeyond32BitsAreErrorsAtTheirLine) {
    const std::pair<std::string, std::string> cases[] = {
        {"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", ":2: a coordinate is not a finite number (nan)"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1e400\nf 1//1 2//1 3//1\n",
         ":4: a coordinate is not a finite number (1e400)"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967299\n",
         ":4: a face index is beyond 32 bits (4294967299)"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/-4294967297\n",
         ":5: a face index is beyond 32 bits (3/-4294967297)"},
    };
    for (const auto& [text, message] : cases) {
        ObjModel model;
        Diagnostics diag;
        EXPECT_FALSE(load_obj(write_text("n.obj", text), "s", "", model, diag)) << text;
        EXPECT_TRUE(diag.contains(message)) << diag.to_string();
    }
    // Leading zeros and the largest 32-bit index's digits are numbers like others.
    ObjModel model;
    Diagnostics diag;
    EXPECT_TRUE(load_obj(write_text("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0000000001 2 3\n"), "s",
                         "", model, diag))
        << diag.to_string();
}

TEST_F(ObjTest, ObjWithoutDirectoryFindsItsMtl) {
    write_text("m.mtl", "newmtl red\nKd 1 0 0\nmap_Kd red.png\n");
    write_text("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
    fs::path old = fs::current_path();
    fs::current_path(dir_);
    ObjModel model;
    Diagnostics diag;
    bool ok = load_obj("m.obj", "s", "", model, diag);
    fs::current_path(old);
    ASSERT_TRUE(ok) << diag.to_string();
    ASSERT_EQ(model.materials.size(), 1u);
    EXPECT_EQ(model.materials[0].diffuse_map.path, "red.png");
    ASSERT_EQ(model.mesh.submeshes.size(), 1u);
    EXPECT_EQ(model.mesh.submeshes[0].mtl_material, 0);
}

TEST_F(ObjTest, UnstatedMtlValuesKeepDefaults) {
    write_text("d.mtl", "newmtl plain\nmap_Kd a.png\n\nnewmtl black\r\nKd 0 0 0\r\nNs 0.5\r\n");
    std::string obj = write_text("d.obj", "mtllib d.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                          "usemtl plain\nf 1 2 3\nusemtl black\nf 2 4 3\n");
    ObjModel model;
    Diagnostics diag;
    ASSERT_TRUE(load_obj(obj, "s", "", model, diag)) << diag.to_string();
    ASSERT_EQ(model.materials.size(), 2u);
    const MtlMaterial defaults;
    EXPECT_EQ(model.materials[0].name, "plain");
    expect_vec(model.materials[0].diffuse, defaults.diffuse);
    expect_vec(model.materials[0].specular, defaults.specular);
    EXPECT_EQ(model.materials[0].shininess, defaults.shininess);
    EXPECT_EQ(model.materials[0].diffuse_map.path, path("a.png"));
    EXPECT_EQ(model.materials[1].name, "black");
    expect_vec(model.materials[1].diffuse, {0, 0, 0});
    EXPECT_FLOAT_EQ(model.materials[1].shininess, 0.5f);
    ASSERT_EQ(model.mesh.submeshes.size(), 2u);
    EXPECT_EQ(model.mesh.submeshes[0].mtl_material, 0);
    EXPECT_EQ(model.mesh.submeshes[1].mtl_material, 1);
}

// A scene pays only for what it draws: images of materials no object uses are
// not decoded (only checked to exist).
#include "io/io.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace lanterne {
namespace {

namespace fs = std::filesystem;

std::string write_scene(const std::string& name, const std::string& json) {
    fs::path dir = fs::temp_directory_path() / "lanterne-unused-assets";
    fs::create_directories(dir);
    fs::path path = dir / name;
    std::ofstream(path) << json;
    return path.string();
}

std::string asset(const std::string& name) {
    return std::string(LANTERNE_TEST_DATA) + "/assets/" + name;
}

TEST(UnusedAssets, OnlyDrawnMaterialsHaveTheirImagesDecoded) {
    std::string scene_path =
        write_scene("unused.json", R"({"materials": {"used": {"diffuse": ")" +
                                       asset("scene_diffuse.png") + R"("}, "spare": {"gloss": ")" +
                                       asset("scene_gloss.png") + R"("}}, "objects": [{"mesh": ")" +
                                       asset("scene_quad.obj") + R"(", "material": "used"}]})");
    Diagnostics diag;
    Scene scene = load_scene(scene_path, diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    ASSERT_EQ(scene.textures.size(), 2u);
    for (const Texture& t : scene.textures) {
        if (t.path.find("scene_diffuse") != std::string::npos)
            EXPECT_FALSE(t.image.empty());
        else
            EXPECT_TRUE(t.image.empty()) << t.path << " belongs to an unused material";
    }
}

TEST(UnusedAssets, AMissingImageOfAnUnusedMaterialIsStillReported) {
    std::string scene_path =
        write_scene("unused_missing.json", R"({"materials": {"spare": {"gloss": "no_such.png"}}})");
    Diagnostics diag;
    load_scene(scene_path, diag);
    EXPECT_TRUE(diag.contains("/materials/spare/gloss: cannot read image")) << diag.to_string();
}

// One image file read several ways (as color and as height, sRGB and linear, a
// depth map) is one texture per reading, through the whole load.
TEST(UnusedAssets, OneFileReadSeveralWaysLoads) {
    const std::string image = asset("scene_height.png");
    std::string scene_path = write_scene("several_ways.json",
                                         R"({"color": {"textures": "srgb"}, "materials": {
               "a": {"diffuse": ")" + image + R"(", "height": ")" +
                                             image + R"("},
               "b": {"diffuse": ")" + image + R"(", "encoding": {"diffuse": "linear"}},
               "c": {"diffuse": ")" + image + R"(", "height": ")" +
                                             image + R"(",
                     "height_is_depth": true}},
             "objects": [{"mesh": ")" + asset("scene_quad.obj") +
                                             R"(", "material": "a"},
                         {"mesh": ")" + asset("scene_quad.obj") +
                                             R"(", "material": "b"},
                         {"mesh": ")" + asset("scene_quad.obj") +
                                             R"(", "material": "c"}]})");
    Diagnostics diag;
    Scene scene;
    ASSERT_NO_THROW(scene = load_scene(scene_path, diag));
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    // sRGB diffuse; linear diffuse, which is also a's height; its derived normal; the
    // depth map and its derived normal.
    EXPECT_EQ(scene.textures.size(), 5u);
    for (const Texture& t : scene.textures)
        EXPECT_FALSE(t.image.empty()) << t.path;
}

} // namespace
} // namespace lanterne

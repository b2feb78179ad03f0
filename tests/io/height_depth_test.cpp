// A depth map (white is deep) named with "height_is_depth" must reach the
// renderer as the height map it is the negative of: for parallax and for the
// normal map derived from it.
#include "io/image_file.h"
#include "io/io.h"
#include "scene/scene.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

namespace lanterne {
namespace {

// A ramp with a bump, so that inverting it changes both the heights and the
// slopes of the derived normal map.
Image ramp(bool as_depth) {
    Image image;
    image.width = image.height = 8;
    image.rgba.resize(8 * 8 * 4);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            int height = 20 * x + (x == 3 && y == 4 ? 60 : 0);
            std::uint8_t v = std::uint8_t(as_depth ? 255 - height : height);
            std::uint8_t* p = &image.rgba[std::size_t(y * 8 + x) * 4];
            p[0] = p[1] = p[2] = v;
            p[3] = 255;
        }
    return image;
}

struct Loaded {
    Image height, normal;
};

Loaded load_material(const test::TempDir& dir, const std::string& image, bool is_depth) {
    std::string scene = dir.write(image + ".json",
                                  R"({"materials": {"m": {"height": ")" + image +
                                      R"(", "height_is_depth": )" + (is_depth ? "true" : "false") +
                                      R"(}}, "objects": [{"mesh": "quad.obj", "material": "m"}]})");
    Diagnostics diag;
    Scene s = load_scene(scene, diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    const Material& m = s.materials.at(0);
    return {s.textures.at(std::size_t(m.height.texture)).image,
            s.textures.at(std::size_t(m.normal.texture)).image};
}

TEST(HeightIsDepth, ADepthMapLoadsAsTheHeightMapItIsTheNegativeOf) {
    test::TempDir dir;
    dir.write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                          "f 1/1 2/2 3/3 4/4\n");
    for (bool depth : {false, true}) {
        Image image = ramp(depth);
        std::string error;
        ASSERT_TRUE(write_png_atomic(dir.path(depth ? "depth.png" : "height.png"), image.width,
                                     image.height, 4, image.rgba.data(), &error))
            << error;
    }
    Loaded from_height = load_material(dir, "height.png", false);
    Loaded from_depth = load_material(dir, "depth.png", true);
    ASSERT_FALSE(from_height.height.empty());
    EXPECT_EQ(from_depth.height.rgba, from_height.height.rgba);
    EXPECT_EQ(from_depth.normal.rgba, from_height.normal.rgba);
    // And the flag matters: read as a height, the depth map is a different surface.
    Loaded depth_as_height = load_material(dir, "depth.png", false);
    EXPECT_NE(depth_as_height.height.rgba, from_height.height.rgba);
    EXPECT_NE(depth_as_height.normal.rgba, from_height.normal.rgba);
}

} // namespace
} // namespace lanterne

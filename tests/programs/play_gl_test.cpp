// The player's window (issue 21): a load's warnings on screen as well as on the
// terminal, printed once, over a backdrop that reads on any frame.
#include "support/cli.h"

#include <stb_image.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lanterne::cli_test {
namespace {

std::size_t count_of(const std::string& text, const std::string& part) {
    std::size_t n = 0;
    for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1))
        ++n;
    return n;
}

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;
    const std::uint8_t* at(int x, int y) const { return &rgb[(std::size_t(y) * width + x) * 3]; }
};

Image read_png(const fs::path& path) {
    Image image;
    int channels = 0;
    std::unique_ptr<std::uint8_t, void (*)(void*)> pixels(
        stbi_load(path.c_str(), &image.width, &image.height, &channels, 3), stbi_image_free);
    if (pixels)
        image.rgb.assign(pixels.get(), pixels.get() + std::size_t(image.width) * image.height * 3);
    return image;
}

// A white wall filling a 640x480 window, its material's normal map not an image:
// the load warns ("drawn without it") and the scene plays.
std::string warning_scene(const fs::path& dir) {
    fs::copy_file(data("assets/scene_not_image.png"), dir / "broken.png");
    std::ofstream(dir / "wall.mtl") << "newmtl wall\nKd 1 1 1\nnorm broken.png\n";
    std::ofstream(dir / "wall.obj") << "mtllib wall.mtl\nv -20 -20 0\nv 20 -20 0\nv 20 20 0\n"
                                       "v -20 20 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                                       "usemtl wall\nf 1/1/1 2/2/1 3/3/1 4/4/1\n";
    std::ofstream(dir / "scene.json") << R"({"ambient": [0.8, 0.8, 0.8],
      "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "near": 0.5, "far": 50},
      "objects": [{"mesh": "wall.obj"}]})";
    // Dated two hours ahead, as a zip made in another time zone unpacks: the player
    // read such a scene twice at start, printing its warnings twice.
    fs::last_write_time(dir / "wall.obj", fs::file_time_type::clock::now() + std::chrono::hours(2));
    return (dir / "scene.json").string();
}

// Before: the player loaded twice at start and printed the warning twice, and the
// window said nothing of it. Now: once, and the window shows it, amber over a dark
// backdrop (the wall around it is bright).
TEST_F(Scratch, PlayShowsItsWarningsOnceAndOnScreen) {
    const std::string scene = warning_scene(dir_);
    Result r = run_command("cd " + dir_.string() + " && " + LANTERNE_BINARY + " play " + scene +
                           " --size 640x480 --seconds 2 --screenshots 1");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(count_of(r.output, "lanterne play: loaded " + scene), 1u) << r.output;
    EXPECT_EQ(count_of(r.output, "norm: "), 1u) << "the warning printed once:\n" << r.output;
    EXPECT_CONTAINS(r.output, "the material is drawn without it");
    fs::path shot;
    for (const auto& entry : fs::directory_iterator(dir_))
        if (entry.path().filename().string().rfind("screenshot-", 0) == 0)
            shot = entry.path();
    ASSERT_FALSE(shot.empty()) << r.output;
    const Image image = read_png(shot);
    ASSERT_EQ(image.width, 640);
    ASSERT_EQ(image.height, 480);
    // The wall far from the text: lit, about 0.8 of white.
    const std::uint8_t* wall = image.at(630, 470);
    ASSERT_GT(wall[0], 150) << "the wall is not lit: no backdrop to see";
    // The backdrop's corner (it reaches 6 px past the text, which begins 12 px in) is
    // the wall through 35% (a dark box at 0.65 alpha): under half of it, not black.
    const std::uint8_t* corner = image.at(8, 8);
    EXPECT_LT(corner[0], wall[0] / 2) << "no backdrop behind the text";
    // Amber glyphs of the warnings block: red and green high, blue low.
    std::size_t amber = 0;
    for (int y = 0; y < 240; ++y)
        for (int x = 0; x < 640; ++x) {
            const std::uint8_t* p = image.at(x, y);
            amber += p[0] > 200 && p[1] > 150 && p[1] < 235 && p[2] < 120;
        }
    EXPECT_GT(amber, 200u) << "no warning text on screen";
}

} // namespace
} // namespace lanterne::cli_test

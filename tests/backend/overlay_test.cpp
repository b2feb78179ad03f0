// The player's overlay laid out without a context: every line fits the window's
// width in glyphs, words are wrapped whole where they fit and broken where not, and
// what fits no height is cut with a line that says so.
#include "backend/backend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace lanterne {
namespace {

// programs/lanterne/play_input.cpp's keys_help, as H shows it.
const std::vector<std::string> kKeysHelp = {
    "keys: WASD move, Q/E down/up, shift faster, wheel speed,",
    "      left drag look, right drag (or Alt + left) orbit the target,",
    "      C scene camera, V print the camera as JSON, P pause, +/- time scale,",
    "      1 specular, 2 parallax, 3 attenuation, 4 emissive, 5 normal maps, 6 shadows,",
    "      L light markers, K light scissors, N normals/tangents/bitangents view,",
    "      O status overlay, H help, F12 screenshot, R reload, Esc quit"};

const std::string kLongError =
    "/home/someone/models/a_rather_long_folder_name/scene.json: /materials/stone/normal: "
    "cannot decode /home/someone/models/a_rather_long_folder_name/textures/"
    "stone_normal_map_4096x4096_final_v2.png: corrupt PNG (bad IHDR chunk); the material is "
    "drawn without its normal map";

// The glyphs of a line: stb_easy_font's widest advance but '@' is 7 font units.
std::size_t fitting_columns(int width, float scale) {
    return std::size_t((width - 24.0) / (7.0 * scale));
}

std::string joined(const std::vector<std::string>& lines) {
    std::string all;
    for (const std::string& l : lines)
        all += l + "\n";
    return all;
}

TEST(Overlay, HelpAndALongErrorFitA640x480Window) {
    const TextLayout layout = layout_text(
        {{{"scene not loaded: 1 error(s); it loads when the files are fixed", kLongError},
          glm::vec3(1, 0, 0)},
         {{"60 fps  16.7 ms  3 passes  5 draws  tutorial tier"}, glm::vec3(1)},
         {kKeysHelp, glm::vec3(1)}},
        640, 480);
    EXPECT_EQ(layout.columns, fitting_columns(640, layout.scale)); // 44 at 2, 88 at 1
    std::size_t rows = 0;
    for (const TextBlock& b : layout.blocks)
        for (const std::string& line : b.lines) {
            EXPECT_LE(line.size(), layout.columns) << "\"" << line << "\"";
            ++rows;
        }
    EXPECT_LE(rows * 12 * layout.scale, 480u - 24u);
    ASSERT_EQ(layout.blocks.size(), 3u);
    // Nothing lost but the spaces where lines broke: every word is there, in order.
    std::string words;
    for (const std::string& line : layout.blocks[0].lines)
        words += line.substr(line.find_first_not_of(' '));
    std::string expected = kLongError;
    expected.erase(std::remove(expected.begin(), expected.end(), ' '), expected.end());
    words.erase(std::remove(words.begin(), words.end(), ' '), words.end());
    EXPECT_NE(words.find(expected), std::string::npos) << joined(layout.blocks[0].lines);
    EXPECT_EQ(layout.blocks[2].lines.front(), kKeysHelp.front());
}

// The status and the help alone keep the overlay's size (twice the font's) at 640x480.
TEST(Overlay, StatusAndHelpKeepTheirSizeAt640x480) {
    std::vector<std::string> lines = {"60 fps  16.7 ms  3 passes  5 draws  tutorial tier",
                                      "t=1.00s  time x1  speed 2.5/s", "all on", ""};
    lines.insert(lines.end(), kKeysHelp.begin(), kKeysHelp.end());
    const TextLayout layout = layout_text({{lines, glm::vec3(1)}}, 640, 480);
    EXPECT_EQ(layout.scale, 2.0f);
    EXPECT_EQ(layout.columns, 44u);
    ASSERT_EQ(layout.blocks.size(), 1u);
    for (const std::string& line : layout.blocks[0].lines)
        EXPECT_LE(line.size(), 44u) << "\"" << line << "\"";
    EXPECT_GT(layout.blocks[0].lines.size(), lines.size()); // the help's long lines wrapped
}

TEST(Overlay, WordsWrapWholeAndLongWordsBreak) {
    const std::vector<std::string> wrapped = wrap_lines(
        {"alpha beta gamma delta", "  indented line that wraps", "abcdefghijklmnop"}, 10);
    const std::vector<std::string> expected = {"alpha beta", "  gamma",    "  delta",
                                               "  indented", "    line",   "    that",
                                               "    wraps",  "abcdefghij", "  klmnop"};
    EXPECT_EQ(wrapped, expected) << joined(wrapped);
    EXPECT_EQ(wrap_lines({"fits", ""}, 4), (std::vector<std::string>{"fits", ""}));
    // One glyph over: wrapped.
    EXPECT_EQ(wrap_lines({"abcd efghij"}, 10), (std::vector<std::string>{"abcd", "  efghij"}));
}

// More lines than the window holds at twice the font: the font's own size, then a cut
// whose last line says how many lines went (the terminal has them all).
TEST(Overlay, TooManyLinesShrinkThenCut) {
    std::vector<std::string> many(30, "error line");
    TextLayout layout = layout_text({{many, glm::vec3(1)}}, 640, 480);
    EXPECT_EQ(layout.scale, 1.0f);
    ASSERT_EQ(layout.blocks.size(), 1u);
    EXPECT_EQ(layout.blocks[0].lines.size(), 30u);
    many.resize(100, "error line");
    layout = layout_text({{many, glm::vec3(1)}, {{"status"}, glm::vec3(1)}}, 640, 480);
    EXPECT_EQ(layout.rows, std::size_t((480 - 24) / 12));
    ASSERT_EQ(layout.blocks.size(), 1u);
    EXPECT_EQ(layout.blocks[0].lines.size(), layout.rows);
    EXPECT_EQ(layout.blocks[0].lines.back(),
              "... " + std::to_string(101 - layout.rows + 1) + " more lines");
}

} // namespace
} // namespace lanterne

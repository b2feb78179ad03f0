// No byte of the input reaches the terminal as a control character, whichever command
// prints it: a texture name holding "\n" must not forge an "ok" line, ESC and OSC
// sequences must not clear the terminal or set its title.
#include "support/cli.h"

#include <algorithm>
#include <string>

namespace lanterne::cli_test {
namespace {

// Bytes of the output a terminal would act on: every control character but the
// newlines that end the programs' own lines.
std::string control_bytes(const std::string& output) {
    std::string found;
    for (char c : output) {
        const auto byte = static_cast<unsigned char>(c);
        if ((byte < 0x20 && c != '\n') || byte == 0x7f)
            found += "\\x" + std::to_string(byte);
    }
    return found;
}

// The hostile part of a name: a newline then a forged line, a screen clear, an OSC
// title, a C1 CSI.
const char* const kForgery = "\n{SCENE}: ok: 1 objects, 1 lights\x1b[2J\x1b]0;pwned\x07\xc2\x9b"
                             "1m";

std::string forged(const std::string& scene) {
    std::string text = kForgery;
    text.replace(text.find("{SCENE}"), 7, scene);
    return text;
}

// `text` as a JSON string's content (controls as \u escapes).
std::string json_escaped(const std::string& text) {
    std::string out;
    for (char c : text) {
        const auto byte = static_cast<unsigned char>(c);
        if (byte < 0x20) {
            char escape[8];
            std::snprintf(escape, sizeof escape, "\\u%04x", byte);
            out += escape;
        } else {
            out += c;
        }
    }
    return out;
}

TEST_F(Scratch, ATextureNameCannotForgeALineOrDriveTheTerminal) {
    fs::copy_file(data("gl/floor.obj"), dir_ / "floor.obj");
    const std::string scene_path = (dir_ / "scene.json").string();
    const std::string name = "stone" + json_escaped(forged(scene_path)) + ".png";
    write("scene.json", R"({"materials": {"m": {"diffuse": ")" + name + R"("}},
        "objects": [{"mesh": "floor.obj", "material": "m"}]})");
    const std::string out = (dir_ / "x.png").string();
    for (const std::string& command :
         {"check " + scene_path, "reference " + scene_path + " --size 8x8 --out " + out}) {
        Result r = run(command);
        EXPECT_EQ(r.status, 2) << command << "\n" << r.output;
        EXPECT_EQ(control_bytes(r.output), "") << command << "\n" << r.output;
        // No line of its own: the forged "ok" stays inside the error's line.
        EXPECT_EQ(("\n" + r.output).find("\n" + scene_path + ": ok"), std::string::npos)
            << r.output;
        // The name is shown, escaped as JSON would write it.
        EXPECT_CONTAINS(r.output, "stone\\n" + scene_path +
                                      ": ok: 1 objects, 1 lights\\u001b[2J"
                                      "\\u001b]0;pwned\\u0007\\u009b1m.png");
    }
}

TEST_F(Scratch, AFileNameOnTheCommandLineIsEscapedToo) {
    // Names reach messages from argv and from folder listings, not only from JSON.
    const std::string path = (dir_ / ("scene\x1b]0;pwned\x07\nok.json")).string();
    Result r = run("check '" + path + "'");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_EQ(control_bytes(r.output), "") << r.output;
    EXPECT_CONTAINS(r.output, "scene\\u001b]0;pwned\\u0007\\nok.json");
}

TEST_F(Scratch, AnImageNameInACompareFolderIsEscaped) {
    // compare lists the expected folder: a planted name is the folder's content.
    fs::create_directories(dir_ / "expected");
    fs::create_directories(dir_ / "actual");
    const std::string name = "frame\nALL OK\x1b[2J.png";
    fs::copy_file(source("tests/golden/doorway_t2_00.png"), dir_ / "expected" / name);
    Result r = run("compare " + (dir_ / "expected").string() + " " + (dir_ / "actual").string());
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_EQ(control_bytes(r.output), "") << r.output;
    EXPECT_CONTAINS(r.output, "frame\\nALL OK\\u001b[2J: missing");
}

} // namespace
} // namespace lanterne::cli_test

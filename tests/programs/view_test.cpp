// Scenes that pass `check` and would render black (issue 21): what `check` says of
// them. Each warning is matched as a person reads it, with its file and JSON path.
#include "support/cli.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

namespace lanterne::cli_test {
namespace {

// The output with each scene file's line:column taken out, so the warnings below read
// as "FILE: PATH: MESSAGE"; that they carry their place is tested once, below, and for
// every message in errors_test.cpp.
std::string unplaced(const std::string& output) {
    static const std::regex place(R"((\.json):[0-9]+:[0-9]+: )");
    return std::regex_replace(output, place, "$1: ");
}

// "warning: FILE: PATH: MESSAGE" for a scene under tests/data/view.
std::string warning(const std::string& scene, const std::string& path, const std::string& message) {
    return "warning: " + data("view/" + scene) + ": " + path + ": " + message;
}

TEST(View, ALargeModelWithoutNearAndFarIsHeldByPlanesFromItsBounds) {
    // A box 560 across seen from 800: with the old 0.05 to 100 it was clipped whole.
    Result r = run("check " + data("view/big_box.json"));
    r.output = unplaced(r.output);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, ": ok: 1 objects");
    EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
}

TEST(View, AFarPlaneThatCutsTheSceneIsNamedWithTheValueThatHoldsIt) {
    Result r = run("check " + data("view/far_cuts.json"));
    // At the place of the value to change: "far" on line 2, column 68.
    EXPECT_CONTAINS(r.output, data("view/far_cuts.json") + ":2:68: /camera/far: far 100 cuts");
    r.output = unplaced(r.output);
    EXPECT_EQ(r.status, 0) << r.output;
    // The box's farthest corner is 1080 deep; 1.01 times that, rounded up.
    EXPECT_CONTAINS(r.output, warning("far_cuts.json", "/camera/far",
                                      "far 100 cuts the scene at t = 0; far 1100 would hold it"));
    EXPECT_CONTAINS(r.output, warning("far_cuts.json", "/objects/0",
                                      "object \"box\" lies wholly beyond the far plane at t = 0 "
                                      "(far 100; far 1100 would reach it): it is not drawn"));
    EXPECT_CONTAINS(r.output, warning("far_cuts.json", "/camera",
                                      "NOTHING IN VIEW: no object lies in the view at t = 0"));
}

TEST(View, EachObjectWhollyOutsideTheViewIsNamedWithItsSide) {
    Result r = run("check " + data("view/outside.json"));
    r.output = unplaced(r.output);
    EXPECT_EQ(r.status, 0) << r.output;
    const std::string file = "outside.json";
    EXPECT_CONTAINS(r.output, warning(file, "/objects/1",
                                      "object \"behind\" lies wholly behind the camera at t = 0: "
                                      "it is not drawn"));
    EXPECT_CONTAINS(r.output, warning(file, "/objects/2",
                                      "object \"too_near\" lies wholly in front of the near plane "
                                      "at t = 0 (near 1): it is not drawn"));
    EXPECT_CONTAINS(r.output, warning(file, "/objects/3",
                                      "object \"too_far\" lies wholly beyond the far plane at t = "
                                      "0 (far 50; far 113 would reach it): it is not drawn"));
    for (const char* side : {"left", "right"})
        EXPECT_CONTAINS(r.output, "\"" + std::string(side) + "\" lies wholly " + side +
                                      " of the view at t = 0 (at a 4:3 aspect): it is not drawn");
    for (const char* side : {"below", "above"})
        EXPECT_CONTAINS(r.output, "\"" + std::string(side) + "\" lies wholly " + side +
                                      " the view at t = 0 (at a 4:3 aspect): it is not drawn");
    EXPECT_CONTAINS(r.output, warning(file, "/camera/far", "far 50 cuts the scene at t = 0"));
    // The object in view, and the light that reaches it, draw no warning.
    EXPECT_EQ(r.output.find("\"seen\""), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("/lights"), std::string::npos) << r.output;
}

TEST(View, ALightWhoseRadiusReachesNoObjectSaysHowFarTheNearestIs) {
    // The default radius 5, 180 above a box 193 across.
    Result r = run("check " + data("view/lamp.json"));
    r.output = unplaced(r.output);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, warning("lamp.json", "/lights/2/radius",
                                      "light \"lamp\" reaches no object: the nearest, \"spider\", "
                                      "is 180 away; radius 185 would reach it"));
    // "key" reaches it; "fill" is dark but its radius reaches: neither is named.
    EXPECT_EQ(r.output.find("\"key\""), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("\"fill\""), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("NO LIGHT"), std::string::npos) << r.output;
}

TEST(View, NoLightReachingAnythingVisibleIsSaidLoudly) {
    Result r = run("check " + data("view/unlit.json"));
    r.output = unplaced(r.output);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, warning("unlit.json", "/lights",
                                      "NO LIGHT: no light reaches any visible object: the frame "
                                      "will be black (ambient is 0)"));
}

// The first pixel of a PFM that `lanterne reference --pfm` wrote (its bottom-left).
std::vector<float> first_pixel(const fs::path& pfm) {
    std::ifstream in(pfm, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // "PF\nW H\n-1.0\n", then little-endian floats.
    std::size_t start = 0;
    for (int line = 0; line < 3; ++line)
        start = bytes.find('\n', start) + 1;
    std::vector<float> rgb(3, -1.0f);
    if (bytes.size() >= start + 12)
        std::memcpy(rgb.data(), bytes.data() + start, 12);
    return rgb;
}

class Background : public Scratch {
  protected:
    // The reference's first pixel (the background: the box sits in the middle).
    std::vector<float> corner(const std::string& scene, const std::string& options) {
        const fs::path pfm = dir_ / "frame.pfm";
        fs::remove(pfm);
        Result r = run("reference " + scene + " --size 16x12 --out " +
                       (dir_ / "frame.png").string() + " --pfm " + pfm.string() + " " + options);
        r.output = unplaced(r.output);
        EXPECT_EQ(r.status, 0) << r.output;
        return first_pixel(pfm);
    }
};

TEST_F(Background, TheScenesKeyTheOptionAndTheFramedGreyShowWhereNoObjectIs) {
    const std::string scene = data("view/background.json"); // "background": [0.3, 0.5, 0.7]
    EXPECT_EQ(corner(scene, ""), (std::vector<float>{0.3f, 0.5f, 0.7f}));
    EXPECT_EQ(corner(scene, "--background 0.25,0.5,1"), (std::vector<float>{0.25f, 0.5f, 1.0f}));
    // #rrggbb is sRGB-encoded: 0x80 is linear 0.2158.
    const std::vector<float> hex = corner(scene, "--background '#808080'");
    for (float c : hex)
        EXPECT_NEAR(c, 0.2158, 1e-4);
    // A one-line scene, framed: grey, not black, so that a black model shows; the
    // grey nearest 0.18 that the 8-bit output holds exactly (linear 46/255, sRGB
    // 118/255), so that its pixels add no rounding to the error against the
    // reference (0.34 of a level on every one for 0.18 in sRGB).
    fs::copy_file(data("view/box.obj"), dir_ / "box.obj");
    const std::string bare = write("bare.json", R"({"objects": [{"mesh": "box.obj"}]})");
    for (float c : corner(bare, ""))
        EXPECT_FLOAT_EQ(c, 46.0f / 255.0f);
    const std::string srgb =
        write("srgb.json", R"({"color": {"output": "srgb"}, "objects": [{"mesh": "box.obj"}]})");
    for (float c : corner(srgb, "")) // the float image holds the encoded output
        EXPECT_NEAR(c, 118.0 / 255.0, 1e-6);
    // The default of a scene with a camera stays black.
    EXPECT_EQ(corner(data("view/lamp.json"), ""), (std::vector<float>{0.0f, 0.0f, 0.0f}));
}

TEST_F(Background, AWrongValueIsRefusedWithTheFormsItTakes) {
    for (const char* wrong : {"red", "1,2", "1,2,3,4", "0,-1,0", "#12345", "#gg0000", "1,2,"}) {
        Result r = run("reference " + data("view/background.json") + " --out " +
                       (dir_ / "x.png").string() + " --background '" + wrong + "'");
        r.output = unplaced(r.output);
        EXPECT_EQ(r.status, 2) << wrong << "\n" << r.output;
        EXPECT_CONTAINS(r.output, "lanterne reference: --background: expected R,G,B");
    }
}

TEST(BackgroundKey, IsAKeyOfTheSchemaWithASuggestion) {
    Result r = run("check " + data("view/background_typo.json"));
    r.output = unplaced(r.output);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "did you mean \"background\"");
}

} // namespace
} // namespace lanterne::cli_test

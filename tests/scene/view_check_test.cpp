// The view check's lights against the objects' boxes (scene/view_check.h): each light
// finds its nearest box through a hierarchy, so the check stays near-linear in a scene
// of many lights and many objects, and names the same nearest object a scan would.
#include "io/io.h"
#include "scene/view_check.h"
#include "support/cube_obj.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <string>

namespace lanterne {
namespace {

using test::cube_obj;
using test::TempDir;

// n unit cubes 10 apart on a line along -Z in front of the camera, and a light 3 to the
// side of each: radius 1 (reaching nothing; its nearest cube, 2 away) or 5, alternately.
Scene row_of(TempDir& dir, int n, Diagnostics& diag) {
    dir.write("cube.obj", cube_obj);
    std::string objects, lights;
    for (int k = 0; k < n; ++k) {
        const std::string z = std::to_string(-10 * k - 10);
        objects += std::string(k ? "," : "") + R"({"name": "o)" + std::to_string(k) +
                   R"(", "mesh": "cube.obj", "position": [0, 0, )" + z + "]}";
        lights += std::string(k ? "," : "") + R"({"name": "l)" + std::to_string(k) +
                  R"(", "position": [3, 0, )" + z + R"(], "radius": )" + (k % 2 ? "5" : "1") + "}";
    }
    return load_scene(
        dir.write("row.json",
                  R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0], "far": 1e5},
                                              "objects": [)" +
                      objects + R"(], "lights": [)" + lights + "]}"),
        diag);
}

TEST(ViewCheck, EachLightNamesTheNearestObjectAsAScanWould) {
    TempDir dir;
    Diagnostics diag;
    Scene scene = row_of(dir, 64, diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string(); // warnings only
    std::string all;
    for (const Diagnostic& warning : diag.warnings())
        all += warning.to_string() + "\n";
    // Light 0 beside cube 0: 2 away (3 from its center, the cube reaching 1 toward it).
    EXPECT_NE(all.find("light \"l0\" reaches no object: the nearest, \"o0\", is 2 away; radius "
                       "2.05 would reach it"),
              std::string::npos)
        << all;
    EXPECT_NE(all.find("light \"l62\" reaches no object: the nearest, \"o62\", is 2 away"),
              std::string::npos)
        << all;
    EXPECT_EQ(all.find("light \"l1\" reaches no object"), std::string::npos) << all;
}

// Two cubes as near to a light: the first listed is named, as a scan in scene order
// names it, whichever of the two is listed first.
TEST(ViewCheck, OfTwoObjectsAsNearTheFirstListedIsNamed) {
    TempDir dir;
    dir.write("cube.obj", cube_obj);
    std::string others;
    for (int k = 0; k < 9; ++k) // far cubes on both sides, so the tree has levels
        others += R"({"name": "c)" + std::to_string(k) + R"(", "mesh": "cube.obj", "position": [)" +
                  std::to_string(k % 2 ? 40 + k : -40 - k) + R"(, 0, -20]},)";
    const std::string a = R"({"name": "a", "mesh": "cube.obj", "position": [0, 0, -10]})";
    const std::string b = R"({"name": "b", "mesh": "cube.obj", "position": [0, 0, -30]})";
    for (const bool a_first : {true, false}) {
        SCOPED_TRACE(a_first ? "a listed first" : "b listed first");
        Diagnostics diag;
        load_scene(dir.write("tie.json", R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0]},
            "objects": [)" + others + (a_first ? a + "," + b : b + "," + a) +
                                             R"(],
            "lights": [{"name": "mid", "position": [0, 0, -20], "radius": 1}]})"),
                   diag);
        ASSERT_TRUE(diag.empty()) << diag.to_string();
        std::string all;
        for (const Diagnostic& warning : diag.warnings())
            all += warning.to_string() + "\n";
        EXPECT_NE(all.find(std::string("light \"mid\" reaches no object: the nearest, \"") +
                           (a_first ? "a" : "b") + "\", is 9 away"),
                  std::string::npos)
            << all;
    }
}

TEST(ViewCheck, LightsAgainstObjectsGrowNearLinearly) {
    TempDir dir;
    auto visits = [&](int n) {
        Diagnostics diag;
        Scene scene = row_of(dir, n, diag);
        Diagnostics again;
        return double(warn_of_view(scene, again));
    };
    const double small = visits(256), large = visits(1024);
    // 4 times the lights and the objects: a nearest-box search each is about 4 * 10/8
    // = 5 times the work; a scan of every box for every light, 16 times (it was).
    EXPECT_LT(large / small, 8.0) << small << " then " << large << " boxes measured";
    EXPECT_GT(small, 0.0);
}

} // namespace
} // namespace lanterne

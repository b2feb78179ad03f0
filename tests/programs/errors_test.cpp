// Errors a person can jump to (issue 21), through `lanterne check`'s output: every
// message about a JSON value at file:line:column, OBJ errors at obj:line naming the
// index, missing files with the closest name of their folder, and a number out of
// range reported at its place with the file's other errors.
#include "support/cli.h"

#include <string>

namespace lanterne::cli_test {
namespace {

TEST(Errors, ASemanticErrorAnUnknownKeyAndAWarningHaveLineAndColumn) {
    const Result r = run("check " + data("errors/located.json"));
    EXPECT_EQ(r.status, 2) << r.output;
    // The value's first character; for an unknown key, the key's.
    EXPECT_CONTAINS(r.output, "located.json:7:16: /lights/2/radius: must be a positive number, "
                              "got -2\n");
    EXPECT_CONTAINS(r.output, "located.json:5:22: /lights/1/radus: unknown key \"radus\"; did "
                              "you mean \"radius\"?\n");
    // "up" is not in the file: the warning is placed at the camera that lacks it.
    EXPECT_CONTAINS(r.output, "warning: " + data("errors/located.json") +
                                  ":2:13: /camera/up: not given, and the default");
}

TEST(Errors, ANumberOutOfRangeIsReportedAtItsPlaceWithTheOtherErrors) {
    const Result r = run("check " + data("errors/overflow.json"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "overflow.json:3:29: /lights/0/radius: number 1e400 is out of "
                              "range (largest is 1.8e308)\n");
    EXPECT_CONTAINS(r.output, "overflow.json:4:29: /lights/1/radius: number -1e400 is out of "
                              "range (smallest is -1.8e308)\n");
    EXPECT_CONTAINS(r.output, "overflow.json:5:35: /lights/2/position/1: number 10000000000");
    EXPECT_CONTAINS(r.output, "... (310 bytes) is out of range (largest is 1.8e308)\n");
    EXPECT_CONTAINS(r.output, "overflow.json:4:37: /lights/1/colr: unknown key \"colr\"");
    EXPECT_EQ(r.output.find("invalid JSON"), std::string::npos) << r.output;
    // The stand-in the parse read in its place is not the file's: nothing about it.
    EXPECT_EQ(r.output.find("1e+308"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("must be"), std::string::npos) << r.output;
}

TEST(Errors, ObjIndicesOutOfRangeNameTheirLineCornerKindAndCount) {
    const std::string scene = data("errors/bad_indices.json");
    const Result r = run("check " + scene);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "bad_v.obj:5: face corner 3: v index 4 is out of range (the file "
                              "has 3 vertices)\n    the mesh of " +
                                  scene + ":3:14: /objects/0/mesh\n");
    EXPECT_CONTAINS(r.output, "bad_vt.obj:7: face corner 2: vt index 3 is out of range (the file "
                              "has 2 texture coordinates)\n    the mesh of " +
                                  scene + ":4:14: /objects/1/mesh\n");
    EXPECT_CONTAINS(r.output, "bad_vn.obj:6: face corner 1: vn index -2 is out of range (1 "
                              "normal comes before it)\n    the mesh of " +
                                  scene + ":5:14: /objects/2/mesh\n");
}

TEST(Errors, AMissingFileSuggestsTheClosestNameOfItsFolder) {
    const std::string scene = data("errors/missing_texture.json");
    for (const std::string& confine : {std::string(), " --confine " + data("errors")}) {
        const Result r = run("check " + scene + confine);
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_CONTAINS(r.output, "stone_normall.png\": no such file; did you mean "
                                  "\"stone_normal.png\"?");
        EXPECT_CONTAINS(r.output, scene + ":3:67: /objects/1/mesh: cannot read OBJ \"");
        EXPECT_CONTAINS(r.output, "cub.obj\": no such file; did you mean \"cube.obj\"?");
    }
}

} // namespace
} // namespace lanterne::cli_test

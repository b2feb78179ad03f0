// A written limit for every resource a file may ask for (issue 11): objects, lights,
// capture frames, triangles per mesh and per scene, each an error naming the file and
// the JSON path, and each constant the value docs/limits.md's table states.
#include "base/files.h"
#include "io/image_file.h"
#include "io/io.h"
#include "io/obj.h"
#include "scene/scene.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace lanterne;

namespace {

using test::TempDir;
using test::TempFile;

std::string nulls(std::size_t count) {
    std::string out = "[";
    for (std::size_t i = 0; i < count; ++i)
        out += i ? ",null" : "null";
    return out + "]";
}

bool has_limit_error(const Diagnostics& diag) {
    return diag.contains("more than the limit of");
}

TEST(ResourceLimits, MoreObjectsThanTheLimitIsOneErrorAtObjects) {
    TempFile over("{\"objects\": " + nulls(kMaxObjects + 1) + "}");
    Diagnostics diag;
    parse_scene(over.path(), diag);
    ASSERT_EQ(diag.size(), 1u) << diag.to_string();
    EXPECT_EQ(diag.items()[0].to_string(),
              over.path() + ":1:13: /objects: 1000001 objects, more than the limit of 1000000");

    TempFile at("{\"objects\": " + nulls(kMaxObjects) + "}");
    Diagnostics at_diag;
    parse_scene(at.path(), at_diag);
    EXPECT_FALSE(has_limit_error(at_diag)); // only "must be an object", a million times
}

TEST(ResourceLimits, MoreLightsThanTheLimitIsOneErrorAtLights) {
    TempFile over("{\"lights\": " + nulls(kMaxLights + 1) + "}");
    Diagnostics diag;
    parse_scene(over.path(), diag);
    ASSERT_EQ(diag.size(), 1u) << diag.to_string();
    EXPECT_EQ(
        diag.items()[0].to_string(),
        over.path() +
            ":1:12: /lights: 1000001 lights, more than the limit of 1000000 (the light passes' "
            "single-precision sum stays finite for at most that many)");

    TempFile at("{\"lights\": " + nulls(kMaxLights) + "}");
    Diagnostics at_diag;
    parse_scene(at.path(), at_diag);
    EXPECT_FALSE(has_limit_error(at_diag));
}

TEST(ResourceLimits, MoreCaptureFramesThanTheLimitIsOneErrorAtFrames) {
    TempFile over("{\"frames\": " + nulls(kMaxCaptureFrames + 1) + "}");
    Diagnostics diag;
    parse_capture_script(over.path(), Camera{}, diag);
    ASSERT_EQ(diag.size(), 1u) << diag.to_string();
    EXPECT_EQ(diag.items()[0].to_string(),
              over.path() + ":1:12: /frames: 10001 frames, more than the limit of 10000");

    TempFile at("{\"frames\": " + nulls(kMaxCaptureFrames) + "}");
    Diagnostics at_diag;
    parse_capture_script(at.path(), Camera{}, at_diag);
    EXPECT_FALSE(has_limit_error(at_diag));
}

// Three triangles: two faces and a quad.
const char* kThreeTriangles = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 2 3 4\n";

TEST(ResourceLimits, AMeshOfMoreTrianglesThanItsLimitIsAnErrorAtItsJsonPath) {
    TempDir dir;
    const std::string obj = dir.write("three.obj", kThreeTriangles);
    ObjModel model;
    Diagnostics diag;
    EXPECT_FALSE(load_obj(obj, "scene.json", "/objects/0/mesh", model, diag, {}, 2));
    ASSERT_EQ(diag.size(), 1u) << diag.to_string();
    EXPECT_EQ(diag.items()[0].to_string(), obj + ": more than 2 triangles, the limit of one "
                                                 "mesh (its faces make 3)\n    the mesh of "
                                                 "scene.json: /objects/0/mesh");

    Diagnostics at;
    EXPECT_TRUE(load_obj(obj, "scene.json", "/objects/0/mesh", model, at, {}, 3)) << at.to_string();
    EXPECT_EQ(model.mesh.triangle_count(), 3u);
}

TEST(ResourceLimits, APolygonPastTheLimitIsRefusedBeforeItIsTriangulated) {
    TempDir dir;
    // A convex hexagon: 4 triangles.
    const std::string obj =
        dir.write("hexagon.obj", "v 2 0 0\nv 1 2 0\nv -1 2 0\nv -2 0 0\nv -1 -2 0\nv 1 -2 0\n"
                                 "f 1 2 3 4 5 6\n");
    ObjModel model;
    Diagnostics diag;
    EXPECT_FALSE(load_obj(obj, "scene.json", "/objects/0/mesh", model, diag, {}, 3));
    EXPECT_TRUE(diag.contains(": more than 3 triangles, the limit of one mesh"))
        << diag.to_string();
}

TEST(ResourceLimits, MoreTrianglesInTheSceneThanItsLimitIsAnErrorAtTheMeshThatPassedIt) {
    TempDir dir;
    dir.write("a.obj", kThreeTriangles);
    dir.write("b.obj", kThreeTriangles);
    const std::string scene_path = dir.write(
        "scene.json", R"({"objects": [{"mesh": "a.obj"}, {"mesh": "a.obj"}, {"mesh": "b.obj"}]})");
    Diagnostics diag;
    LoadRecord record;
    Scene scene = parse_scene(scene_path, diag, {}, &record);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    load_scene_assets(scene, diag, record, 5);
    ASSERT_EQ(diag.size(), 1u) << diag.to_string();
    EXPECT_EQ(diag.items()[0].to_string(),
              scene_path + ":1:61: /objects/2/mesh: OBJ \"" + dir.path("b.obj") +
                  "\" brings the scene to 6 triangles, more than the limit of 5");

    // Instances of one mesh count once: it is loaded once.
    Diagnostics at;
    Scene again = parse_scene(scene_path, at, {}, &record);
    load_scene_assets(again, at, record, 6);
    EXPECT_TRUE(at.empty()) << at.to_string();
}

TEST(ResourceLimits, TheConstantsAreWhatTheDocsSay) {
    std::ifstream in(std::string(LANTERNE_SOURCE_DIR) + "/docs/limits.md");
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string readme = buffer.str();
    const std::size_t limits = readme.find("## Limits");
    ASSERT_NE(limits, std::string::npos);
    const std::string table = readme.substr(limits, readme.find("\n## ", limits) - limits);
    struct Row {
        std::size_t constant, value;
        const char* text;
    };
    const Row rows[] = {
        {kMaxMeshTriangles, 16777216, "| triangles of one mesh | 2^24 = 16,777,216 |"},
        {kMaxSceneTriangles, 33554432,
         "| triangles of a scene (its meshes, each once) | 2^25 = "
         "33,554,432 |"},
        {kMaxObjects, 1000000, "| objects of a scene | 1,000,000 |"},
        {kMaxLights, 1000000, "| lights of a scene | 1,000,000 |"},
        {kMaxCaptureFrames, 10000,
         "| frames of a capture (script and `--time` together) | "
         "10,000 |"},
        {kMaxErrorsPerFile, 100, "| errors (and warnings) listed per file | 100 |"},
        {kMaxJsonBytes, 64 * kMiB, "| scene or capture script (JSON) | 64 MiB |"},
    };
    for (const Row& row : rows) {
        EXPECT_EQ(row.constant, row.value) << row.text;
        EXPECT_NE(table.find(row.text), std::string::npos) << row.text;
    }
}

} // namespace

// Writing scenes in an editor: the committed JSON Schemas are the ones the key tables
// generate, "$schema" and comments are accepted, "ambient" takes a gray number, the
// shape fixtures the schema test rejects are rejected by the loader too, and a scene
// with JSON errors still reports its missing assets in the same run.
#include "io/io.h"
#include "io/schema.h"
#include "scene/scene.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

using namespace lanterne;
namespace fs = std::filesystem;

namespace {

using test::TempDir;

std::string asset(const std::string& name) {
    return (fs::path(LANTERNE_TEST_DATA) / "assets" / name).lexically_normal().string();
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::set<std::string> pointers(const Diagnostics& diag) {
    std::set<std::string> out;
    for (const Diagnostic& d : diag.items())
        out.insert(d.path);
    return out;
}

std::string listing(const Diagnostics& diag) {
    return diag.to_string();
}

std::vector<fs::path> json_files(const fs::path& folder) {
    std::vector<fs::path> out;
    for (const auto& entry : fs::directory_iterator(folder))
        if (entry.path().extension() == ".json")
            out.push_back(entry.path());
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace

// ---------------------------------------------------------------------------
// The schema files

TEST(Schema, CommittedSceneSchemaIsTheGeneratedOne) {
    const std::string committed =
        read_file(std::string(LANTERNE_SOURCE_DIR) + "/configs/schema/scene.schema.json");
    EXPECT_EQ(committed, scene_schema_text())
        << "regenerate it: lanterne schema scene > configs/schema/scene.schema.json";
}

TEST(Schema, CommittedCaptureSchemaIsTheGeneratedOne) {
    const std::string committed =
        read_file(std::string(LANTERNE_SOURCE_DIR) + "/configs/schema/capture.schema.json");
    EXPECT_EQ(committed, capture_schema_text())
        << "regenerate it: lanterne schema capture > configs/schema/capture.schema.json";
}

TEST(Schema, CarriesTheTablesRangesChoicesAndKeySets) {
    const auto schema = nlohmann::json::parse(scene_schema_text());
    EXPECT_EQ(schema["$schema"], "https://json-schema.org/draft/2020-12/schema");
    const auto& defs = schema["$defs"];
    EXPECT_EQ(defs["camera"]["properties"]["fov_y_deg"]["exclusiveMaximum"], 180.0);
    EXPECT_EQ(defs["light"]["properties"]["radius"]["minimum"], 1e-18);
    EXPECT_EQ(defs["light"]["properties"]["radius"]["default"], 5);
    EXPECT_EQ(schema["properties"]["quality"]["enum"],
              nlohmann::json::array({"fast", "tutorial", "precise"}));
    EXPECT_EQ(schema["properties"]["attenuation_size"]["maximum"], 128.0);
    EXPECT_EQ(defs["object"]["required"], nlohmann::json::array({"mesh"}));
    EXPECT_EQ(defs["material"]["additionalProperties"], false);
    EXPECT_EQ(defs["material"]["properties"].size(), 13u);
}

// ---------------------------------------------------------------------------
// What an editor writes

TEST(Schema, SchemaKeyIsAcceptedAndIgnored) {
    TempDir dir;
    Diagnostics diag;
    Scene scene =
        parse_scene(dir.write("scene.json", R"({"$schema": "../configs/schema/scene.schema.json",
        "ambient": [0.1, 0.2, 0.3]})"),
                    diag);
    EXPECT_TRUE(diag.empty()) << listing(diag);
    EXPECT_FLOAT_EQ(scene.ambient.y, 0.2f);

    Diagnostics script_diag;
    CaptureScript script = parse_capture_script(
        dir.write("script.json",
                  R"({"$schema": "../schema/capture.schema.json", "frames": [{"time": 1}]})"),
        Camera{}, script_diag);
    EXPECT_TRUE(script_diag.empty()) << listing(script_diag);
    ASSERT_EQ(script.frames.size(), 1u);
}

TEST(Schema, SchemaKeyMustBeAString) {
    TempDir dir;
    Diagnostics diag;
    parse_scene(dir.write("scene.json", R"({"$schema": 7})"), diag);
    ASSERT_EQ(diag.size(), 1u) << listing(diag);
    EXPECT_EQ(diag.items()[0].path, "/$schema");
    EXPECT_EQ(diag.items()[0].message, "must be the path or URL of a JSON Schema, got 7");
}

TEST(Comments, LineAndBlockCommentsAreSkippedInScenesAndScripts) {
    TempDir dir;
    Diagnostics diag;
    Scene scene = parse_scene(dir.write("scene.json", R"({
  // a dim blue room
  "ambient": [0.1, 0.1, /* more blue */ 0.2],
  /* "quality": "fast", */
  "quality": "precise" // the reference's match
})"),
                              diag);
    EXPECT_TRUE(diag.empty()) << listing(diag);
    EXPECT_FLOAT_EQ(scene.ambient.z, 0.2f);
    EXPECT_EQ(scene.quality, Quality::Precise);

    Diagnostics script_diag;
    CaptureScript script =
        parse_capture_script(dir.write("script.json", "{\"frames\": [ // first\n{\"time\": 2}]}"),
                             Camera{}, script_diag);
    EXPECT_TRUE(script_diag.empty()) << listing(script_diag);
    ASSERT_EQ(script.frames.size(), 1u);
    EXPECT_EQ(script.frames[0].time, 2.0);
}

TEST(Comments, ErrorLinesCountTheCommentsLines) {
    TempDir dir;
    Diagnostics diag;
    parse_scene(dir.write("scene.json", "{\n"
                                        "  // line 2\n"
                                        "  /* line 3\n"
                                        "     line 4 */\n"
                                        "  \"lights\": [\n"
                                        "    {\"radius\": 2,}\n" // line 6: trailing comma
                                        "  ]\n"
                                        "}\n"),
                diag);
    ASSERT_EQ(diag.size(), 1u) << listing(diag);
    EXPECT_EQ(diag.items()[0].line, 6) << listing(diag);
    EXPECT_EQ(diag.items()[0].column, 18) << listing(diag);
}

TEST(Ambient, ANumberMeansGray) {
    TempDir dir;
    Diagnostics diag;
    Scene scene = parse_scene(dir.write("scene.json", R"({"ambient": 0.25})"), diag);
    EXPECT_TRUE(diag.empty()) << listing(diag);
    EXPECT_EQ(scene.ambient, glm::vec3(0.25f));
}

TEST(Ambient, ANegativeNumberIsAnError) {
    TempDir dir;
    Diagnostics diag;
    parse_scene(dir.write("scene.json", R"({"ambient": -0.5})"), diag);
    ASSERT_EQ(diag.size(), 1u) << listing(diag);
    EXPECT_EQ(diag.items()[0].path, "/ambient");
    EXPECT_EQ(diag.items()[0].message, "must be a non-negative number, got -0.5");
    Diagnostics pair;
    parse_scene(dir.write("pair.json", R"({"ambient": [0.1, 0.1]})"), pair);
    ASSERT_EQ(pair.size(), 1u) << listing(pair);
    EXPECT_EQ(pair.items()[0].message,
              "must be a non-negative number or an array of 3 numbers, got [0.1,0.1]");
}

// ---------------------------------------------------------------------------
// The loader's side of tests/schema/validate_examples.py: each shape fixture the schema
// must reject is rejected by phase 1 (so the schema test's claim is about real errors).

TEST(ShapeFixtures, EverySceneFixtureFailsPhaseOne) {
    const auto files = json_files(fs::path(LANTERNE_TEST_DATA) / "scenes" / "shape");
    ASSERT_GE(files.size(), 30u);
    for (const fs::path& file : files) {
        Diagnostics diag;
        parse_scene(file.string(), diag);
        EXPECT_FALSE(diag.empty()) << file << " is valid to the loader";
    }
}

TEST(ShapeFixtures, EveryCaptureFixtureFailsToParse) {
    const auto files = json_files(fs::path(LANTERNE_TEST_DATA) / "scenes" / "capture_shape");
    ASSERT_GE(files.size(), 8u);
    for (const fs::path& file : files) {
        Diagnostics diag;
        parse_capture_script(file.string(), Camera{}, diag);
        EXPECT_FALSE(diag.empty()) << file << " is valid to the loader";
    }
}

// ---------------------------------------------------------------------------
// One run lists the JSON errors and the asset errors

struct BothPhasesCase {
    const char* name;
    std::string json;
    std::vector<std::string> expected; // JSON pointers of the errors, all of them
};

class BothPhases : public ::testing::TestWithParam<BothPhasesCase> {};

TEST_P(BothPhases, ListsEveryErrorInOneRun) {
    const BothPhasesCase& c = GetParam();
    TempDir dir;
    Diagnostics diag;
    Scene scene = load_scene(dir.write("scene.json", c.json), diag);
    EXPECT_EQ(pointers(diag), std::set<std::string>(c.expected.begin(), c.expected.end()))
        << listing(diag);
    // The scene returned is phase 1's, as before: no assets loaded into it.
    EXPECT_TRUE(scene.meshes.empty());
}

const std::string quad = "\"" + asset("scene_quad.obj") + "\"";
const std::string missing_mesh = "\"" + asset("no_such_mesh.obj") + "\"";
const std::string missing_image = "\"" + asset("no_such_image.png") + "\"";

INSTANTIATE_TEST_SUITE_P(
    Scenes, BothPhases,
    ::testing::Values(
        BothPhasesCase{"UnknownKeyAndMissingMesh",
                       R"({"lightz": [], "objects": [{"mesh": )" + missing_mesh + "}]}",
                       {"/lightz", "/objects/0/mesh"}},
        BothPhasesCase{"BadMeshValueBesideAMissingMesh",
                       R"({"objects": [{"mesh": 5}, {"mesh": )" + missing_mesh + "}]}",
                       {"/objects/0/mesh", "/objects/1/mesh"}},
        BothPhasesCase{"MaterialKeyTypoAndItsMissingTexture",
                       R"({"materials": {"m": {"difuse": 1, "gloss": )" + missing_image +
                           R"(}}, "objects": [{"mesh": )" + quad + R"(, "material": "m"}]})",
                       {"/materials/m/difuse", "/materials/m/gloss"}},
        BothPhasesCase{"UnknownMaterialOnAMissingMesh",
                       R"({"objects": [{"mesh": )" + missing_mesh + R"(, "material": "stoen"}]})",
                       {"/objects/0/material", "/objects/0/mesh"}},
        BothPhasesCase{"ObjectNotAnObjectAndAMissingProgram",
                       R"({"materials": {"p": {"program": {"vertex": ")" + asset("no_such.vp") +
                           R"(", "fragment": ")" + asset("scene_light.fp") +
                           R"("}}}, "objects": [7, {"mesh": )" + quad + R"(, "material": "p"}]})",
                       {"/objects/0", "/materials/p/program/vertex"}},
        BothPhasesCase{"MaterialNotAnObjectAndAGarbageMesh",
                       R"({"materials": {"m": 3}, "objects": [{"mesh": )" + quad +
                           R"(, "material": "m"}, {"mesh": ")" + asset("scene_garbage.obj") +
                           R"("}]})",
                       // The garbage mesh's error is in the OBJ file itself, no pointer
                       // (the scene value that names it is listed under the message).
                       {"/materials/m", ""}},
        BothPhasesCase{"SharedMissingMeshReportedOnce",
                       R"({"objects": [{"mesh": )" + missing_mesh + R"(, "scale": 0}, {"mesh": )" +
                           missing_mesh + R"(, "material": 1}]})",
                       {"/objects/0/scale", "/objects/1/material", "/objects/0/mesh"}},
        BothPhasesCase{"LightErrorAndAnUnusedMaterialsMissingTexture",
                       R"({"materials": {"spare": {"diffuse": )" + missing_image +
                           R"(}}, "lights": [{"radius": -1}]})",
                       {"/lights/0/radius", "/materials/spare/diffuse"}},
        BothPhasesCase{"CameraErrorsAndAMissingHeightMap",
                       R"({"camera": {"fov_y_deg": 0, "position": [0, 1, 0], "target": [0, 1, 0]},
                           "materials": {"h": {"height": )" +
                           missing_image + R"(}}, "objects": [{"mesh": )" + quad +
                           R"(, "material": "h"}]})",
                       {"/camera/fov_y_deg", "/camera", "/materials/h/height"}},
        BothPhasesCase{"SyntaxErrorStopsAtTheSyntax",
                       R"({"objects": [{"mesh": )" + missing_mesh + "},]}",
                       {""}},
        BothPhasesCase{"TopLevelNotAnObject", "[1, 2]", {""}}),
    [](const ::testing::TestParamInfo<BothPhasesCase>& info) { return info.param.name; });

// `lanterne check` and argument handling: no GL needed. Every bad-input case
// checks the exit status and the message a person reads.
#include "common.h"

namespace lanterne::cli_test {
namespace {

TEST(Check, EveryExampleSceneIsValid) {
    for (const auto& entry : fs::directory_iterator(source("configs"))) {
        if (entry.path().extension() != ".json")
            continue;
        Result r = run("check " + entry.path().string());
        EXPECT_EQ(r.status, 0) << entry.path() << "\n" << r.output;
        EXPECT_CONTAINS(r.output, ": ok:");
    }
}

TEST(Check, PrintsTheWorldBoundsOfTheSceneAndEachObject) {
    // floor.json: a 10 m floor; scaled_floor.json: a 1 m floor scaled by 10.
    for (const char* scene : {"gl/floor.json", "gl/scaled_floor.json"}) {
        Result r = run("check " + data(scene));
        EXPECT_EQ(r.status, 0) << r.output;
        EXPECT_CONTAINS(r.output, "  bounds: [-5, 0, -5] to [5, 0, 5] (10 x 0 x 10)\n");
        EXPECT_CONTAINS(r.output, "    floor: [-5, 0, -5] to [5, 0, 5]\n");
    }
}

TEST_F(Scratch, ABareSceneIsFramedAndLitWithTwoWarningsAndAPastableCamera) {
    fs::copy_file(data("assets/asset_cube_uv.obj"), dir_ / "x.obj");
    Result r = run("check " + write("scene.json", R"({"objects": [{"mesh": "x.obj"}]})"));
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "warning: " + (dir_ / "scene.json").string() +
                                  ": /lights: no lights: a default light at the camera is used");
    EXPECT_CONTAINS(r.output, "scene.json: /camera: no camera: the view frames the scene's bounds");
    EXPECT_CONTAINS(r.output, ": ok: 1 objects, 1 lights");

    // The camera it prints, pasted into the scene, is a camera check takes as given.
    const std::string key = "\"camera\": {";
    const std::size_t start = r.output.find(key);
    ASSERT_NE(start, std::string::npos) << r.output;
    const std::size_t end = r.output.find('}', start);
    ASSERT_NE(end, std::string::npos) << r.output;
    const std::string camera = r.output.substr(start, end + 1 - start);
    Result pasted =
        run("check " + write("pasted.json", "{" + camera + R"(, "objects": [{"mesh": "x.obj"}]})"));
    EXPECT_EQ(pasted.status, 0) << camera << "\n" << pasted.output;
    EXPECT_EQ(pasted.output.find("/camera"), std::string::npos) << pasted.output;
    EXPECT_CONTAINS(pasted.output, "no lights: a default light at the camera is used");
}

TEST(Check, MalformedJsonGivesLineAndColumn) {
    Result r = run("check " + data("scenes/malformed.json"));
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "malformed.json:3:");
    EXPECT_CONTAINS(r.output, "invalid JSON");
}

TEST(Check, UnknownKeySuggestsTheClosest) {
    Result r = run("check " + data("scenes/unknown_key.json"));
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(
        r.output,
        "unknown_key.json: /lights/1/radus: unknown key \"radus\"; did you mean \"radius\"?");
}

TEST_F(Scratch, NegativeRadiusNamesFilePathAndValue) {
    std::string scene = write("scene.json", R"({"lights": [{"radius": 1}, {"radius": -2}]})");
    Result r = run("check " + scene);
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "scene.json: /lights/1/radius: must be a positive number, got -2");
}

TEST_F(Scratch, WrongTypesAreReportedNotCrashed) {
    std::string scene =
        write("scene.json", R"({"camera": "front", "lights": {"a": 1}, "objects": [3]})");
    Result r = run("check " + scene);
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "/camera: ");
    EXPECT_CONTAINS(r.output, "/lights: ");
    EXPECT_CONTAINS(r.output, "/objects/0: ");
}

// How each MTL bump map was read and the keys Lanterne ignores, at their MTL line;
// a missing MTL image is a warning, and the scene still checks.
TEST_F(Scratch, PrintsMtlReadingsIgnoredKeysAndWarnings) {
    write("m.mtl", "newmtl a\nKa 1 1 1\nmap_bump -bm 2 source.png\nmap_Kd gone.png\n");
    // A gray image: a height map, as the MTL spec means bump maps.
    fs::copy_file(data("assets/scene_height.png"), dir_ / "source.png");
    write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    std::string scene = write("scene.json", R"({"objects": [{"mesh": "m.obj"}]})");
    Result r = run("check " + scene);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "  " + (dir_ / "m.mtl").string() +
                                  ":3: map_bump \"source.png\" read as a height map\n");
    EXPECT_CONTAINS(r.output,
                    "  " + (dir_ / "m.mtl").string() + ":2: Ka is not used by Lanterne; ignored\n");
    EXPECT_CONTAINS(r.output,
                    "warning: " + (dir_ / "m.mtl").string() + ":4: map_Kd: cannot read image");
}

TEST(Check, EveryErrorOfTheFileIsReportedOnce) {
    Result r = run("check " + data("scenes/many_errors.json"));
    EXPECT_EQ(r.status, 2);
    for (const char* path :
         {"/camera/fov_y_deg", "/camera/near", "/ambient/1", "/materials/stone/diffuse",
          "/materials/stone/gloss", "/materials/stone/specular_power",
          "/materials/stone/normal_green", "/objects/0", "/objects/0/material",
          "/objects/1/scale/1", "/objects/1/uv_scale", "/lights/0/intensity", "/lights/1/radius",
          "/lights/1/color"})
        EXPECT_CONTAINS(r.output, std::string(": ") + path + ":");
    EXPECT_CONTAINS(r.output, "did you mean \"stone\"?");
    EXPECT_CONTAINS(r.output, "14 errors in");
}

TEST(Check, MissingAndBrokenAssetsAreAllReported) {
    Result r = run("check " + data("scenes/missing_assets.json"));
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "no_such_texture.png");
    EXPECT_CONTAINS(r.output, "no_such_mesh.obj");
    EXPECT_CONTAINS(r.output, "scene_garbage.obj");
    EXPECT_CONTAINS(r.output, "cannot decode image"); // truncated PNG, text named .png
    EXPECT_CONTAINS(r.output, "scene_not_image.png");
    EXPECT_CONTAINS(r.output, "no_such.vp");
    EXPECT_CONTAINS(r.output, "/materials/missing/diffuse");
    EXPECT_CONTAINS(r.output, "/objects/0/mesh");
}

TEST(Check, MissingSceneFile) {
    Result r = run("check /nonexistent/scene.json");
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "/nonexistent/scene.json");
}

TEST(Command, HelpOnEveryCommand) {
    for (const char* command : {"play", "capture", "check", "bench"}) {
        Result r = run(std::string(command) + " --help");
        EXPECT_EQ(r.status, 0) << command;
        EXPECT_CONTAINS(r.output, std::string("usage: lanterne ") + command);
    }
    EXPECT_EQ(run("--help").status, 0);
}

TEST(Command, UnknownOptionSuggestsTheClosest) {
    Result r = run("capture " + source("configs/tutorial.json") + " --sise 64x64");
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "unknown option --sise; did you mean --size?");
}

TEST(Command, UnknownCommandSuggestsTheClosest) {
    Result r = run("captrue x.json");
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "did you mean \"capture\"?");
}

TEST(Command, BadOptionValues) {
    EXPECT_EQ(run("capture " + source("configs/tutorial.json") + " --size big").status, 2);
    EXPECT_EQ(run("capture " + source("configs/tutorial.json") + " --time soon").status, 2);
    Result r = run("capture " + source("configs/tutorial.json") + " --disable specularr");
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "did you mean \"specular\"?");
}

// The reference renders on the CPU: no GL needed.
TEST_F(Scratch, ReferenceWritesPngAndPfm) {
    std::string png = (dir_ / "ref.png").string(), pfm = (dir_ / "ref.pfm").string();
    Result r = run("reference " + source("configs/gold.json") + " --time 1 --size 64x48 --out " +
                   png + " --pfm " + pfm + " --threads 2");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "64x48");
    ASSERT_TRUE(fs::exists(png));
    std::ifstream in(pfm, std::ios::binary);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header, "PF");
    EXPECT_EQ(fs::file_size(pfm), std::uintmax_t(3 + 6 + 5 + 64 * 48 * 3 * 4));
}

TEST(Command, ReferenceNeedsAnOutput) {
    Result r = run("reference " + source("configs/gold.json"));
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "--out");
}

TEST_F(Scratch, ACameraLookingAlongItsUpIsAnError) {
    std::string scene =
        write("scene.json", R"({"camera": {"position": [0, 5, 0], "target": [0, 0, 0]}})");
    Result r = run("check " + scene);
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "scene.json: /camera/up: must not point along the view direction");
}

TEST(Command, ScaleOptionsNeedScale) {
    Result r = run("bench " + source("configs/gold.json") + " --objects 5");
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "--objects goes with --scale");
    r = run("bench " + source("configs/gold.json") + " --frames 2.5");
    EXPECT_EQ(r.status, 2);
    r = run("bench " + source("configs/gold.json") + " --error-frames 0 --chart /tmp/x.svg");
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "--chart");
}

TEST(Command, PlayTakesAQualityTier) {
    // Checked before any window opens.
    Result r = run("play " + source("configs/gold.json") + " --quality precisee");
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "did you mean \"precise\"?");
}

TEST_F(Scratch, ReferenceKeepsItsThreadCountWithDisable) {
    Result r =
        run("reference " + source("configs/gold.json") +
            " --size 32x24 --threads 1 --disable specular --out " + (dir_ / "r.png").string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "on 1 thread");
}

} // namespace
} // namespace lanterne::cli_test

// `lanterne check` and argument handling: no GL needed. Every bad-input case
// checks the exit status and the message a person reads.
#include "support/cli.h"
#include "support/flat_png.h"

#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <string>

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

TEST_F(Scratch, CaptureRefusesAFrameNamedLikeAnotherFramesHeatMap) {
    // With --reference frame "a" writes a_error.png: a frame "a_error" would
    // overwrite it. Refused before any frame is rendered (no GL needed).
    const std::string script = write(
        "script.json",
        R"({"size": [16, 16], "frames": [{"time": 0, "name": "a"}, {"time": 1, "name": "a_error"}]})");
    Result r = run("capture " + source("configs/gold.json") + " --script " + script +
                   " --reference --size 16x16 --out " + (dir_ / "out").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output,
                    "frame \"a_error\" has the name of frame \"a\"'s heat map a_error.png");
    EXPECT_FALSE(fs::exists(dir_ / "out"));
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
        "unknown_key.json:4:22: /lights/1/radus: unknown key \"radus\"; did you mean \"radius\"?");
}

// Issue 21: multisampling takes 1, 2, 4 or 8 samples, and says so.
TEST(Check, AntialiasNamesTheSampleCountsItTakes) {
    Result r = run("check " + data("scenes/antialias_three.json"));
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "/antialias: must be 1, 2, 4 or 8 samples per pixel, got 3");
}

TEST(Check, MaxImagePixelsLowersTheImageLimitAndIsChecked) {
    const std::string scene = data("scenes/full.json");
    EXPECT_EQ(run("check " + scene).status, 0) << run("check " + scene).output;
    Result lowered = run("check " + scene + " --max-image-pixels 1");
    EXPECT_EQ(lowered.status, 2) << lowered.output;
    EXPECT_CONTAINS(lowered.output, "more than the limit of 1 pixels\n");
    for (const char* bad : {"0", "-5", "1.5", "536870912", "lots"}) {
        Result r = run("check " + scene + " --max-image-pixels " + bad);
        EXPECT_EQ(r.status, 2) << bad;
        EXPECT_CONTAINS(r.output,
                        "--max-image-pixels: expected a whole number from 1 to 536870911");
    }
}

// The peak resident memory of `lanterne ARGUMENTS`, in KiB, from wait4 on that one
// process (getrusage's RUSAGE_CHILDREN would give the largest of all the test's
// children); its output is discarded. Under AddressSanitizer the quarantine is
// turned off: it keeps up to 256 MiB of freed memory resident, and the peak would
// measure it rather than what the program holds (3 vs 12 freed images: x1.8).
long peak_rss_kib(const std::string& arguments, int* status) {
    const std::string command =
        std::string("ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=0\" exec ") +
        LANTERNE_BINARY + " " + arguments + " >/dev/null 2>&1";
    const pid_t pid = fork();
    if (pid == 0) {
        execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    int raw = 0;
    rusage usage{};
    if (pid < 0 || wait4(pid, &raw, 0, &usage) != pid)
        return -1;
    *status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return usage.ru_maxrss;
}

// A scene drawing `count` quads, the i-th with the image `names[i % names.size()]`.
std::string image_scene(const std::vector<std::string>& names, std::size_t count) {
    nlohmann::json materials = nlohmann::json::object(), objects = nlohmann::json::array();
    for (std::size_t i = 0; i < count; ++i) {
        const std::string m = "m" + std::to_string(i);
        materials[m] = {{"diffuse", names[i % names.size()]}};
        objects.push_back({{"mesh", data("assets/scene_quad.obj")}, {"material", m}});
    }
    return nlohmann::json{{"camera", nlohmann::json::object()},
                          {"lights", {{{"position", {0, 0, 1}}}}},
                          {"materials", materials},
                          {"objects", objects}}
        .dump();
}

// `count` copies of one image, img0.png to img<count-1>.png, and the scene drawing them.
std::string copies_scene(const fs::path& dir, const std::string& png, std::size_t count) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < count; ++i) {
        names.push_back("img" + std::to_string(i) + ".png");
        std::ofstream(dir / names.back(), std::ios::binary) << png;
    }
    std::ofstream(dir / "scene.json") << image_scene(names, count);
    return (dir / "scene.json").string();
}

// Issue 20: sixteen 8192x8192 PNGs (1.3 MB of files) made check peak at 4.5 GB. The
// scene's images are summed from their headers before any is decoded: five of them
// (2.1 MB here) are 1.25 GiB as RGBA, over the 1 GiB budget, refused with one error.
TEST_F(Scratch, ImagesOverTheScenesBudgetAreRefusedFromTheirHeaders) {
    const std::string scene = copies_scene(dir_, test::flat_png(8192, 8192), 5);
    Result r = run("check " + scene);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output,
                    "scene.json: 5 images decode to 335544320 pixels together, more than the "
                    "limit of 268435456 pixels for a scene (1 GiB as RGBA; "
                    "--max-total-image-pixels raises it): \"" +
                        (dir_ / "img0.png").string() + "\" 8192x8192, ");
    EXPECT_CONTAINS(r.output, "\"" + (dir_ / "img4.png").string() + "\" 8192x8192\n");
    EXPECT_CONTAINS(r.output, "lanterne: 1 error in");
    // Nothing decoded: one of these images alone is 256 MiB as RGBA; 128 MiB is several
    // times the command's own footprint and half of one image.
    int status = -1;
    const long kib = peak_rss_kib("check " + scene, &status);
    EXPECT_EQ(status, 2);
    EXPECT_LT(kib, 128 * 1024) << "peak " << kib << " KiB";
}

TEST_F(Scratch, TheScenesImageBudgetIsAFlagAndCountsEachFileOnce) {
    std::ofstream(dir_ / "big.png", std::ios::binary) << test::flat_png(16, 16);
    std::ofstream(dir_ / "mid.png", std::ios::binary) << test::flat_png(8, 8);
    std::ofstream(dir_ / "small.png", std::ios::binary) << test::flat_png(4, 4);
    // big.png twice: one file, decoded once, 256 + 64 + 16 = 336 pixels.
    const std::string scene =
        write("scene.json", image_scene({"small.png", "big.png", "mid.png", "big.png"}, 4));
    Result fits = run("check " + scene + " --max-total-image-pixels 336");
    EXPECT_EQ(fits.status, 0) << fits.output;
    Result over = run("check " + scene + " --max-total-image-pixels 335");
    EXPECT_EQ(over.status, 2) << over.output;
    // Largest first; the hint names the flag, as the limit is not the default.
    EXPECT_CONTAINS(over.output, "scene.json: 3 images decode to 336 pixels together, more than "
                                 "the limit of 335 pixels for a scene (--max-total-image-pixels): "
                                 "\"" +
                                     (dir_ / "big.png").string() + "\" 16x16, \"" +
                                     (dir_ / "mid.png").string() + "\" 8x8, \"" +
                                     (dir_ / "small.png").string() + "\" 4x4\n");
    for (const char* bad : {"0", "-5", "1.5", "2147483648", "lots"}) {
        Result r = run("check " + scene + " --max-total-image-pixels " + bad);
        EXPECT_EQ(r.status, 2) << bad;
        EXPECT_CONTAINS(r.output,
                        "--max-total-image-pixels: expected a whole number from 1 to 2147483647");
    }
}

// check decodes each image (a corrupt one is still found) and frees it before the
// next: its peak is one image, whatever their number.
TEST_F(Scratch, CheckHoldsOneImageAtATime) {
    // 2048x2048: 16 MiB as RGBA per image (26 KB of PNG), so 3 images are 48 MiB and
    // 12 are 192 MiB, both well above the command's own footprint.
    const std::string png = test::flat_png(2048, 2048);
    fs::create_directories(dir_ / "n");
    fs::create_directories(dir_ / "4n");
    int status_n = -1, status_4n = -1;
    const long n = peak_rss_kib("check " + copies_scene(dir_ / "n", png, 3), &status_n);
    const long four_n = peak_rss_kib("check " + copies_scene(dir_ / "4n", png, 12), &status_4n);
    ASSERT_EQ(status_n, 0);
    ASSERT_EQ(status_4n, 0);
    ASSERT_GT(n, 0);
    // Holding every image, the peak grew 2.8 times from 3 to 12 (82 MB to 229 MB,
    // measured before the fix); one at a time it stays flat. 1.5 leaves room for the
    // allocator and the scene's larger JSON, and fails the first by far.
    EXPECT_LT(double(four_n) / double(n), 1.5) << n << " KiB for 3, " << four_n << " for 12";
    // A corrupt image is still found: its pixel data cut short after a valid header.
    std::string cut = png.substr(0, png.size() / 2);
    std::ofstream(dir_ / "n" / "img1.png", std::ios::binary) << cut;
    Result r = run("check " + (dir_ / "n" / "scene.json").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "/materials/m1/diffuse: cannot ");
}

// Issue 20: compare decoded up to 16384x16384 per image (two 261 KB PNGs: 4.2 GB).
// It takes the scenes' --max-image-pixels now, and reads both headers first.
TEST_F(Scratch, CompareReadsBothHeadersBeforeDecoding) {
    const std::string huge = (dir_ / "huge.png").string(), copy = (dir_ / "copy.png").string();
    const std::string small = (dir_ / "small.png").string();
    std::ofstream(huge, std::ios::binary) << test::flat_png(16384, 16384);
    std::ofstream(copy, std::ios::binary) << test::flat_png(16384, 16384);
    std::ofstream(small, std::ios::binary) << test::flat_png(64, 64);
    const std::string diff = " --diff-dir " + (dir_ / "diff").string();
    Result r = run("compare " + huge + " " + copy + diff);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "cannot decode image \"" + huge +
                                  "\": it is 16384x16384 pixels, more than the limit of "
                                  "67108864 pixels (8192x8192; --max-image-pixels raises it)");
    // Neither decoded: each would be 1 GiB as RGBA; 128 MiB is several times the
    // command's own footprint.
    int status = -1;
    EXPECT_LT(peak_rss_kib("compare " + huge + " " + copy + diff, &status), 128 * 1024);
    EXPECT_EQ(status, 2);
    // Sizes that differ fail the pair without a pixel decoded, whatever the limit.
    r = run("compare " + huge + " " + small + diff);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "FAIL  sizes differ: expected 16384x16384, got 64x64");
    EXPECT_LT(peak_rss_kib("compare " + huge + " " + small + diff, &status), 128 * 1024);
    EXPECT_EQ(status, 1);
    // The flag, as on the commands that load scenes.
    r = run("compare " + small + " " + small + diff + " --max-image-pixels 4095");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "it is 64x64 pixels, more than the limit of 4095 pixels");
    r = run("compare " + small + " " + small + diff + " --max-image-pixels 4096");
    EXPECT_EQ(r.status, 0) << r.output;
    r = run("compare " + small + " " + small + diff + " --max-image-pixels 0");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "--max-image-pixels: expected a whole number from 1 to 536870911");
}

TEST_F(Scratch, NegativeRadiusNamesFilePathAndValue) {
    std::string scene = write("scene.json", R"({"lights": [{"radius": 1}, {"radius": -2}]})");
    Result r = run("check " + scene);
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output,
                    "scene.json:1:39: /lights/1/radius: must be a positive number, got -2");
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

// `lanterne --version`: one line, the `git describe --always --dirty` of the tree it
// was built from (this one, when it is a checkout).
TEST(Command, VersionIsTheCommitItWasBuiltFrom) {
    Result r = run("--version");
    ASSERT_EQ(r.status, 0) << r.output;
    ASSERT_EQ(r.output.rfind("lanterne ", 0), 0u) << r.output;
    ASSERT_EQ(r.output.back(), '\n') << r.output;
    const std::string version = r.output.substr(9, r.output.size() - 10);
    EXPECT_FALSE(version.empty());
    EXPECT_EQ(version.find_first_not_of("0123456789abcdefghijklmnopqrstuvwxyz"
                                        "ABCDEFGHIJKLMNOPQRSTUVWXYZ._+-"),
              std::string::npos)
        << r.output;
    Result head = run_command("git -C " + source("") + " rev-parse --short=7 HEAD");
    if (head.status == 0) {
        EXPECT_NE(version.find(head.output.substr(0, 7)), std::string::npos)
            << version << " is not HEAD " << head.output;
    }
}

// Built from a folder that is no git checkout (a tarball), the version is "unknown".
TEST_F(Scratch, VersionOutsideACheckoutIsUnknown) {
    const std::string out = (dir_ / "version.cpp").string();
    Result r = run_command("cmake -DSOURCE_DIR=" + dir_.string() + " -DOUT=" + out + " -P " +
                           source("cmake/version.cmake"));
    ASSERT_EQ(r.status, 0) << r.output;
    std::ifstream in(out);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_CONTAINS(text, "return \"unknown\";");
}

// The usage line of every command names every option of its table (the "options:"
// list that help prints from the same table that parses), --help aside.
TEST(Command, UsageLineListsEveryOption) {
    for (const char* command :
         {"play", "capture", "check", "bench", "reference", "compare", "merge-reports", "schema"}) {
        Result r = run(std::string(command) + " --help");
        ASSERT_EQ(r.status, 0) << command;
        const std::string& out = r.output;
        const std::size_t usage_end = out.find("\n\n");
        ASSERT_EQ(out.rfind("usage: lanterne " + std::string(command), 0), 0u) << out;
        const std::string usage = out.substr(0, usage_end);
        std::size_t listed = 0;
        for (std::size_t at = out.find("\n  --"); at != std::string::npos;
             at = out.find("\n  --", at + 1)) {
            const std::size_t start = at + 3, end = out.find_first_of(" \n", start);
            const std::string option = out.substr(start, end - start);
            if (option == "--help")
                continue;
            ++listed;
            const bool named = usage.find("[" + option + "]") != std::string::npos ||
                               usage.find("[" + option + " ") != std::string::npos;
            EXPECT_TRUE(named) << command << ": " << option << " missing from\n" << usage;
        }
        if (std::string(command) != "schema") {
            EXPECT_GT(listed, 0u) << command;
        }
        for (std::size_t line = 0, next; line < usage.size(); line = next + 1) {
            next = std::min(usage.find('\n', line), usage.size());
            EXPECT_LE(next - line, 80u) << command << ": a usage line over 80 columns";
        }
    }
}

TEST(Command, UnknownOptionSuggestsTheClosest) {
    Result r = run("capture " + source("configs/tutorial.json") + " --sise 64x64");
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "unknown option --sise; did you mean --size?");
}

TEST(Command, MoreFramesThanTheLimitFromTimesIsRefusedBeforeRendering) {
    std::string times;
    for (int i = 0; i < 10001; ++i)
        times += " --time 0";
    Result r = run("capture " + source("configs/tutorial.json") + times);
    EXPECT_EQ(r.status, 2) << r.output.substr(0, 1000);
    EXPECT_CONTAINS(r.output, "--time: 10001 frames in all (the script's and --time's), more "
                              "than the limit of 10000");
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

// --report-lights (issue 20), refused before the scene is loaded or a context opened.
TEST(Command, BadReportLights) {
    const std::string capture = "capture " + source("configs/tutorial.json");
    Result r = run(capture + " --report r.json --report-lights many");
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "--report-lights: expected a whole number from 0 to 1000000, or all");
    EXPECT_EQ(run(capture + " --report r.json --report-lights 1000001").status, 2);
    EXPECT_EQ(run(capture + " --report r.json --report-lights -1").status, 2);
    r = run(capture + " --report-lights all");
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output, "--report-lights goes with --report");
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

TEST_F(Scratch, ACameraLookingAlongAnUpItGivesIsAnError) {
    std::string scene =
        write("scene.json",
              R"({"camera": {"position": [0, 5, 0], "target": [0, 0, 0], "up": [0, 2, 0]}})");
    Result r = run("check " + scene);
    EXPECT_EQ(r.status, 2);
    EXPECT_CONTAINS(r.output,
                    "scene.json:1:63: /camera/up: must not point along the view direction");
}

// Issue 19: the default up along the view is not the writer's choice: it turns to
// -Z, as spots and animated cameras do, and says so.
TEST_F(Scratch, ACameraLookingStraightDownWithTheDefaultUpTurnsItsUp) {
    for (const char* target : {"[0, 0, 0]", "[0, 9, 0]"}) {
        std::string scene =
            write("scene.json",
                  std::string(R"({"camera": {"position": [0, 5, 0], "target": )") + target + "}}");
        Result r = run("check " + scene);
        EXPECT_EQ(r.status, 0) << r.output;
        // "up" is not in the file: placed at the camera that lacks it.
        EXPECT_CONTAINS(r.output, "scene.json:1:12: /camera/up: not given, and the default [0, 1, "
                                  "0] points along the view direction; using [0, 0, -1]");
    }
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

// Outputs are written in the format their name says, or refused before any work.
TEST_F(Scratch, OutputsNamedInAnotherFormatAreRefused) {
    Result r = run("reference " + source("configs/gold.json") + " --size 8x8 --out " +
                   (dir_ / "x.jpg").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "x.jpg\": the reference is written as PNG; name the file .png");
    r = run("reference " + source("configs/gold.json") + " --size 8x8 --out " +
            (dir_ / "x.PNG").string() + " --pfm " + (dir_ / "x.png").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "--pfm");
    r = run("bench " + source("configs/gold.json") + " --chart " + (dir_ / "c.png").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "c.png\": the chart is drawn as SVG; name the file .svg");
    EXPECT_TRUE(fs::is_empty(dir_));
}

// Two reference renders (no GL): the same frame twice, and another time.
class Golden : public Scratch {
  protected:
    void SetUp() override {
        Scratch::SetUp();
        fs::create_directories(dir_ / "expected");
        fs::create_directories(dir_ / "actual");
        for (const char* time : {"0", "1"}) {
            Result r = run("reference " + source("configs/gold.json") + " --time " + time +
                           " --size 40x30 --threads 2 --out " +
                           (dir_ / ("t" + std::string(time) + ".png")).string());
            ASSERT_EQ(r.status, 0) << r.output;
        }
    }
    nlohmann::json summary(const fs::path& path) {
        std::ifstream in(path);
        return nlohmann::json::parse(in);
    }
};

TEST_F(Golden, CompareTwoPngsWithinAndBeyondTheLimits) {
    const std::string t0 = (dir_ / "t0.png").string(), t1 = (dir_ / "t1.png").string();
    fs::copy(t0, dir_ / "same.png");
    Result r = run("compare " + t0 + " " + (dir_ / "same.png").string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "same: pass  max 0  mean 0.0000  beyond 0 of 1200 pixels");
    r = run("compare " + t0 + " " + t1);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "t1: FAIL  max ");
    ASSERT_TRUE(fs::exists(dir_ / "diff" / "t1_diff.png"));
    nlohmann::json s = summary(dir_ / "diff" / "compare.json");
    EXPECT_EQ(s["within_limits"], false);
    EXPECT_EQ(s["images"][0]["status"], "fail");
    const int max_diff = s["images"][0]["max_diff"];
    EXPECT_GT(max_diff, 0);
    EXPECT_GT(s["images"][0]["mean_diff"].get<double>(), 0.0);
    EXPECT_GT(s["images"][0]["pixels_beyond"].get<int>(), 0);
    EXPECT_EQ(s["images"][0]["difference"], (dir_ / "diff" / "t1_diff.png").string());
    // The largest difference is within a --max-diff of itself; every pixel may
    // fail with --max-fraction 1. A pass removes the stale difference image.
    r = run("compare " + t0 + " " + t1 + " --max-diff " + std::to_string(max_diff));
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "diff" / "t1_diff.png"));
    r = run("compare " + t0 + " " + t1 + " --max-diff " + std::to_string(max_diff - 1));
    EXPECT_EQ(r.status, 1) << r.output;
    r = run("compare " + t0 + " " + t1 + " --max-fraction 1 --json " + (dir_ / "s.json").string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(summary(dir_ / "s.json")["limits"]["max_fraction"], 1.0);
}

TEST_F(Golden, CompareFoldersImageByImage) {
    fs::copy(dir_ / "t0.png", dir_ / "expected" / "a.png");
    fs::copy(dir_ / "t0.png", dir_ / "expected" / "b.png");
    fs::copy(dir_ / "t0.png", dir_ / "expected" / "gone.png");
    fs::copy(dir_ / "t0.png", dir_ / "actual" / "a.png");
    fs::copy(dir_ / "t1.png", dir_ / "actual" / "b.png");
    fs::copy(dir_ / "t1.png", dir_ / "actual" / "new.png");
    Result r = run("compare " + (dir_ / "expected").string() + " " + (dir_ / "actual").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "a: pass");
    EXPECT_CONTAINS(r.output, "b: FAIL");
    EXPECT_CONTAINS(r.output, "gone: missing");
    EXPECT_CONTAINS(r.output, "new: unexpected");
    EXPECT_CONTAINS(r.output, "4 images compared, 3 beyond the limits");
    EXPECT_TRUE(fs::exists(dir_ / "actual" / "diff" / "b_diff.png"));
    EXPECT_FALSE(fs::exists(dir_ / "actual" / "diff" / "a_diff.png"));
    nlohmann::json s = summary(dir_ / "actual" / "diff" / "compare.json");
    ASSERT_EQ(s["images"].size(), 4u);
    EXPECT_EQ(s["images"][2]["name"], "gone");
    EXPECT_EQ(s["images"][2]["status"], "missing");
    EXPECT_EQ(s["failing"], 3);
    // The difference images written into actual/diff are not images of the capture.
    fs::remove(dir_ / "expected" / "gone.png");
    fs::remove(dir_ / "actual" / "new.png");
    // An image that now fails without a difference image (its size changed) leaves
    // none of the earlier run's behind.
    Result small = run("reference " + source("configs/gold.json") +
                       " --size 20x15 --threads 2 --out " + (dir_ / "actual" / "b.png").string());
    ASSERT_EQ(small.status, 0) << small.output;
    r = run("compare " + (dir_ / "expected").string() + " " + (dir_ / "actual").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "sizes differ");
    EXPECT_FALSE(fs::exists(dir_ / "actual" / "diff" / "b_diff.png"));
    fs::copy(dir_ / "t0.png", dir_ / "actual" / "b.png", fs::copy_options::overwrite_existing);
    r = run("compare " + (dir_ / "expected").string() + " " + (dir_ / "actual").string());
    EXPECT_EQ(r.status, 0) << r.output;
}

TEST_F(Golden, CompareBadInputIsStatus2) {
    const std::string t0 = (dir_ / "t0.png").string();
    std::string not_png = write("broken.png", "not an image");
    Result r = run("compare " + t0 + " " + (dir_ / "none.png").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "none.png: no such file or folder");
    r = run("compare " + t0 + " " + not_png);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "cannot decode image");
    r = run("compare " + t0 + " " + (dir_ / "actual").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "compare two PNGs or two capture folders");
    r = run("compare " + (dir_ / "expected").string() + " " + (dir_ / "actual").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "no PNG in the expected folder");
    r = run("compare " + t0 + " " + t0 + " --max-diff 300");
    EXPECT_EQ(r.status, 2) << r.output;
    r = run("compare " + t0 + " " + t0 + " --max-fraction 2");
    EXPECT_EQ(r.status, 2) << r.output;
    r = run("compare " + t0);
    EXPECT_EQ(r.status, 2) << r.output;
}

TEST_F(Scratch, MergeReportsRefusesPartsThatDoNotMakeAWhole) {
    std::string a = write("a.json", R"({"frames_total": 3, "frames": [{"index": 0}]})");
    std::string b = write("b.json", R"({"frames_total": 3, "frames": [{"index": 2}]})");
    std::string out = (dir_ / "m.json").string();
    Result r = run("merge-reports " + a + " " + b + " --out " + out);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "frame 1 of 3 in no report");
    EXPECT_FALSE(fs::exists(out));
    r = run("merge-reports " + write("bad.json", "{") + " --out " + out);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "bad.json: not valid JSON");
    r = run("merge-reports " + a);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "--out");
}

// ---- content users bring (issue 21) ----

// Broken UVs (every vt 0 or 0.1, as in a public knot model): one warning for the mesh,
// with how many triangles and what it means for a normal map.
TEST(Check, WarnsOfUVsWithoutAreaOnceWithTheCount) {
    Result r = run("check " + data("content/knot.json"));
    EXPECT_EQ(r.status, 0) << r.output;
    const std::string text = data("content/knot.obj") +
                             ": 896 of 1024 triangles have no UV area; tangents derived from "
                             "normals; a normal map on it will not line up";
    EXPECT_CONTAINS(r.output, "warning: " + text);
    EXPECT_EQ(r.output.find(text), r.output.rfind(text)) << "once:\n" << r.output;
}

// Colours on some vertices only: the others are white, and check says so at the line
// of the first without one.
TEST(Check, WarnsOfVerticesWithoutAColour) {
    Result r = run("check " + data("content/partial_colors.json"));
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "warning: " + data("content/partial_colors.obj") +
                                  ":4: 2 of 4 vertices have no colour (the first, vertex 3, "
                                  "here) where the others have one; they are white");
}

// A NaN in a colour refuses the model as one in a position does, saying it is the
// colour (before: "has a coordinate that is not a finite number at line 4 (nan)").
TEST(Check, ANonFiniteColourIsAnErrorNamingTheVertexAndLine) {
    Result r = run("check " + data("content/nan_color.json"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, data("content/nan_color.obj") +
                                  ":4: vertex 3 has a colour that is not a finite number (nan)");
    EXPECT_EQ(r.output.find("coordinate"), std::string::npos) << r.output;
}

TEST(Schema, PrintsTheCommittedSchemas) {
    for (const char* kind : {"scene", "capture"}) {
        Result r = run(std::string("schema ") + kind + " 2>/dev/null");
        EXPECT_EQ(r.status, 0) << r.output;
        std::ifstream in(source(std::string("configs/schema/") + kind + ".schema.json"));
        std::string committed((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
        EXPECT_EQ(r.output, committed) << kind;
    }
}

TEST(Schema, UnknownKindSuggestsTheClosest) {
    Result r = run("schema scen");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "unknown schema \"scen\"; did you mean \"scene\"?");
    EXPECT_EQ(run("schema").status, 2);
}

} // namespace
} // namespace lanterne::cli_test

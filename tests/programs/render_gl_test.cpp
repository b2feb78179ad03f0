// The `lanterne` commands that render (in a hidden window): capture, bench, the
// missing-extension and bad-program paths, and play's reload on change.
#include "support/cli.h"

#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <nlohmann/json.hpp>

#include <set>
#include <signal.h>
#include <thread>
#include <unistd.h>

namespace lanterne::cli_test {
namespace {

TEST_F(Scratch, CaptureWritesFramesAndAReport) {
    Result r = run("capture " + source("configs/tutorial.json") + " --script " +
                   source("configs/captures/tutorial.json") + " --size 96x64 --out " +
                   (dir_ / "frames").string() + " --report " + (dir_ / "report.json").string());
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* name : {"start.png", "mid.png", "late.png"})
        EXPECT_TRUE(fs::exists(dir_ / "frames" / name)) << name;
    std::ifstream in(dir_ / "report.json");
    std::string report((std::istreambuf_iterator<char>(in)), {});
    for (const char* key :
         {"\"renderer\"", "\"gl_version\"", "\"gpu_ms\"", "\"cpu_ms\"", "\"passes\": 3",
          "\"draws\"", "\"triangles\"", "\"native_instructions\"", "\"time\": 2.5"})
        EXPECT_CONTAINS(report, key);
    for (const auto& entry : fs::recursive_directory_iterator(dir_))
        EXPECT_NE(entry.path().extension(), ".tmp") << "left a temporary file: " << entry.path();
}

TEST_F(Scratch, CaptureAgainstTheReferenceReportsTheError) {
    std::string report_path = (dir_ / "report.json").string();
    Result r =
        run("capture " + source("configs/gold.json") + " --time 1 --size 96x64 --quality precise" +
            " --reference --out " + dir_.string() + " --report " + report_path);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir_ / "frame_0000_error.png"));
    std::ifstream in(report_path);
    std::string report((std::istreambuf_iterator<char>(in)), {});
    for (const char* key :
         {"\"error\"", "\"rmse\"", "\"psnr\"", "\"max_abs\"", "\"p99\"", "\"excluded_pixels\"",
          "\"excluded_reason\"", "\"nan_count\": 0", "\"inf_count\": 0",
          "\"reference_nan_count\": 0", "\"reference_inf_count\": 0", "\"valid\": true",
          "\"invalid_reason\": null", "\"black_mismatch_pixels\": 0", "\"black_mismatch_rule\"",
          "\"compared_pixels\"", "\"quality\": \"precise\"", "without mipmaps"})
        EXPECT_CONTAINS(report, key);
    EXPECT_CONTAINS(r.output, "0 black mismatches");
}

// Issue 21: --antialias on capture: the frame multisampled, the report saying so, the
// reference supersampled at the GL's positions and the silhouettes compared.
TEST_F(Scratch, CaptureAntialiasesAndComparesTheSilhouettes) {
    const std::string report_path = (dir_ / "report.json").string();
    Result r = run("capture " + source("configs/tutorial.json") +
                   " --time 0.5 --size 64x48 --antialias 4 --reference --out " + dir_.string() +
                   " --report " + report_path);
    ASSERT_EQ(r.status, 0) << r.output;
    std::ifstream in(report_path);
    std::string report((std::istreambuf_iterator<char>(in)), {});
    EXPECT_CONTAINS(report, "\"antialias\": 4");
    EXPECT_CONTAINS(r.output, "(0 silhouette and ");
    Result one = run("capture " + source("configs/tutorial.json") +
                     " --time 0.5 --size 64x48 --reference --out " + (dir_ / "one").string());
    ASSERT_EQ(one.status, 0) << one.output;
    EXPECT_EQ(one.output.find("(0 silhouette and "), std::string::npos) << one.output;
    Result bad = run("capture " + source("configs/tutorial.json") + " --antialias 3 --out " +
                     (dir_ / "bad").string());
    EXPECT_EQ(bad.status, 2) << bad.output;
    EXPECT_CONTAINS(bad.output, "--antialias: expected 1, 2, 4 or 8 samples per pixel, got \"3\"");
}

// A light pass that computes 1/0 and inf - inf: the 8-bit frame shows white and
// black, the float render Inf and NaN. (A light's power can no longer overflow:
// the loader refuses it, so a custom program is the way to get there.)
class NanScene : public Scratch {
  protected:
    // `color`: the scene's "color" object; a tone curve or sRGB output sends the float
    // render through the resolve program, whose clamps must not hide the NaN.
    std::string nan_scene(const std::string& color = "{}") {
        fs::copy(source("configs/programs/tutorial_light.vp"), dir_ / "light.vp",
                 fs::copy_options::overwrite_existing);
        write("nan.fp", "!!ARBfp1.0\n"
                        "TEMP value;\n"
                        "RCP value.x, {0, 0, 0, 0}.x;\n"
                        "SUB value.y, value.x, value.x;\n"
                        "MOV result.color.xyz, value.yxyy;\n"
                        "MOV result.color.w, 1;\n"
                        "END\n");
        return write("nan.json", R"({"color": )" + color + R"(,
          "camera": {"position": [0, 2, 3], "target": [0, 0, 0]},
          "materials": {"nan": {"program": {"vertex": "light.vp", "fragment": "nan.fp"}}},
          "objects": [{"mesh": ")" + source("content/models/cube.obj") +
                                     R"(", "material": "nan", "scale": [4, 0.1, 4]}],
          "lights": [{"position": [0, 1, 0], "radius": 4}]})");
    }
};

TEST_F(NanScene, CaptureFailsOnANanFrameWithoutAScore) {
    std::string scene = nan_scene();
    std::string report_path = (dir_ / "report.json").string();
    Result r = run("capture " + scene + " --size 48x32 --reference --out " + dir_.string() +
                   " --report " + report_path);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "invalid comparison with the reference: the frame has");
    EXPECT_CONTAINS(r.output, "NaN");
    // Everything else is still written, the figures as null.
    EXPECT_TRUE(fs::exists(dir_ / "frame_0000.png"));
    EXPECT_TRUE(fs::exists(dir_ / "frame_0000_error.png"));
    std::ifstream in(report_path);
    std::string report((std::istreambuf_iterator<char>(in)), {});
    for (const char* key :
         {"\"valid\": false", "\"rmse\": null", "\"psnr\": null", "\"max_abs\": null",
          "\"p99\": null", "\"invalid_reason\": \"the frame has"})
        EXPECT_CONTAINS(report, key);
    EXPECT_EQ(report.find("\"nan_count\": 0,"), std::string::npos) << report;
}

TEST_F(NanScene, ANanFrameIsInvalidThroughEveryColorPipeline) {
    for (const char* color : {R"({"output": "srgb"})", R"({"tone": "reinhard"})",
                              R"({"tone": "aces", "output": "srgb", "exposure_ev": 1})"}) {
        Result r = run("capture " + nan_scene(color) + " --size 48x32 --reference --out " +
                       dir_.string() + " --report " + (dir_ / "report.json").string());
        EXPECT_EQ(r.status, 1) << color << "\n" << r.output;
        EXPECT_CONTAINS(r.output, "NaN");
    }
}

TEST_F(NanScene, BenchMarksANanFrameInvalid) {
    std::string json = (dir_ / "bench.json").string();
    Result r = run("bench " + nan_scene() +
                   " --size 48x32 --frames 1 --warmup 0 --error-frames 1 --json " + json);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "invalid comparison with the reference at t=");
    EXPECT_CONTAINS(r.output, "invalid");
    std::ifstream in(json);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_CONTAINS(text, "\"valid\": false");
    EXPECT_CONTAINS(text, "\"psnr\": null");
    EXPECT_EQ(text.find("\"valid\": true"), std::string::npos) << text;
}

TEST_F(Scratch, MissingExtensionIsNamedWithStatus3) {
    // Mesa can hide an extension from the application (of those the pipeline needs,
    // llvmpipe lets only this one be hidden; listing all of them is a GL test).
    Result r = run("capture " + source("configs/tutorial.json") + " --out " + dir_.string(),
                   "MESA_EXTENSION_OVERRIDE=-GL_ARB_fragment_program");
    EXPECT_EQ(r.status, 3) << r.output;
    EXPECT_CONTAINS(r.output, "lacks what the pipeline needs:\n  GL_ARB_fragment_program\n");
}

TEST_F(Scratch, BrokenProgramIsReportedWithLineAndColumn) {
    Result r = run("capture " + data("gl/broken_program.json") + " --out " + dir_.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "broken.fp:5:");
    EXPECT_CONTAINS(r.output, "MOVE result.color, color;");
}

TEST_F(Scratch, BenchPrintsEveryTierWithTimeAndError) {
    std::string json = (dir_ / "bench.json").string(), chart = (dir_ / "bench.svg").string();
    Result r = run("bench " + source("configs/tutorial.json") +
                   " --size 64x48 --frames 2 --warmup 0 --error-frames 1 --json " + json +
                   " --chart " + chart);
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* column :
         {"tier", "attenuation", "gpu ms", "wall ms", "rmse", "psnr dB", "max", "p99", "shadow px"})
        EXPECT_CONTAINS(r.output, column);
    for (const char* row :
         {"fast ", "tutorial           16", "tutorial          128", "precise      analytic"})
        EXPECT_CONTAINS(r.output, row);
    // Issue 21: multisampling's row among the tiers, its columns where theirs are; the
    // default tier's since issue 22.
    EXPECT_CONTAINS(r.output, "\nfast aa4     analytic ");
    // One row a sample count: llvmpipe gives 4 samples for 2, and that row came twice.
    EXPECT_EQ(r.output.find("\nfast aa4"), r.output.rfind("\nfast aa4")) << r.output;
    std::ifstream in(json);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_CONTAINS(r.output, "black     ");
    for (const char* key :
         {"\"rows\"", "\"tier\"", "\"attenuation_size\"", "\"gpu_ms\"", "\"wall_ms\"", "\"rmse\"",
          "\"psnr\"", "\"max_abs\"", "\"p99\"", "\"valid\": true", "\"black_mismatch_pixels\""})
        EXPECT_CONTAINS(text, key);
    std::ifstream svg(chart);
    std::string drawing((std::istreambuf_iterator<char>(svg)), {});
    EXPECT_CONTAINS(drawing, "<svg");
    EXPECT_CONTAINS(drawing, "Pareto front");
}

// The table says what its error is measured on (the output's values: linear RGB, or
// sRGB-encoded for "output": "srgb"), and on a software rasterizer that gpu ms is no
// GPU's time (Xvfb's Mesa is llvmpipe, so there the note is expected).
TEST_F(Scratch, BenchSaysTheErrorSpaceAndASoftwareRenderer) {
    const std::string json = (dir_ / "bench.json").string();
    Result r = run("bench " + source("configs/gold.json") +
                   " --size 32x24 --frames 1 --warmup 0 --error-frames 1 --json " + json);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "error     on [0,1] linear RGB values of the output");
    nlohmann::json report = nlohmann::json::parse(std::ifstream(json));
    EXPECT_EQ(report["error_space"], "linear");
    const std::string renderer = report["renderer"];
    const bool software = renderer.find("llvmpipe") != std::string::npos ||
                          renderer.find("softpipe") != std::string::npos;
    EXPECT_EQ(report["software_renderer"], software) << renderer;
    EXPECT_EQ(r.output.find("the renderer is a software rasterizer") != std::string::npos, software)
        << r.output;
    const std::string scene = write("srgb.json", R"({"color": {"output": "srgb"},
        "objects": [{"mesh": ")" + source("content/models/cube.obj") +
                                                     R"("}]})");
    r = run("bench " + scene + " --size 32x24 --frames 1 --warmup 0 --error-frames 1");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "error     on [0,1] sRGB-encoded values of the output");
}

nlohmann::json read_json(const fs::path& path);

// --keep-reference keeps the reference image beside the frame; the report names the
// version, the script and each frame's camera as rendered.
TEST_F(Scratch, CaptureKeepsTheReferenceAndReportsCameraScriptAndVersion) {
    const std::string script = write("script.json", R"({"size": [32, 24], "frames": [
        {"time": 0, "name": "a"},
        {"time": 0, "name": "b", "camera": {"position": [0, 3, 4], "target": [0, 0, 0],
                                            "fov_y_deg": 50, "near": 0.5, "far": 40}}]})");
    const std::string report_path = (dir_ / "r.json").string();
    Result r = run("capture " + source("configs/gold.json") + " --script " + script +
                   " --reference --keep-reference --out " + (dir_ / "out").string() + " --report " +
                   report_path);
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* name : {"a", "b"}) {
        EXPECT_TRUE(fs::exists(dir_ / "out" / (std::string(name) + "_reference.png"))) << name;
        EXPECT_TRUE(fs::exists(dir_ / "out" / (std::string(name) + "_error.png"))) << name;
    }
    nlohmann::json report = read_json(report_path);
    EXPECT_EQ(report["script"], script);
    const std::string version = report["lanterne_version"];
    EXPECT_FALSE(version.empty());
    EXPECT_CONTAINS(run("--version").output, version);
    ASSERT_EQ(report["frames"].size(), 2u);
    const nlohmann::json& camera = report["frames"][1]["camera"];
    EXPECT_EQ(camera["position"], nlohmann::json({0.0, 3.0, 4.0})) << camera;
    EXPECT_EQ(camera["target"], nlohmann::json({0.0, 0.0, 0.0})) << camera;
    EXPECT_EQ(camera["fov_y_deg"], 50.0) << camera;
    EXPECT_EQ(camera["near"], 0.5) << camera;
    EXPECT_EQ(camera["far"], 40.0) << camera;
    for (const char* key : {"position", "target", "up", "fov_y_deg", "near", "far"})
        EXPECT_TRUE(report["frames"][0]["camera"].contains(key)) << key;
    EXPECT_EQ(report["frames"][0]["reference_image"], (dir_ / "out" / "a_reference.png").string());
}

TEST_F(Scratch, BenchModesTimesTheEconomyAndTheNaivePipelineInEachMipmapSetting) {
    std::string json = (dir_ / "bench.json").string();
    Result r = run("bench " + source("configs/quad.json") +
                   " --modes --size 64x48 --frames 3 --warmup 0 --error-frames 1 --json " + json);
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* row : {"economy     auto", "economy       on", "economy      off",
                            "naive         on", "naive        off"})
        EXPECT_CONTAINS(r.output, row);
    EXPECT_CONTAINS(r.output, "x naive");
    nlohmann::json report = nlohmann::json::parse(std::ifstream(json));
    ASSERT_EQ(report["rows"].size(), 5u);
    for (const nlohmann::json& row : report["rows"]) {
        EXPECT_TRUE(row.contains("wall_vs_naive"));
        EXPECT_EQ(row["valid"], true);
    }
    // The tutorial's pipeline is the base of the ratio: its own is 1 in every frame.
    EXPECT_EQ(report["rows"][4]["mode"], "naive");
    EXPECT_EQ(report["rows"][4]["mipmaps"], "off");
    EXPECT_EQ(report["rows"][4]["wall_vs_naive"], 1.0);
    Result both = run("bench --modes --scale");
    EXPECT_EQ(both.status, 2) << both.output;
}

TEST_F(Scratch, MipmapsOptionReachesTheRenderer) {
    std::string report_path = (dir_ / "report.json").string();
    Result r = run("capture " + source("configs/quad.json") + " --size 64x48 --mipmaps off --out " +
                   dir_.string() + " --report " + report_path);
    ASSERT_EQ(r.status, 0) << r.output;
    nlohmann::json report = nlohmann::json::parse(std::ifstream(report_path));
    EXPECT_CONTAINS(report["texture_filtering"].get<std::string>(), "--mipmaps off");
    Result bad = run("capture " + source("configs/quad.json") + " --mipmaps trilinear --out " +
                     dir_.string());
    EXPECT_EQ(bad.status, 2) << bad.output;
    EXPECT_CONTAINS(bad.output, "--mipmaps: expected auto, on or off, got \"trilinear\"");
    Result play = run("play " + source("configs/quad.json") + " --mipmaps sometimes");
    EXPECT_EQ(play.status, 2) << play.output;
}

TEST_F(Scratch, LightVolumesOptionReachesTheRenderer) {
    for (const char* mode : {"on", "off"}) {
        SCOPED_TRACE(mode);
        std::string report_path = (dir_ / (std::string(mode) + ".json")).string();
        Result r =
            run("capture " + source("configs/tutorial.json") + " --size 160x120 --light-volumes " +
                mode + " --out " + dir_.string() + " --report " + report_path);
        ASSERT_EQ(r.status, 0) << r.output;
        nlohmann::json report = nlohmann::json::parse(std::ifstream(report_path));
        int drawn = 0, with_volume = 0;
        for (const auto& light : report["frames"][0]["lights"]) {
            drawn += !light["skipped"].get<bool>();
            with_volume += light["light_volume"].get<bool>();
        }
        EXPECT_GT(drawn, 0);
        EXPECT_EQ(with_volume, std::string(mode) == "on" ? drawn : 0);
    }
    for (const char* command : {"capture", "bench", "play"}) {
        const std::string out = std::string(command) == "capture" ? " --out " + dir_.string() : "";
        Result bad = run(std::string(command) + " " + source("configs/tutorial.json") +
                         " --light-volumes sometimes" + out);
        EXPECT_EQ(bad.status, 2) << command << ": " << bad.output;
        EXPECT_CONTAINS(bad.output, "--light-volumes: expected auto, on or off");
    }
}

// --reversed-depth off on a camera whose far / near 24 bits cannot separate: the load
// says what to set; auto lays reversed depth and says nothing.
TEST_F(Scratch, ReversedDepthOptionReachesTheRenderer) {
    const std::string scene = data("stability/deep_range.json");
    Result off =
        run("capture " + scene + " --size 32x24 --reversed-depth off --out " + dir_.string());
    EXPECT_EQ(off.status, 0) << off.output;
    EXPECT_CONTAINS(off.output, "/camera/near: far / near is 1e+15");
    Result automatic = run("capture " + scene + " --size 32x24 --out " + dir_.string());
    EXPECT_EQ(automatic.status, 0) << automatic.output;
    EXPECT_EQ(automatic.output.find("far / near"), std::string::npos) << automatic.output;
    for (const char* command : {"capture", "bench", "play"}) {
        const std::string out = std::string(command) == "capture" ? " --out " + dir_.string() : "";
        Result bad = run(std::string(command) + " " + source("configs/tutorial.json") +
                         " --reversed-depth sometimes" + out);
        EXPECT_EQ(bad.status, 2) << command << ": " << bad.output;
        EXPECT_CONTAINS(bad.output, "--reversed-depth: expected auto, on or off");
    }
}

std::set<std::string> keys_of(const nlohmann::json& object) {
    std::set<std::string> keys;
    for (const auto& item : object.items())
        keys.insert(item.key());
    return keys;
}

std::vector<std::string> temporaries_in(const fs::path& dir) {
    std::vector<std::string> found;
    for (const auto& entry : fs::recursive_directory_iterator(dir))
        if (entry.path().filename().string().find(".tmp") != std::string::npos)
            found.push_back(entry.path().string());
    return found;
}

TEST_F(Scratch, CaptureReportHasEveryKeyOfEachFrameAndLight) {
    std::string report_path = (dir_ / "report.json").string();
    Result r = run("capture " + source("configs/tutorial.json") +
                   " --time 0.5 --size 64x48 --reference --out " + dir_.string() + " --report " +
                   report_path);
    ASSERT_EQ(r.status, 0) << r.output;
    std::ifstream in(report_path);
    nlohmann::json report = nlohmann::json::parse(in);
    EXPECT_EQ(keys_of(report),
              (std::set<std::string>{"scene", "renderer", "gl_version", "gl_context", "size",
                                     "quality", "economy", "antialias", "attenuation_size",
                                     "texture_filtering", "frames", "programs", "frames_total",
                                     "lanterne_version", "script"}));
    ASSERT_EQ(report["frames"].size(), 1u);
    const nlohmann::json& frame = report["frames"][0];
    std::set<std::string> frame_keys = keys_of(frame);
    EXPECT_EQ(frame_keys.erase("shadow_overflows"), 1u); // deep shadows (issue 19)
    EXPECT_EQ(frame_keys, (std::set<std::string>{"index",
                                                 "file",
                                                 "name",
                                                 "time",
                                                 "gpu_ms",
                                                 "cpu_ms",
                                                 "passes",
                                                 "draws",
                                                 "triangles",
                                                 "fragments_shaded",
                                                 "fragments_useful",
                                                 "lights",
                                                 "error",
                                                 "nan_count",
                                                 "inf_count",
                                                 "reference_nan_count",
                                                 "reference_inf_count",
                                                 "reference_seconds",
                                                 "heat_map",
                                                 "camera"}));
    EXPECT_EQ(frame["name"], "frame_0000");
    EXPECT_EQ(frame["time"], 0.5);
    EXPECT_EQ(frame["passes"], 3);
    EXPECT_EQ(frame["heat_map"], (dir_ / "frame_0000_error.png").string());
    EXPECT_EQ(keys_of(frame["error"]),
              (std::set<std::string>{"valid", "invalid_reason", "rmse", "psnr", "max_abs", "p99",
                                     "compared_pixels", "excluded_pixels", "shadow_boundary_pixels",
                                     "excluded_reason", "black_mismatch_pixels",
                                     "black_mismatch_rule", "space"}));
    EXPECT_EQ(frame["error"]["space"], "linear output");
    EXPECT_GT(frame["error"]["psnr"].get<double>(), 30.0);
    ASSERT_EQ(frame["lights"].size(), 2u);
    EXPECT_EQ(
        keys_of(frame["lights"][0]),
        (std::set<std::string>{"name", "skipped", "skip_reason", "draws", "triangles",
                               "fragments_shaded", "fragments_useful", "scissor", "light_volume",
                               "shadow_volumes", "depth_fail_volumes", "shadow_triangles",
                               "stencil_fragments", "shadow_folds", "shadow_overflows"}));
    EXPECT_EQ(keys_of(report["programs"][0]),
              (std::set<std::string>{"name", "features", "target", "native_instructions"}));
}

nlohmann::json read_json(const fs::path& path);

// A frame's entry lists 16 lights and sums the rest (issue 20: every light in full cost
// 484 bytes of file and 3.4 KB of memory per light per frame); all on request.
TEST_F(Scratch, CaptureReportListsSixteenLightsAndSumsTheRest) {
    std::string lights;
    for (int k = 0; k < 20; ++k)
        lights += std::string(k ? ", " : "") + "{\"position\": [" + std::to_string(k % 5 - 2) +
                  ", 2, " + std::to_string(k / 5 - 2) + "], \"radius\": 3}";
    const std::string scene =
        write("lights.json", R"({"objects": [{"mesh": ")" + source("content/models/cube.obj") +
                                 R"(", "scale": [6, 0.1, 6]}], "lights": [)" + lights + "]}");
    const std::string report_path = (dir_ / "report.json").string();
    const std::string capture =
        "capture " + scene + " --size 32x24 --out " + dir_.string() + " --report " + report_path;
    Result r = run(capture);
    ASSERT_EQ(r.status, 0) << r.output;
    nlohmann::json frame = read_json(report_path)["frames"][0];
    EXPECT_EQ(frame["lights"].size(), 16u);
    EXPECT_EQ(frame["lights"][15]["name"], "light15");
    EXPECT_EQ(frame["lights_not_listed"]["count"], 4);
    r = run(capture + " --report-lights all");
    ASSERT_EQ(r.status, 0) << r.output;
    frame = read_json(report_path)["frames"][0];
    EXPECT_EQ(frame["lights"].size(), 20u);
    EXPECT_FALSE(frame.contains("lights_not_listed"));
}

TEST_F(Scratch, ReportThatCannotBeWrittenLeavesNoTemporary) {
    // A directory where the report should go: found before any frame is rendered.
    fs::create_directories(dir_ / "report.json" / "inside");
    Result r = run("capture " + source("configs/gold.json") + " --size 32x24 --out " +
                   dir_.string() + " --report " + (dir_ / "report.json").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "lanterne capture: cannot write " + (dir_ / "report.json").string());
    EXPECT_FALSE(fs::exists(dir_ / "frame_0000.png")) << "rendered before the report was checked";
    r = run("bench " + source("configs/gold.json") +
            " --size 32x24 --frames 1 --warmup 0 --error-frames 0 --json " +
            (dir_ / "report.json").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "lanterne bench: cannot write " + (dir_ / "report.json").string());
    EXPECT_TRUE(fs::is_directory(dir_ / "report.json" / "inside"));
    EXPECT_EQ(temporaries_in(dir_), std::vector<std::string>{});
}

// `--report /dev/null` discards the report: the device is written in place, never
// replaced by a regular file (as root, a rename would). A copy of the device is
// used, so that a fault cannot replace the system's.
TEST_F(Scratch, AReportToADeviceLeavesTheDevice) {
    const fs::path null_copy = dir_ / "null";
    if (::mknod(null_copy.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0)
        GTEST_SKIP() << "cannot make a device node here (not root)";
    Result r = run("capture " + source("configs/gold.json") + " --size 32x24 --out " +
                   dir_.string() + " --report " + null_copy.string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::is_character_file(null_copy));
    EXPECT_TRUE(fs::exists(dir_ / "frame_0000.png"));
}

TEST_F(Scratch, BenchChartOfAnyFileNameIsValidXml) {
    std::string scene =
        write("R&D <test>.json", R"({"objects": [{"mesh": ")" + source("content/models/cube.obj") +
                                     R"("}], "lights": [{"position": [0, 1, 2]}]})");
    std::string chart = (dir_ / "chart.svg").string();
    Result r = run("bench '" + scene +
                   "' --size 32x24 --frames 1 --warmup 0 --error-frames 1 --chart " + chart);
    ASSERT_EQ(r.status, 0) << r.output;
    Result xml = run_command("python3 -c 'import sys, xml.etree.ElementTree as E; "
                             "print(E.parse(sys.argv[1]).getroot()[1].text)' " +
                             chart);
    EXPECT_EQ(xml.status, 0) << xml.output;
    EXPECT_CONTAINS(xml.output, "R&D <test>.json");
}

// An installed binary (<prefix>/bin) finds its default scene and the hall's
// content in <prefix>/share/lanterne, run from a folder without configs/.
TEST_F(Scratch, InstalledBinaryFindsItsSceneAndContent) {
    fs::path prefix = dir_ / "prefix", share = prefix / "share" / "lanterne";
    fs::create_directories(prefix / "bin");
    fs::create_directories(share);
    fs::copy_file(LANTERNE_BINARY, prefix / "bin" / "lanterne");
    fs::copy(source("configs"), share / "configs", fs::copy_options::recursive);
    fs::copy(source("content"), share / "content", fs::copy_options::recursive);
    fs::create_directories(dir_ / "elsewhere");
    std::string binary =
        "cd " + (dir_ / "elsewhere").string() + " && " + (prefix / "bin" / "lanterne").string();
    Result r = run_command(binary + " bench --size 32x24 --frames 1 --warmup 0 --error-frames 0");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "scene     " + (share / "configs" / "tutorial.json").string());
    r = run_command(binary + " bench --scale --objects 3 --relief 0 --lights 1 --frames 1 "
                             "--warmup 0 --size 32x24");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "generated hall: 8 objects (3 on the grid)");
}

// A binary built outside the source tree (cmake -B /elsewhere) has neither the
// tree nor an installed layout beside it, and runs from a folder without them:
// it finds the hall's content and its default scene in the tree it was built from.
TEST_F(Scratch, BinaryBuiltOutsideTheTreeFindsItsSourceTree) {
    fs::create_directories(dir_ / "build");
    fs::copy_file(LANTERNE_BINARY, dir_ / "build" / "lanterne");
    fs::create_directories(dir_ / "elsewhere");
    std::string binary =
        "cd " + (dir_ / "elsewhere").string() + " && " + (dir_ / "build" / "lanterne").string();
    Result r = run_command(binary + " bench --scale --objects 3 --relief 0 --lights 1 --frames 1 "
                                    "--warmup 0 --size 32x24");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "generated hall: 8 objects (3 on the grid)");
    r = run_command(binary + " bench --size 32x24 --frames 1 --warmup 0 --error-frames 0");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "scene     " + source("configs/tutorial.json"));
}

// Reads `file` until it contains `text` `count` times, or `seconds` pass.
bool wait_for(const fs::path& file, const std::string& text, int count, double seconds) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < deadline) {
        std::ifstream in(file);
        std::string log((std::istreambuf_iterator<char>(in)), {});
        int found = 0;
        for (std::size_t at = log.find(text); at != std::string::npos; at = log.find(text, at + 1))
            ++found;
        if (found >= count)
            return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
}

TEST_F(Scratch, PlayReloadsOnChangeAndKeepsTheLastGoodScene) {
    fs::copy(source("configs"), dir_ / "configs", fs::copy_options::recursive);
    fs::copy(source("content"), dir_ / "content", fs::copy_options::recursive);
    fs::path scene = dir_ / "configs" / "tutorial.json", log = dir_ / "play.log";
    std::ifstream in(scene);
    std::string good((std::istreambuf_iterator<char>(in)), {});
    in.close();
    // The player runs in the background; each edit waits until it saw the last one,
    // so the test holds however slow the machine (sanitizers, llvmpipe).
    std::string command = "sh -c '" + std::string(LANTERNE_BINARY) + " play " + scene.string() +
                          " --size 160x120 > " + log.string() + " 2>&1 & echo $! > " +
                          (dir_ / "pid").string() + "; wait $!; echo $? > " +
                          (dir_ / "status").string() + "'";
    std::thread player([&] { EXPECT_EQ(std::system(command.c_str()), 0); });
    std::string loaded = "loaded " + scene.string();
    bool first = wait_for(log, loaded, 1, 120);
    if (first) {
        std::ofstream(scene) << R"({"lights": [{"radius": -1}]})";
        EXPECT_TRUE(wait_for(log, "scene not reloaded", 1, 60));
        std::ofstream(scene) << good;
        EXPECT_TRUE(wait_for(log, loaded, 2, 60)) << "reloaded once the file was fixed";
    }
    std::ifstream pid_file(dir_ / "pid");
    std::string pid;
    pid_file >> pid;
    std::system(("kill -TERM " + pid + " 2>/dev/null").c_str());
    player.join();
    std::ifstream status_file(dir_ / "status");
    int status = -1;
    status_file >> status;
    std::ifstream log_in(log);
    std::string output((std::istreambuf_iterator<char>(log_in)), {});
    ASSERT_TRUE(first) << output;
    EXPECT_EQ(status, 0) << "a polite kill ends play cleanly\n" << output;
    EXPECT_CONTAINS(output, "/lights/0/radius: must be a positive number, got -1");
}

// `lanterne play` in the background, its output in dir/play.log, ended by stop().
struct BackgroundPlayer {
    fs::path dir, log;
    std::thread thread;
    BackgroundPlayer(const fs::path& directory, const std::string& arguments)
        : dir(directory), log(directory / "play.log") {
        std::string command = "sh -c 'cd " + dir.string() + " && " + LANTERNE_BINARY + " play " +
                              arguments + " --size 160x120 > " + log.string() +
                              " 2>&1 & echo $! > " + (dir / "pid").string() +
                              "; wait $!; echo $? > " + (dir / "status").string() + "'";
        thread = std::thread([command] { EXPECT_EQ(std::system(command.c_str()), 0); });
    }
    // Ends the player; its exit status.
    int stop() {
        std::ifstream pid_file(dir / "pid");
        std::string pid;
        pid_file >> pid;
        std::system(("kill -TERM " + pid + " 2>/dev/null").c_str());
        thread.join();
        std::ifstream status_file(dir / "status");
        int status = -1;
        status_file >> status;
        return status;
    }
    std::string output() const {
        std::ifstream in(log);
        return std::string((std::istreambuf_iterator<char>(in)), {});
    }
};

const char* triangle_obj = "mtllib looks.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";

TEST_F(Scratch, PlayOpensABrokenSceneAndLoadsItOnceFixed) {
    write("tri.obj", triangle_obj);
    write("looks.mtl", "newmtl red\nKd 1 0 0\n");
    const std::string scene =
        write("scene.json", R"({"objects": [{"mesh": "tri.obj"}], "lights": [{"radius": -1}]})");
    BackgroundPlayer player(dir_, scene);
    bool waiting = wait_for(player.log, "scene not loaded, waiting for a fix", 1, 120);
    if (waiting)
        write("scene.json", R"({"objects": [{"mesh": "tri.obj"}]})");
    bool loaded = waiting && wait_for(player.log, "loaded " + scene, 1, 60);
    int status = player.stop();
    ASSERT_TRUE(waiting) << player.output();
    EXPECT_TRUE(loaded) << player.output();
    EXPECT_EQ(status, 0) << player.output();
    EXPECT_CONTAINS(player.output(), "/lights/0/radius: must be a positive number, got -1");
}

TEST_F(Scratch, PlayReloadsWhenTheMtlFileTheObjNamesChanges) {
    // Named unlike the mesh: the player must take it from the mtllib line.
    write("tri.obj", triangle_obj);
    write("looks.mtl", "newmtl red\nKd 1 0 0\n");
    const std::string scene = write("scene.json", R"({"objects": [{"mesh": "tri.obj"}]})");
    BackgroundPlayer player(dir_, scene);
    const std::string loaded = "loaded " + scene;
    bool first = wait_for(player.log, loaded, 1, 120);
    if (first)
        write("looks.mtl", "newmtl red\nKd 0 1 0\n");
    bool again = first && wait_for(player.log, loaded, 2, 60);
    int status = player.stop();
    ASSERT_TRUE(first) << player.output();
    EXPECT_TRUE(again) << "reloaded after the MTL edit\n" << player.output();
    EXPECT_EQ(status, 0) << player.output();
}

TEST_F(Scratch, PlayScreenshotsNeverOverwriteOneAnother) {
    // Three frames in a row, well within one second: names to the second would collide.
    Result r =
        run_command("cd " + dir_.string() + " && " + LANTERNE_BINARY + " play " +
                    source("configs/gold.json") + " --size 64x48 --seconds 3 --screenshots 3");
    EXPECT_EQ(r.status, 0) << r.output;
    int screenshots = 0;
    for (const auto& entry : fs::directory_iterator(dir_))
        screenshots += entry.path().extension() == ".png";
    EXPECT_EQ(screenshots, 3) << r.output;
}

nlohmann::json read_json(const fs::path& path);

// ---- deep shadows (issue 19) ----

// A 1 x 1 m box, 0.5 mm thick, its bottom at `y`: 8 corners and 6 quads wound out.
void add_plate(std::string& obj, int& vertices, double y, double half = 0.5,
               double thickness = 0.0005) {
    for (int c = 0; c < 8; ++c)
        obj += "v " + std::to_string(c & 1 ? half : -half) + " " +
               std::to_string(c & 2 ? y + thickness : y) + " " +
               std::to_string(c & 4 ? half : -half) + "\n";
    const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& q : quads)
        obj += "f " + std::to_string(vertices + q[0] + 1) + " " +
               std::to_string(vertices + q[1] + 1) + " " + std::to_string(vertices + q[2] + 1) +
               " " + std::to_string(vertices + q[3] + 1) + "\n";
    vertices += 8;
}

// A floor, `caster_obj` over it and a shadowed light off to the side, seen from
// above (tests/support/plate_stack.h's scene, from files), in `dir`; the scene's path.
std::string deep_shadow_scene(const fs::path& dir, const std::string& caster_obj) {
    std::ofstream(dir / "floor.obj")
        << "v -10 0 10\nv 10 0 10\nv 10 0 -10\nv -10 0 -10\nf 1 2 3 4\n";
    std::ofstream(dir / "caster.obj") << caster_obj;
    std::ofstream(dir / "scene.json") << R"({
  "camera": {"position": [0.013, 10, 0.007], "target": [0.013, 0, 0.007], "up": [0, 0, -1]},
  "ambient": 0.1,
  "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
  "objects": [
    {"name": "floor", "mesh": "floor.obj", "material": "grey", "cast_shadows": false},
    {"name": "caster", "mesh": "caster.obj", "material": "grey"}
  ],
  "lights": [{"name": "lamp", "position": [-2, 5, 0], "radius": 30, "shadows": true}]
})";
    return (dir / "scene.json").string();
}

TEST_F(Scratch, ManyPlatesInOneObjShadowTheCoreOfTheirShadow) {
    // 128 plates stacked 1 mm apart in one OBJ: the count wrapped to 0 and lit the
    // shadow's core (tutorial tier at 128 x 96: 29.27 dB before, 56.55 after).
    std::string obj;
    int vertices = 0;
    for (int k = 0; k < 128; ++k)
        add_plate(obj, vertices, 2.0 + 0.001 * k);
    const std::string scene = deep_shadow_scene(dir_, obj);
    const std::string report = (dir_ / "r.json").string();
    Result r = run("capture " + scene + " --size 128x96 --reference --out " + dir_.string() +
                   " --report " + report);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
    const nlohmann::json frame = read_json(report)["frames"][0];
    EXPECT_GT(frame["error"]["psnr"].get<double>(), 53.5) << frame["error"];
    EXPECT_EQ(frame["lights"][0]["shadow_folds"], 2); // 128 layers: batches of 63, 63, 2
    EXPECT_EQ(frame["shadow_overflows"], 0);
}

TEST_F(Scratch, CaptureWarnsOfAShadowTooDeepToCount) {
    // One sheet folded 140 times: connected, so it cannot be split into shells, and
    // deeper than a batch counts. Said on stderr and in the report; the exit is 0.
    std::string obj;
    for (int k = 0; k <= 140; ++k)
        for (double z : {-0.5, 0.5})
            obj += "v " + std::string(k % 2 ? "0.5" : "-0.5") + " " +
                   std::to_string(2.0 + 0.001 * k) + " " + std::to_string(z) + "\n";
    for (int k = 0; k < 140; ++k)
        obj += "f " + std::to_string(2 * k + 1) + " " + std::to_string(2 * k + 2) + " " +
               std::to_string(2 * k + 4) + " " + std::to_string(2 * k + 3) + "\n";
    const std::string report = (dir_ / "r.json").string();
    Result r = run("capture " + deep_shadow_scene(dir_, obj) + " --size 64x48 --out " +
                   dir_.string() + " --report " + report);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "lanterne capture: frame_0000 (t=0.000): warning: ");
    EXPECT_CONTAINS(r.output, "/objects/1: the shadow of light \"lamp\" may lie in up to");
    const nlohmann::json frame = read_json(report)["frames"][0];
    EXPECT_EQ(frame["shadow_overflows"], 1);
    EXPECT_EQ(frame["lights"][0]["shadow_overflows"][0]["object"], "caster");
}

// ---- captures as regression tests ----

std::string gold_times(int count) {
    std::string times;
    for (int k = 0; k < count; ++k)
        times += " --time " + std::to_string(0.25 * k);
    return " " + source("configs/gold.json") + times;
}

nlohmann::json read_json(const fs::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

TEST_F(Scratch, ReportInsideTheOutputFolderOnAFreshRun) {
    Result r = run("capture " + source("configs/gold.json") + " --size 32x24 --out " +
                   (dir_ / "bx").string() + " --report " + (dir_ / "bx" / "r.json").string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir_ / "bx" / "r.json"));
}

// Three shards at once into one folder, as GNU parallel runs them: the same
// images, and merged, the report of one run byte for byte (timing left out, as
// it differs between any two runs; with it, equal to the run's but for timing).
TEST_F(Scratch, ShardsRunInParallelMergeIntoTheSingleRun) {
    const std::string common = gold_times(6) + " --size 48x32 --out " + (dir_ / "out").string();
    Result r = run("capture" + common + " --report " + (dir_ / "whole.json").string());
    ASSERT_EQ(r.status, 0) << r.output;
    fs::rename(dir_ / "out", dir_ / "whole");
    std::string shards = "{ ";
    const char* ranges[] = {"0-1", "2-3", "4-5"};
    for (int k = 0; k < 3; ++k)
        shards += std::string(LANTERNE_BINARY) + " capture" + common + " --frames " + ranges[k] +
                  " --report " + (dir_ / ("shard" + std::to_string(k) + ".json")).string() +
                  " > /dev/null & p" + std::to_string(k) + "=$!; ";
    r = run_command(shards + "wait $p0 && wait $p1 && wait $p2; }");
    ASSERT_EQ(r.status, 0) << r.output;
    for (int k = 0; k < 6; ++k) {
        std::string name = "frame_000" + std::to_string(k) + ".png";
        ASSERT_TRUE(fs::exists(dir_ / "out" / name)) << name;
        EXPECT_EQ(read_text(dir_ / "out" / name), read_text(dir_ / "whole" / name)) << name;
    }
    fs::rename(dir_ / "whole" / "frame_0000.png", dir_ / "whole" / "kept.png");
    fs::remove_all(dir_ / "whole"); // the whole run's files named out/, as the shards'
    const std::string s0 = (dir_ / "shard0.json").string(), s1 = (dir_ / "shard1.json").string(),
                      s2 = (dir_ / "shard2.json").string();
    r = run("merge-reports " + s2 + " " + s0 + " " + s1 + " --without-timing --out " +
            (dir_ / "merged.json").string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "6 frames from 3 reports");
    r = run("merge-reports " + (dir_ / "whole.json").string() + " --without-timing --out " +
            (dir_ / "single.json").string());
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string merged = read_text(dir_ / "merged.json");
    EXPECT_FALSE(merged.empty());
    EXPECT_EQ(merged, read_text(dir_ / "single.json"));
    EXPECT_EQ(merged.find("gpu_ms"), std::string::npos);

    r = run("merge-reports " + s0 + " " + s1 + " " + s2 + " --out " +
            (dir_ / "timed.json").string());
    ASSERT_EQ(r.status, 0) << r.output;
    nlohmann::json timed = read_json(dir_ / "timed.json"), whole = read_json(dir_ / "whole.json");
    ASSERT_EQ(timed["frames"].size(), 6u);
    for (nlohmann::json* report : {&timed, &whole})
        for (nlohmann::json& frame : (*report)["frames"]) {
            EXPECT_TRUE(frame.contains("gpu_ms"));
            frame.erase("gpu_ms");
            frame.erase("cpu_ms");
        }
    EXPECT_EQ(timed, whole);
    r = run("merge-reports " + s0 + " " + s2 + " --out " + (dir_ / "gap.json").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "frames 2-3 of 6 in no report");
}

TEST_F(Scratch, FramesOutsideTheListAreBadInput) {
    for (const char* range : {"1-3", "3", "3-3", "2-1", "-1", "1-", "x"}) {
        Result r =
            run("capture" + gold_times(3) + " --frames " + range + " --out " + dir_.string());
        EXPECT_EQ(r.status, 2) << range << ": " << r.output;
        EXPECT_CONTAINS(r.output, "--frames: expected N or A-B with 0 <= A <= B <= 2");
    }
}

// --frames N is the one frame N, as N-N: its name and index those of the whole list.
TEST_F(Scratch, FramesTakesASingleFrame) {
    for (const char* range : {"0", "2", "2-2"}) {
        const fs::path out = dir_ / (std::string("single") + range);
        Result r = run("capture" + gold_times(3) + " --size 16x16 --frames " + range + " --out " +
                       out.string() + " --report " + (out / "r.json").string());
        ASSERT_EQ(r.status, 0) << range << ": " << r.output;
        const int index = range[0] - '0';
        nlohmann::json report = read_json(out / "r.json");
        ASSERT_EQ(report["frames"].size(), 1u) << range;
        EXPECT_EQ(report["frames"][0]["index"], index) << range;
        EXPECT_TRUE(fs::exists(out / ("frame_000" + std::to_string(index) + ".png"))) << range;
    }
}

TEST_F(Scratch, CaptureExpectComparesWithGoldenImages) {
    const std::string golden = (dir_ / "golden").string(), run_dir = (dir_ / "run").string();
    Result r = run("capture " + source("configs/gold.json") + " --size 48x32 --out " + golden);
    ASSERT_EQ(r.status, 0) << r.output;
    r = run("capture " + source("configs/gold.json") + " --size 48x32 --out " + run_dir +
            " --expect " + golden);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "frame_0000: pass  max 0");
    EXPECT_EQ(read_json(dir_ / "run" / "diff" / "compare.json")["within_limits"], true);
    // Another time under the same name: the golden no longer holds.
    r = run("capture " + source("configs/gold.json") + " --time 2 --size 48x32 --out " + run_dir +
            " --expect " + golden);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "frame_0000: FAIL");
    EXPECT_CONTAINS(r.output, "frames differ from the expected images in " + golden);
    EXPECT_TRUE(fs::exists(dir_ / "run" / "diff" / "frame_0000_diff.png"));
    r = run("capture " + source("configs/gold.json") + " --time 2 --size 48x32 --out " + run_dir +
            " --expect " + golden + " --max-diff 255");
    EXPECT_EQ(r.status, 0) << r.output;
    // A frame without a golden image fails until one is added.
    r = run("capture" + gold_times(2) + " --size 48x32 --out " + run_dir + " --expect " + golden);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "frame_0001: unexpected");
    r = run("capture " + source("configs/gold.json") + " --out " + run_dir + " --expect " +
            (dir_ / "none").string());
    EXPECT_EQ(r.status, 2) << r.output;
    r = run("capture " + source("configs/gold.json") + " --out " + run_dir + " --max-diff 3");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "go with --expect");
}

// `script` gives the command a terminal.
Result on_terminal(const std::string& arguments) {
    return run_command("script -qec '" + std::string(LANTERNE_BINARY) + " " + arguments +
                       "' /dev/null");
}

TEST_F(Scratch, ProgressOnATerminalOnly) {
    const std::string capture = "capture" + gold_times(3) + " --size 32x24 --out " + dir_.string();
    Result r = on_terminal(capture);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "capture: frame 1 of 3, 0:0");
    EXPECT_CONTAINS(r.output, "left");
    EXPECT_CONTAINS(r.output, "capture: frame 3 of 3, ");
    r = on_terminal(capture + " --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find(" of 3"), std::string::npos) << r.output;
    r = run(capture);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find(" of 3"), std::string::npos) << r.output;
    const std::string bench = "bench " + source("configs/gold.json") +
                              " --size 32x24 --frames 1 --warmup 0 --error-frames 1";
    r = on_terminal(bench);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "bench: frame 1 of 2, ");
    r = run(bench);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find(" of 2"), std::string::npos) << r.output;
}

// Killed as soon as its second status line arrives through a pipe: the lines came
// while the capture ran (flushed as printed, not at exit), and the report holds
// the frames finished, each with its image.
TEST_F(Scratch, AnInterruptedCaptureLeavesTheReportOfItsFrames) {
    const fs::path report = dir_ / "r.json";
    std::vector<std::string> words{LANTERNE_BINARY, "capture", source("configs/gold.json")};
    for (int k = 0; k < 20; ++k) {
        words.push_back("--time");
        words.push_back(std::to_string(0.25 * k));
    }
    for (const char* w : {"--size", "64x48", "--out"})
        words.push_back(w);
    words.push_back((dir_ / "out").string());
    words.push_back("--report");
    words.push_back(report.string());
    std::vector<char*> argv;
    for (std::string& w : words)
        argv.push_back(w.data());
    argv.push_back(nullptr);
    int pipe_ends[2];
    ASSERT_EQ(pipe(pipe_ends), 0);
    pid_t pid = fork();
    if (pid == 0) {
        dup2(pipe_ends[1], 1);
        close(pipe_ends[0]);
        close(pipe_ends[1]);
        execv(argv[0], argv.data());
        _exit(127);
    }
    close(pipe_ends[1]);
    // The report is rewritten after a frame's line: at the second line the first
    // frame is in it.
    std::string lines;
    char c = 0;
    for (int newlines = 0; newlines < 2 && read(pipe_ends[0], &c, 1) == 1;)
        if ((lines += c, c == '\n'))
            ++newlines;
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    close(pipe_ends[0]);
    EXPECT_TRUE(WIFSIGNALED(status)) << "the first line came only when the capture ended";
    EXPECT_CONTAINS(lines, "frame_0001.png");
    ASSERT_TRUE(fs::exists(report));
    nlohmann::json written = read_json(report);
    EXPECT_EQ(written["frames_total"], 20);
    const std::size_t done = written["frames"].size();
    EXPECT_GE(done, 1u);
    EXPECT_LT(done, 20u);
    for (std::size_t k = 0; k < done; ++k) {
        EXPECT_EQ(written["frames"][k]["index"], k);
        EXPECT_TRUE(fs::exists(written["frames"][k]["file"].get<std::string>()));
    }
}

} // namespace
} // namespace lanterne::cli_test

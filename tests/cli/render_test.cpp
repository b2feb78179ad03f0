// The `lanterne` commands that render (in a hidden window): capture, bench, the
// missing-extension and bad-program paths, and play's reload on change.
#include "common.h"

#include <nlohmann/json.hpp>

#include <set>
#include <thread>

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

// A light pass that computes 1/0 and inf - inf: the 8-bit frame shows white and
// black, the float render Inf and NaN. (A light's power can no longer overflow:
// the loader refuses it, so a custom program is the way to get there.)
class NanScene : public Scratch {
  protected:
    std::string nan_scene() {
        fs::copy(source("configs/programs/tutorial_light.vp"), dir_ / "light.vp");
        write("nan.fp", "!!ARBfp1.0\n"
                        "TEMP value;\n"
                        "RCP value.x, {0, 0, 0, 0}.x;\n"
                        "SUB value.y, value.x, value.x;\n"
                        "MOV result.color.xyz, value.yxyy;\n"
                        "MOV result.color.w, 1;\n"
                        "END\n");
        return write("nan.json", R"({"camera": {"position": [0, 2, 3], "target": [0, 0, 0]},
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
         {"tier", "attenuation", "gpu ms", "wall ms", "rmse", "psnr dB", "max", "p99"})
        EXPECT_CONTAINS(r.output, column);
    for (const char* row :
         {"fast ", "tutorial           16", "tutorial          128", "precise      analytic"})
        EXPECT_CONTAINS(r.output, row);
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
    EXPECT_EQ(keys_of(report), (std::set<std::string>{"scene", "renderer", "gl_version", "size",
                                                      "quality", "economy", "attenuation_size",
                                                      "texture_filtering", "frames", "programs"}));
    ASSERT_EQ(report["frames"].size(), 1u);
    const nlohmann::json& frame = report["frames"][0];
    EXPECT_EQ(keys_of(frame),
              (std::set<std::string>{"file", "name", "time", "gpu_ms", "cpu_ms", "passes", "draws",
                                     "triangles", "fragments_shaded", "fragments_useful", "lights",
                                     "error", "nan_count", "inf_count", "reference_nan_count",
                                     "reference_inf_count", "reference_seconds", "heat_map"}));
    EXPECT_EQ(frame["name"], "frame_0000");
    EXPECT_EQ(frame["time"], 0.5);
    EXPECT_EQ(frame["passes"], 3);
    EXPECT_EQ(frame["heat_map"], (dir_ / "frame_0000_error.png").string());
    EXPECT_EQ(keys_of(frame["error"]),
              (std::set<std::string>{"valid", "invalid_reason", "rmse", "psnr", "max_abs", "p99",
                                     "compared_pixels", "excluded_pixels", "excluded_reason",
                                     "black_mismatch_pixels", "black_mismatch_rule", "space"}));
    EXPECT_EQ(frame["error"]["space"], "linear output");
    EXPECT_GT(frame["error"]["psnr"].get<double>(), 30.0);
    ASSERT_EQ(frame["lights"].size(), 2u);
    EXPECT_EQ(keys_of(frame["lights"][0]),
              (std::set<std::string>{"name", "skipped", "skip_reason", "draws", "triangles",
                                     "fragments_shaded", "fragments_useful", "scissor"}));
    EXPECT_EQ(keys_of(report["programs"][0]),
              (std::set<std::string>{"name", "features", "target", "native_instructions"}));
}

TEST_F(Scratch, ReportThatCannotBeWrittenLeavesNoTemporary) {
    // A directory where the report should go: everything is rendered, the rename fails.
    fs::create_directories(dir_ / "report.json" / "inside");
    Result r = run("capture " + source("configs/gold.json") + " --size 32x24 --out " +
                   dir_.string() + " --report " + (dir_ / "report.json").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "lanterne capture: cannot write " + (dir_ / "report.json").string());
    r = run("bench " + source("configs/gold.json") +
            " --size 32x24 --frames 1 --warmup 0 --error-frames 0 --json " +
            (dir_ / "report.json").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "lanterne bench: cannot write " + (dir_ / "report.json").string());
    EXPECT_TRUE(fs::is_directory(dir_ / "report.json" / "inside"));
    EXPECT_EQ(temporaries_in(dir_), std::vector<std::string>{});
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

} // namespace
} // namespace lanterne::cli_test

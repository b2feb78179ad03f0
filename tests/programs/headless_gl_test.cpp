// The commands that render, run with no X server: capture and bench through EGL
// on Mesa's surfaceless platform, reference on the CPU; and the fallback to a
// hidden GLX window that LANTERNE_GL=glx forces. The variable is cleared in the
// no-display runs too, so that a caller's own choice cannot decide the outcome.
#include "support/cli.h"

#include <nlohmann/json.hpp>

#include <cstdint>

namespace lanterne::cli_test {
namespace {

// What a render node without X sees: no display of any kind.
const std::string no_display = "env -u DISPLAY -u WAYLAND_DISPLAY -u LANTERNE_GL";

// The PNG signature and the IHDR size: the file is an image of that size, not
// an empty or truncated file left by a failed run.
bool is_png_of_size(const fs::path& path, std::uint32_t width, std::uint32_t height) {
    std::ifstream in(path, std::ios::binary);
    std::string head(24, '\0');
    if (!in.read(head.data(), 24))
        return false;
    auto big_endian = [&](int at) {
        std::uint32_t value = 0;
        for (int i = 0; i < 4; ++i)
            value = value << 8 | std::uint8_t(head[std::size_t(at + i)]);
        return value;
    };
    return head.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 && head.compare(12, 4, "IHDR") == 0 &&
           big_endian(16) == width && big_endian(20) == height;
}

nlohmann::json read_json(const fs::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in, nullptr, false);
}

std::string capture_arguments(const fs::path& out, const fs::path& report) {
    return "capture " + source("configs/tutorial.json") + " --time 1 --size 48x32 --quiet --out " +
           out.string() + " --report " + report.string();
}

TEST_F(Scratch, CaptureWithoutADisplayRendersThroughEgl) {
    Result r = run(capture_arguments(dir_, dir_ / "report.json"), no_display);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(is_png_of_size(dir_ / "frame_0000.png", 48, 32));
    nlohmann::json report = read_json(dir_ / "report.json");
    ASSERT_FALSE(report.is_discarded()) << "the report is not JSON";
    EXPECT_EQ(report["gl_context"], "EGL surfaceless");
    EXPECT_NE(report["renderer"], "");
    ASSERT_EQ(report["frames"].size(), 1u);
    EXPECT_EQ(report["frames"][0]["passes"], 3);
    // The first frame's GPU time is an interval, not the clock's reading: Mesa's
    // first timer query in a surfaceless context returned the uptime (hours, in ms).
    // A 48x32 frame takes milliseconds; a minute is a bound no machine reaches.
    const double gpu_ms = report["frames"][0]["gpu_ms"].get<double>();
    EXPECT_GE(gpu_ms, 0.0);
    EXPECT_LT(gpu_ms, 60000.0);
}

TEST_F(Scratch, BenchWithoutADisplayRendersThroughEgl) {
    const fs::path json = dir_ / "bench.json";
    Result r = run("bench " + source("configs/tutorial.json") +
                       " --size 32x24 --frames 1 --warmup 0 --error-frames 1 --quiet --json " +
                       json.string(),
                   no_display);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "EGL surfaceless");
    nlohmann::json report = read_json(json);
    ASSERT_FALSE(report.is_discarded()) << "the bench JSON is not JSON";
    EXPECT_EQ(report["gl_context"], "EGL surfaceless");
    EXPECT_FALSE(report["rows"].empty());
}

// The reference needs no GL: nothing there may reach for a display either.
TEST_F(Scratch, ReferenceWithoutADisplayRenders) {
    Result r = run("reference " + source("configs/gold.json") + " --time 1 --size 32x24 --out " +
                       (dir_ / "reference.png").string(),
                   no_display);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(is_png_of_size(dir_ / "reference.png", 32, 24));
}

// The fallback under X gives the same picture as EGL: the same driver behind both.
TEST_F(Scratch, ForcedGlxUnderXRendersTheSameFrameInAHiddenWindow) {
    if (!std::getenv("DISPLAY"))
        GTEST_SKIP() << "no X display (run under xvfb-run)";
    Result glx = run(capture_arguments(dir_ / "glx", dir_ / "glx.json"), "LANTERNE_GL=glx");
    ASSERT_EQ(glx.status, 0) << glx.output;
    EXPECT_EQ(read_json(dir_ / "glx.json")["gl_context"], "GLX hidden window");
    Result egl = run(capture_arguments(dir_ / "egl", dir_ / "egl.json"), "LANTERNE_GL=egl");
    ASSERT_EQ(egl.status, 0) << egl.output;
    EXPECT_EQ(read_json(dir_ / "egl.json")["gl_context"], "EGL surfaceless");
    Result same = run("compare " + (dir_ / "egl" / "frame_0000.png").string() + " " +
                      (dir_ / "glx" / "frame_0000.png").string() + " --max-diff 0");
    EXPECT_EQ(same.status, 0) << same.output;
}

TEST_F(Scratch, ForcedGlxWithoutADisplaySaysThereIsNone) {
    Result r = run(capture_arguments(dir_, dir_ / "report.json"), no_display + " LANTERNE_GL=glx");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "DISPLAY");
    EXPECT_FALSE(fs::exists(dir_ / "frame_0000.png"));
}

TEST_F(Scratch, UnknownContextKindIsRefusedWithTheChoices) {
    Result r = run(capture_arguments(dir_, dir_ / "report.json"), "LANTERNE_GL=vulkan");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "LANTERNE_GL=vulkan: expected egl");
    EXPECT_CONTAINS(r.output, "or glx");
}

TEST(Help, CaptureAndBenchSayHowToForceTheContext) {
    for (const char* command : {"capture", "bench"}) {
        Result r = run(std::string(command) + " --help");
        EXPECT_EQ(r.status, 0) << r.output;
        EXPECT_CONTAINS(r.output, "LANTERNE_GL=egl");
    }
}

} // namespace
} // namespace lanterne::cli_test

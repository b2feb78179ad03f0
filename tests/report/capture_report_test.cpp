// The capture report as it grows (issue 20): valid JSON after every frame, a cost per
// frame of the frame's own size, a frame's entry bounded whatever the scene's lights.
#include "report/report.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace lanterne {
namespace {

std::string read_all(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

nlohmann::json header() {
    return {{"scene", "scene.json"},
            {"size", {32, 24}},
            {"frames_total", 3},
            {"programs", {{{"name", "ambient"}}}}};
}

nlohmann::json frame_entry(std::size_t index) {
    return {{"index", index},
            {"file", "out/frame_" + std::to_string(index) + ".png"},
            {"cpu_ms", 1.5},
            {"lights", nlohmann::json::array()}};
}

TEST(CaptureReport, IsValidJsonAfterEveryFrame) {
    test::TempDir dir;
    const std::string path = dir.path("report.json");
    report::CaptureReport report;
    std::string error;
    ASSERT_TRUE(report.open(path, header(), &error)) << error;
    nlohmann::json written = nlohmann::json::parse(read_all(path));
    EXPECT_EQ(written["frames"], nlohmann::json::array()) << "valid before the first frame";
    EXPECT_EQ(written["frames_total"], 3);
    for (std::size_t k = 0; k < 3; ++k) {
        ASSERT_TRUE(report.add_frame(frame_entry(k), &error)) << error;
        written = nlohmann::json::parse(read_all(path));
        ASSERT_EQ(written["frames"].size(), k + 1);
        EXPECT_EQ(written["frames"][k], frame_entry(k));
    }
    ASSERT_TRUE(report.close(&error)) << error;
    nlohmann::json expected = header();
    expected["frames"] = {frame_entry(0), frame_entry(1), frame_entry(2)};
    EXPECT_EQ(nlohmann::json::parse(read_all(path)), expected);
    // Indented as write_json indents it, "frames" last.
    const std::string text = read_all(path);
    const std::string head = report::CaptureReport::head_text(header());
    EXPECT_EQ(text.substr(0, head.size()), head);
    EXPECT_NE(text.find("\n  \"frames_total\": 3,\n"), std::string::npos) << text;
    EXPECT_NE(text.find(",\n    {\n      \"cpu_ms\": 1.5,\n      \"file\": \"out/frame_1.png\","),
              std::string::npos)
        << text;
    EXPECT_EQ(text.substr(text.size() - 13), "\n    }\n  ]\n}\n") << text;
}

TEST(CaptureReport, WritesNamesThatAreNotUtf8AsReplacementCharacters) {
    test::TempDir dir;
    const std::string path = dir.path("report.json");
    report::CaptureReport report;
    std::string error;
    ASSERT_TRUE(report.open(path, {{"scene", "sc\xe8ne.json"}}, &error)) << error;
    ASSERT_TRUE(report.add_frame({{"file", "caf\xe9.png"}}, &error)) << error;
    const std::string text = read_all(path);
    EXPECT_NE(text.find("\"sc\xef\xbf\xbdne.json\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"caf\xef\xbf\xbd.png\""), std::string::npos) << text;
    EXPECT_NO_THROW(nlohmann::json::parse(text));
}

// Bytes written for a capture of n and of 4n frames: each frame writes itself and the
// closing tail, so the ratio is 4 (plus the header's share, which lowers it). Rewriting
// the whole report after every frame, as capture did (2,000 frames took 56 s, 10,000
// did not finish after writing 30 GB), gives about 16. Bound 6: linear passes with room,
// quadratic fails by far.
std::uint64_t bytes_for(std::size_t frames) {
    test::TempDir dir;
    report::CaptureReport report;
    std::string error;
    EXPECT_TRUE(report.open(dir.path("r.json"), header(), &error)) << error;
    for (std::size_t k = 0; k < frames; ++k)
        EXPECT_TRUE(report.add_frame(frame_entry(k), &error)) << error;
    EXPECT_TRUE(report.close(&error)) << error;
    return report.file().bytes_written();
}

TEST(CaptureReport, BytesWrittenGrowLinearlyWithTheFrames) {
    const double n = double(bytes_for(500)), n4 = double(bytes_for(2000));
    EXPECT_LT(n4 / n, 6.0) << n << " bytes for 500 frames, " << n4 << " for 2000";
    EXPECT_GT(n4 / n, 3.0) << "every frame is written";
}

// A capture killed between frames leaves a valid report: the writer, forked, appends
// frames of a few kilobytes with a millisecond of "rendering" between them and is
// killed (SIGKILL) at a different moment each round. (A kill that lands inside the one
// write of an entry, microseconds a frame, can cut an entry longer than a page: the
// kernel checks for a fatal signal between pages. See GrowingFile.)
TEST(CaptureReport, AWriterKilledBetweenFramesLeavesAValidReport) {
    test::TempDir dir;
    const std::string path = dir.path("report.json");
    for (int round = 0; round < 8; ++round) {
        int opened[2];
        ASSERT_EQ(::pipe(opened), 0);
        pid_t pid = ::fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            report::CaptureReport report;
            std::string error;
            if (!report.open(path, header(), &error) || ::write(opened[1], "o", 1) != 1)
                ::_exit(2);
            nlohmann::json entry = frame_entry(0);
            entry["lights"] = std::vector<int>(300, 7);
            for (std::size_t k = 0;; ++k) {
                if (!report.add_frame(entry, &error))
                    ::_exit(3);
                ::usleep(1000);
            }
        }
        // Once the report exists (capture opens it before the first frame).
        char c = 0;
        ::close(opened[1]);
        ASSERT_EQ(::read(opened[0], &c, 1), 1);
        ::close(opened[0]);
        ::usleep(static_cast<useconds_t>(500 + 2300 * round));
        ::kill(pid, SIGKILL);
        int status = 0;
        ::waitpid(pid, &status, 0);
        ASSERT_TRUE(WIFSIGNALED(status)) << "the writer failed: " << WEXITSTATUS(status);
        const std::string text = read_all(path);
        nlohmann::json written;
        ASSERT_NO_THROW(written = nlohmann::json::parse(text))
            << "round " << round << ", " << text.size() << " bytes, ending "
            << text.substr(text.size() > 80 ? text.size() - 80 : 0);
        EXPECT_EQ(written["frames_total"], 3);
    }
}

LightStats light_stats(std::size_t k) {
    LightStats light;
    light.name = "light" + std::to_string(k);
    light.draws = 2;
    light.triangles = 24;
    light.fragments_shaded = 10;
    light.fragments_useful = 4;
    light.shadow_volumes = 1;
    if (k % 3 == 0)
        light.skipped = "outside the view";
    if (k % 5 == 0)
        light.shadow_overflows = {{1, 90, "plates"}};
    return light;
}

report::CapturedFrame frame_with_lights(std::size_t lights) {
    report::CapturedFrame frame;
    frame.file = "out/a.png";
    frame.name = "a";
    for (std::size_t k = 0; k < lights; ++k)
        frame.work.lights.push_back(light_stats(k));
    return frame;
}

TEST(CaptureReport, ListsTheFirstLightsAndSumsTheRest) {
    const report::CapturedFrame frame = frame_with_lights(40);
    nlohmann::json entry = report::captured_frame_json(frame);
    ASSERT_EQ(entry["lights"].size(), report::kReportLightsDefault);
    EXPECT_EQ(entry["lights"][0]["name"], "light0");
    EXPECT_EQ(entry["lights"][15]["name"], "light15");
    const nlohmann::json& rest = entry["lights_not_listed"];
    EXPECT_EQ(rest["count"], 24);
    // Lights 16..39: multiples of 3 are skipped (18, 21, ..., 39: 8 of them), of 5
    // overflow (20, 25, 30, 35: 4).
    EXPECT_EQ(rest["skipped"], 8);
    EXPECT_EQ(rest["skip_reasons"], nlohmann::json::parse(R"({"outside the view": 8})"));
    EXPECT_EQ(rest["draws"], 48);
    EXPECT_EQ(rest["triangles"], 24 * 24);
    EXPECT_EQ(rest["fragments_shaded"], 240);
    EXPECT_EQ(rest["fragments_useful"], 96);
    EXPECT_EQ(rest["shadow_volumes"], 24);
    EXPECT_EQ(rest["shadow_overflows"], 4);
    // All on request; none past the count when there are not more.
    EXPECT_EQ(report::captured_frame_json(frame, report::kReportLightsAll)["lights"].size(), 40u);
    EXPECT_FALSE(
        report::captured_frame_json(frame, report::kReportLightsAll).contains("lights_not_listed"));
    EXPECT_FALSE(report::captured_frame_json(frame_with_lights(16)).contains("lights_not_listed"));
    EXPECT_EQ(report::captured_frame_json(frame, 0)["lights"].size(), 0u);
    EXPECT_EQ(report::captured_frame_json(frame, 0)["lights_not_listed"]["count"], 40);
}

// A frame's entry of 4n lights against n: the default lists 16 and sums the rest, so the
// entry is as long (ratio about 1: a count's digits); in full it was about 4 (484 bytes
// of file and 3.4 KB of memory per light per frame). Bound 1.5: constant passes, linear
// in the lights fails.
TEST(CaptureReport, AFrameEntryIsBoundedWhateverTheLights) {
    const double n = double(report::captured_frame_json(frame_with_lights(250)).dump().size());
    const double n4 = double(report::captured_frame_json(frame_with_lights(1000)).dump().size());
    EXPECT_LT(n4 / n, 1.5) << n << " bytes for 250 lights, " << n4 << " for 1000";
}

} // namespace
} // namespace lanterne

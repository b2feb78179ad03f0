// Capture's outputs cannot be hijacked by what someone planted in a shared --out
// folder (issue 20): a frame name that is a FIFO, a symlink to /dev/null or to a block
// device is replaced by the rename, never written through or waited on; a --report
// FIFO with no reader is an error before any frame is rendered. Every run is under
// `timeout`, so a hang fails as 124 rather than hanging the suite.
#include "support/cli.h"

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <string>

namespace lanterne::cli_test {
namespace {

const std::string kBounded = "timeout 120 ";

class CaptureOutputs : public Scratch {
  protected:
    void SetUp() override {
        Scratch::SetUp();
        out = dir_ / "out";
        fs::create_directories(out);
    }
    Result capture(const std::string& more = "") const {
        return run_command(kBounded + LANTERNE_BINARY + " capture " +
                           source("configs/tutorial.json") +
                           " --time 1 --size 48x32 --quiet --out " + out.string() + " " + more);
    }
    static bool is_png(const fs::path& path) {
        std::ifstream in(path, std::ios::binary);
        std::string head(8, '\0');
        return fs::is_regular_file(fs::symlink_status(path)) && in.read(head.data(), 8) &&
               head == "\x89PNG\r\n\x1a\n";
    }
    fs::path out;
};

// Before: the open of the FIFO for writing waited for a reader forever (124).
TEST_F(CaptureOutputs, AFifoPlantedAtAFrameNameIsReplaced) {
    ASSERT_EQ(::mkfifo((out / "frame_0000.png").c_str(), 0600), 0);
    Result r = capture();
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(is_png(out / "frame_0000.png"));
}

// Before: exit 0, the PNG written into /dev/null, the report listing a frame that
// is not there.
TEST_F(CaptureOutputs, AFrameNameLinkedToADeviceIsReplacedNotWrittenThrough) {
    fs::create_symlink("/dev/null", out / "frame_0000.png");
    const bool node = ::mknod((dir_ / "disk").c_str(), S_IFBLK | 0600, makedev(240, 200)) == 0;
    if (node)
        fs::create_symlink(dir_ / "disk", out / "frame_0001.png");
    Result r = capture("--time 2 --report " + (dir_ / "report.json").string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(is_png(out / "frame_0000.png"));
    EXPECT_TRUE(fs::is_character_file("/dev/null"));
    if (node) {
        EXPECT_TRUE(is_png(out / "frame_0001.png"));
        EXPECT_TRUE(fs::is_block_file(dir_ / "disk"));
    }
    std::ifstream in(dir_ / "report.json");
    const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
    ASSERT_TRUE(report.is_object()) << r.output;
    for (const auto& frame : report["frames"])
        EXPECT_TRUE(is_png(frame["file"].get<std::string>())) << frame.dump();
}

// Before: the check let a FIFO without a reader pass, then the report's write waited
// for one forever after the first frame (124).
TEST_F(CaptureOutputs, AReportFifoWithNoReaderIsRefusedBeforeAnyFrame) {
    const fs::path fifo = dir_ / "report.fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    Result r = capture("--report " + fifo.string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "cannot write " + fifo.string() + ": is a FIFO with no reader");
    EXPECT_FALSE(fs::exists(out / "frame_0000.png"));
}

TEST_F(CaptureOutputs, AReportToStdoutIsWrittenInPlace) {
    // /dev/stdout is the pipe the test reads: written in place, not replaced.
    Result r = capture("--report /dev/stdout");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, "\"frames_total\": 1");
    EXPECT_TRUE(is_png(out / "frame_0000.png"));
}

} // namespace
} // namespace lanterne::cli_test

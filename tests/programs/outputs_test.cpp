// What the commands write cannot be hijacked (issue 20): a FIFO or device named as an
// output is written without waiting forever, a block device is refused, no output may
// be an input of the run or another of its outputs (by file identity, not by name),
// and merge-reports reads its reports with the scene's limits. No GL: `reference`,
// `merge-reports`, `compare`, and the refusals capture and bench make before any
// context opens. Every command runs under `timeout`, so a hang fails as 124.
#include "support/cli.h"

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <string>

namespace lanterne::cli_test {
namespace {

// More than any of these commands takes on an 8x8 image; a hang is caught as 124.
const std::string kBounded = "timeout 60 ";
const std::string kRefused = "an output may not overwrite";

Result bounded(const std::string& arguments) {
    return run_command(kBounded + LANTERNE_BINARY + " " + arguments);
}

std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

class Outputs : public Scratch {
  protected:
    void SetUp() override {
        Scratch::SetUp();
        fs::copy_file(data("assets/scene_quad.obj"), dir_ / "quad.obj");
        scene = write("scene.json", kScene);
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    std::string reference_to(const std::string& out) const {
        return "reference " + scene + " --size 8x8 --threads 1 --out " + out;
    }
    // A report merge-reports accepts: one frame of one.
    std::string small_report(const std::string& name) {
        return write(name, R"({"frames_total": 1, "scene": "s.json", "frames": [{"index": 0}]})");
    }
    const std::string kScene = R"({"camera": {}, "lights": [{"position": [0, 0, 1]}], )"
                               R"("objects": [{"mesh": "quad.obj"}]})";
    std::string scene;
};

// Before: the open for writing waited for a reader forever (status 124 here).
TEST_F(Outputs, AFifoWithNoReaderNamedAsTheOutputFailsAtOnceSayingSo) {
    ASSERT_EQ(::mkfifo(path("out.png").c_str(), 0600), 0);
    Result r = bounded(reference_to(path("out.png")));
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "cannot write " + path("out.png") + ": is a FIFO with no reader");
    EXPECT_TRUE(fs::is_fifo(path("out.png")));
}

TEST_F(Outputs, AFifoWithAReaderIsWrittenThrough) {
    ASSERT_EQ(::mkfifo(path("out.png").c_str(), 0600), 0);
    // The reader opens first (the shell's redirection waits for the writer), then
    // lanterne writes; `wait` collects the reader.
    Result r = run_command(kBounded + "sh -c 'cat " + path("out.png") + " > " + path("got.png") +
                           " & sleep 1; " + LANTERNE_BINARY + " " + reference_to(path("out.png")) +
                           "; s=$?; wait; exit $s'");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(read_file(path("got.png")).compare(0, 8, "\x89PNG\r\n\x1a\n"), 0);
    EXPECT_TRUE(fs::is_fifo(path("out.png")));
}

// Before: opened for writing and written (a real disk's content overwritten; the node
// here, 240:200, has no driver, so the open failed with ENXIO instead).
TEST_F(Outputs, ABlockDeviceNamedAsTheOutputIsRefused) {
    if (::mknod(path("disk.png").c_str(), S_IFBLK | 0600, makedev(240, 200)) != 0)
        GTEST_SKIP() << "cannot create device nodes here";
    Result r = bounded(reference_to(path("disk.png")));
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "cannot write " + path("disk.png") + ": is a block device: refused");
    EXPECT_TRUE(fs::is_block_file(path("disk.png")));
    // A symlink to it, named: the same refusal, through the link.
    fs::create_symlink(path("disk.png"), path("link.pfm"));
    r = bounded(reference_to(path("ok.png")) + " --pfm " + path("link.pfm"));
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_CONTAINS(r.output, "cannot write " + path("link.pfm") + ": is a block device: refused");
    EXPECT_TRUE(fs::is_block_file(path("disk.png")));
}

// Before: the texture was replaced by the reference image, exit 0.
TEST_F(Outputs, TheOutputCannotBeAFileOfTheSceneByAnyName) {
    fs::copy_file(data("assets/scene_diffuse.png"), dir_ / "diffuse.png");
    scene = write("scene.json", R"({"camera": {}, "lights": [{"position": [0, 0, 1]}], )"
                                R"("materials": {"m": {"diffuse": "diffuse.png"}}, )"
                                R"("objects": [{"mesh": "quad.obj", "material": "m"}]})");
    const std::string texture = path("diffuse.png");
    const std::string original = read_file(texture);
    fs::create_hard_link(texture, path("hard.png"));
    fs::create_symlink(texture, path("soft.png"));
    fs::create_directories(dir_ / "sub");
    for (const std::string& out : {texture, path("hard.png"), path("soft.png"),
                                   path("sub/../diffuse.png"), path("./diffuse.png")}) {
        Result r = bounded(reference_to(out));
        EXPECT_EQ(r.status, 2) << out << "\n" << r.output;
        EXPECT_CONTAINS(r.output, "--out " + out + " is a file of the scene ");
        EXPECT_CONTAINS(r.output, kRefused + " an input of the run");
    }
    EXPECT_EQ(read_file(texture), original);
    Result r = bounded(reference_to(path("other.png")));
    EXPECT_EQ(r.status, 0) << r.output;
}

// Refused before any context opens: these need no GL.
TEST_F(Outputs, CaptureRefusesAReportOverItsSceneOrItsFrames) {
    const std::string original = read_file(scene);
    const std::string capture = "capture " + scene + " --size 8x8 --quiet --out " + path("out");
    Result r = bounded(capture + " --report " + scene);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "--report " + scene + " is the scene file " + scene);
    EXPECT_EQ(read_file(scene), original);
    // A frame not written yet, spelt another way.
    r = bounded(capture + " --report " + path("out/./frame_0000.png"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output,
                    "--report " + path("out/./frame_0000.png") + " is frame \"frame_0000\"");
    EXPECT_CONTAINS(r.output, kRefused + " another output of the run");
    EXPECT_FALSE(fs::exists(path("out/frame_0000.png")));
}

// Before: the goldens were overwritten (at the new size) and then compared with
// themselves: exit 0.
TEST_F(Outputs, CaptureRefusesToWriteOverItsExpectedImages) {
    fs::create_directories(dir_ / "golden");
    const std::string golden = path("golden/frame_0000.png");
    std::ofstream(golden) << "the golden image";
    for (const std::string& out : {path("golden"), path("golden/."), path("golden/../golden")}) {
        Result r = bounded("capture " + scene + " --size 8x8 --quiet --out " + out + " --expect " +
                           path("golden"));
        EXPECT_EQ(r.status, 2) << out << "\n" << r.output;
        EXPECT_CONTAINS(r.output, "is the expected image " + golden);
    }
    EXPECT_EQ(read_file(golden), "the golden image");
}

TEST_F(Outputs, BenchAndCompareRefuseAnOutputOverAnInput) {
    Result r = bounded("bench " + scene + " --frames 1 --quiet --json " + scene);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "--json " + scene + " is the scene file " + scene);
    std::ofstream(path("a.png")) << "a";
    std::ofstream(path("b.png")) << "b";
    r = bounded("compare " + path("a.png") + " " + path("b.png") + " --json " + path("a.png"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output,
                    "--json " + path("a.png") + " is the expected image " + path("a.png"));
    EXPECT_EQ(read_file(path("a.png")), "a");
}

TEST_F(Outputs, MergeReportsRefusesToWriteOverAReportItReads) {
    const std::string a = small_report("a.json");
    const std::string original = read_file(a);
    Result r = bounded("merge-reports " + a + " --out " + path("./a.json"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "--out " + path("./a.json") + " is the report " + a);
    EXPECT_EQ(read_file(a), original);
    r = bounded("merge-reports " + a + " --out " + path("merged.json"));
    EXPECT_EQ(r.status, 0) << r.output;
}

// Before: 100,000 levels crashed it (a stack overflow in the recursive copy; status
// -1 here); 30,000 levels wrote a 1.8 GB file.
TEST_F(Outputs, MergeReportsReadsWithTheScenesDepthAndSizeLimits) {
    const std::string levels(100000, '[');
    const std::string deep =
        write("deep.json", R"({"frames_total": 1, "frames": [{"index": 0, "x": )" + levels +
                               std::string(100000, ']') + "}]}");
    Result r = bounded("merge-reports " + deep + " --out " + path("merged.json"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, deep + ":1:");
    EXPECT_CONTAINS(r.output, "nested deeper than 256 arrays and objects");
    EXPECT_FALSE(fs::exists(path("merged.json")));
    // Past the 64 MiB of a scene: refused from its size, before a byte is read.
    const std::string big = small_report("big.json");
    fs::resize_file(big, (std::uintmax_t(64) << 20) + 1);
    r = bounded("merge-reports " + big + " --out " + path("merged.json"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, big + ": cannot read: is 65 MiB, more than the 64 MiB limit");
    // A FIFO is not waited on (before: the open blocked for a writer forever).
    ASSERT_EQ(::mkfifo(path("pipe.json").c_str(), 0600), 0);
    r = bounded("merge-reports " + path("pipe.json") + " --out " + path("merged.json"));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, "is a FIFO (named pipe), not a regular file");
}

} // namespace
} // namespace lanterne::cli_test

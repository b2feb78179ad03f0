// The one atomic writer: every output file goes through write_file_atomic.
#include "base/files.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include <chrono>
#include <future>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace lanterne {
namespace {

namespace fs = std::filesystem;

class FilesTest : public ::testing::Test {
  protected:
    std::string path(const std::string& name) const { return scratch_.path(name); }
    // Every entry of the folder, so a stray temporary shows whatever its name.
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(dir_))
            names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
    static std::string read(const std::string& file) {
        std::ifstream in(file, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(in)), {});
    }
    test::TempDir scratch_;
    const fs::path& dir_ = scratch_.root();
};

TEST_F(FilesTest, WritesAndReplacesLeavingNoTemporary) {
    std::string error = "stale";
    ASSERT_TRUE(write_file_atomic(path("out.json"), std::string("{\"a\": 1}\n"), &error)) << error;
    EXPECT_TRUE(error.empty());
    EXPECT_EQ(read(path("out.json")), "{\"a\": 1}\n");
    const unsigned char bytes[] = {0, 1, 2, 255};
    ASSERT_TRUE(write_file_atomic(path("out.json"), bytes, sizeof bytes, &error)) << error;
    EXPECT_EQ(read(path("out.json")), std::string("\0\1\2\xff", 4));
    EXPECT_EQ(entries(), std::vector<std::string>{"out.json"});
}

TEST_F(FilesTest, WritesAnEmptyFile) {
    ASSERT_TRUE(write_file_atomic(path("empty"), nullptr, 0, nullptr));
    EXPECT_TRUE(fs::exists(path("empty")));
    EXPECT_EQ(fs::file_size(path("empty")), 0u);
}

TEST_F(FilesTest, RespectsTheUmaskLikeAPlainWrite) {
    ASSERT_TRUE(write_file_atomic(path("atomic"), std::string("x"), nullptr));
    std::ofstream(path("plain")) << "x";
    EXPECT_EQ(fs::status(path("atomic")).permissions(), fs::status(path("plain")).permissions());
}

TEST_F(FilesTest, FailedRenameLeavesTargetAndNoTemporary) {
    // A directory cannot be replaced by a file: the rename fails after the write.
    fs::create_directories(dir_ / "target" / "inside");
    std::string error;
    EXPECT_FALSE(write_file_atomic(path("target"), std::string("text"), &error));
    EXPECT_NE(error.find(path("target")), std::string::npos) << error;
    EXPECT_NE(error.find("cannot write"), std::string::npos) << error;
    EXPECT_TRUE(fs::is_directory(dir_ / "target" / "inside"));
    EXPECT_EQ(entries(), std::vector<std::string>{"target"});
}

TEST_F(FilesTest, MissingFolderIsAnErrorNamingThePath) {
    std::string target = path("no/such/folder/out.png");
    std::string error;
    EXPECT_FALSE(write_file_atomic(target, std::string("text"), &error));
    EXPECT_NE(error.find(target), std::string::npos) << error;
    EXPECT_NE(error.find("No such file or directory"), std::string::npos) << error;
    EXPECT_TRUE(entries().empty());
    EXPECT_FALSE(write_file_atomic("", std::string("text"), &error));
    EXPECT_FALSE(error.empty());
}

TEST_F(FilesTest, KeepsTheOldContentWhenTheWriteFails) {
    ASSERT_TRUE(write_file_atomic(path("keep"), std::string("old"), nullptr));
    fs::create_directories(dir_ / "keep.d");
    // The rename of a file over a non-empty folder fails: the old file is untouched.
    EXPECT_FALSE(write_file_atomic(path("keep.d"), std::string("new"), nullptr));
    EXPECT_EQ(read(path("keep")), "old");
    EXPECT_EQ(entries(), (std::vector<std::string>{"keep", "keep.d"}));
}

TEST_F(FilesTest, ParallelWritersOfOneFileNeverShareATemporary) {
    std::vector<std::thread> writers;
    std::vector<int> ok(8, 0);
    for (int i = 0; i < 8; ++i)
        writers.emplace_back([&, i] {
            std::string text(10000, char('a' + i));
            ok[std::size_t(i)] = write_file_atomic(path("shared"), text, nullptr);
        });
    for (std::thread& t : writers)
        t.join();
    for (int b : ok)
        EXPECT_TRUE(b);
    std::string text = read(path("shared"));
    ASSERT_EQ(text.size(), 10000u);
    EXPECT_EQ(text, std::string(10000, text[0])) << "one writer's content, whole";
    EXPECT_EQ(entries(), std::vector<std::string>{"shared"});
}

TEST_F(FilesTest, WriteAllReportsAFullDevice) {
    // /dev/full fails every write with ENOSPC, as a full disk does.
    int fd = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
    ASSERT_GE(fd, 0);
    const std::string data(100000, 'x');
    int code = 0;
    EXPECT_FALSE(write_all(fd, data.data(), data.size(), &code));
    EXPECT_EQ(code, ENOSPC);
    ::close(fd);
}

TEST_F(FilesTest, AWriteFailingHalfwayKeepsThePreviousFileAndNoTemporary) {
    ASSERT_TRUE(write_file_atomic(path("frame.png"), std::string("old"), nullptr));
    // A file size limit fails the write partway, as a disk filling up does, and
    // binds root too (permissions would not).
    rlimit saved{};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
    rlimit small = saved;
    small.rlim_cur = 4096;
    auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    std::string error;
    const bool written = write_file_atomic(path("frame.png"), std::string(100000, 'n'), &error);
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, previous_handler);
    EXPECT_FALSE(written);
    EXPECT_NE(error.find("cannot write " + path("frame.png") + ": File too large"),
              std::string::npos)
        << error;
    EXPECT_EQ(read(path("frame.png")), "old");
    EXPECT_EQ(entries(), std::vector<std::string>{"frame.png"});
}

TEST_F(FilesTest, APlantedSymlinkAtATemporaryNameIsNotFollowed) {
    std::ofstream(path("victim")) << "precious";
    // The names a predictable writer would use: NAME.tmp and NAME.PID-N.tmp.
    fs::create_symlink(path("victim"), path("frame_0000.png.tmp"));
    for (int n = 0; n < 200; ++n)
        fs::create_symlink(path("victim"), path("frame_0000.png." + std::to_string(::getpid()) +
                                                "-" + std::to_string(n) + ".tmp"));
    std::string error;
    ASSERT_TRUE(write_file_atomic(path("frame_0000.png"), std::string("frame"), &error)) << error;
    EXPECT_EQ(read(path("victim")), "precious");
    EXPECT_EQ(read(path("frame_0000.png")), "frame");
    EXPECT_TRUE(fs::is_symlink(path("frame_0000.png.tmp")));
    EXPECT_EQ(entries().size(), 203u) << "victim, frame, the symlinks: no temporary left";
}

TEST_F(FilesTest, ADeviceIsWrittenInPlaceAndStaysADevice) {
    // Nodes of our own, like /dev/null (1, 3) and /dev/full (1, 7): a faulty
    // writer replaces these, not the system's.
    if (::mknod(path("null").c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0 ||
        ::mknod(path("full").c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0)
        GTEST_SKIP() << "cannot create device nodes here";
    std::string error;
    ASSERT_TRUE(write_file_atomic(path("null"), std::string("report"), &error, OutputName::Named))
        << error;
    EXPECT_TRUE(fs::is_character_file(path("null")));
    EXPECT_TRUE(check_writable(path("null"), &error, OutputName::Named)) << error;
    // A full device: its error is the write's, not a rename's.
    EXPECT_FALSE(write_file_atomic(path("full"), std::string("report"), &error, OutputName::Named));
    EXPECT_NE(error.find("cannot write " + path("full") + ": No space left on device"),
              std::string::npos)
        << error;
    EXPECT_TRUE(fs::is_character_file(path("full")));
    EXPECT_EQ(entries(), (std::vector<std::string>{"full", "null"}));
}

TEST_F(FilesTest, AFifoIsWrittenInPlace) {
    ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0);
    // Opened for reading first, without blocking, so the writer finds a reader.
    int reader = ::open(path("pipe").c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    ASSERT_GE(reader, 0);
    std::string error;
    EXPECT_TRUE(write_file_atomic(path("pipe"), std::string("through"), &error, OutputName::Named))
        << error;
    char received[16] = {};
    const ssize_t n = ::read(reader, received, sizeof received);
    ::close(reader);
    EXPECT_EQ(std::string(received, n > 0 ? std::size_t(n) : 0), "through");
    EXPECT_TRUE(fs::is_fifo(path("pipe")));
    EXPECT_EQ(entries(), std::vector<std::string>{"pipe"});
}

TEST_F(FilesTest, CheckWritableRefusesAFolderAndLeavesNothingBehind) {
    std::string error;
    EXPECT_TRUE(check_writable(path("report.json"), &error)) << error;
    EXPECT_TRUE(error.empty());
    EXPECT_TRUE(entries().empty()) << "the trial temporary is removed, no report created";
    fs::create_directories(dir_ / "folder");
    EXPECT_FALSE(check_writable(path("folder"), &error));
    EXPECT_NE(error.find("cannot write " + path("folder") + ": Is a directory"), std::string::npos)
        << error;
    std::ofstream(path("file")) << "x";
    EXPECT_FALSE(check_writable(path("file/report.json"), &error));
    EXPECT_NE(error.find("Not a directory"), std::string::npos) << error;
    EXPECT_EQ(entries(), (std::vector<std::string>{"file", "folder"}));
}

// The name the engine makes in an output folder (a frame): what someone planted there
// is replaced by the rename, never opened. Before (issue 20): a FIFO made the write
// wait for a reader forever, a symlink to a device was written through.
TEST_F(FilesTest, AFifoPlantedAtAMadeNameIsReplacedWithoutWaiting) {
    ASSERT_EQ(::mkfifo(path("frame_0000.png").c_str(), 0600), 0);
    std::string error;
    auto writing = std::async(std::launch::async, [&] {
        return write_file_atomic(path("frame_0000.png"), std::string("frame"), &error);
    });
    // Far more than a 5-byte write takes; the bound only stops a hang.
    if (writing.wait_for(std::chrono::seconds(20)) != std::future_status::ready) {
        // A reader releases the waiting open, so that the test ends.
        const int reader = ::open(path("frame_0000.png").c_str(), O_RDONLY | O_NONBLOCK);
        writing.wait();
        ::close(reader);
        FAIL() << "the write waited for a reader of the planted FIFO";
    }
    EXPECT_TRUE(writing.get()) << error;
    // Asserted: reading a FIFO still there would block.
    ASSERT_TRUE(fs::is_regular_file(fs::symlink_status(path("frame_0000.png"))));
    EXPECT_EQ(read(path("frame_0000.png")), "frame");
    EXPECT_EQ(entries(), std::vector<std::string>{"frame_0000.png"});
}

TEST_F(FilesTest, ASymlinkAtAMadeNameIsReplacedNotWrittenThrough) {
    std::ofstream(path("victim")) << "precious";
    fs::create_symlink(path("victim"), path("frame_0000.png"));
    const bool nodes = ::mknod(path("null").c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0 &&
                       ::mknod(path("disk").c_str(), S_IFBLK | 0600, makedev(240, 200)) == 0;
    if (nodes) {
        fs::create_symlink(path("null"), path("frame_0001.png"));
        fs::create_symlink(path("disk"), path("frame_0002.png"));
    }
    for (const char* name : {"frame_0000.png", "frame_0001.png", "frame_0002.png"}) {
        if (!nodes && std::string(name) != "frame_0000.png")
            continue;
        std::string error;
        EXPECT_TRUE(check_writable(path(name), &error)) << error;
        ASSERT_TRUE(write_file_atomic(path(name), std::string(name), &error)) << error;
        EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(path(name)))) << name;
        EXPECT_EQ(read(path(name)), name);
    }
    EXPECT_EQ(read(path("victim")), "precious");
    if (nodes) {
        EXPECT_TRUE(fs::is_character_file(path("null")));
        EXPECT_TRUE(fs::is_block_file(path("disk")));
    }
}

// A path the user named (--report): a FIFO or character device is written in place,
// never blocking for good; a block device is refused.
TEST_F(FilesTest, ANamedFifoWithNoReaderIsAnErrorAtOnce) {
    ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0);
    std::string error;
    EXPECT_FALSE(check_writable(path("pipe"), &error, OutputName::Named));
    EXPECT_EQ(error, "cannot write " + path("pipe") +
                         ": is a FIFO with no reader: start what "
                         "reads it first");
    EXPECT_FALSE(write_file_atomic(path("pipe"), std::string("x"), &error, OutputName::Named));
    EXPECT_NE(error.find("is a FIFO with no reader"), std::string::npos) << error;
    EXPECT_TRUE(fs::is_fifo(path("pipe")));
}

TEST_F(FilesTest, ANamedFifoWhoseReaderTakesNothingFailsAfterTheStallLimit) {
    ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0);
    const int reader = ::open(path("pipe").c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    ASSERT_GE(reader, 0);
    const int saved = set_output_stall_ms(100);
    std::string error;
    // More than a pipe's buffer (64 KiB on Linux): the rest waits for the reader.
    const bool written =
        write_file_atomic(path("pipe"), std::string(1 << 20, 'r'), &error, OutputName::Named);
    set_output_stall_ms(saved);
    ::close(reader);
    EXPECT_FALSE(written);
    EXPECT_EQ(error, "cannot write " + path("pipe") +
                         ": its reader took nothing for 100 ms: given up rather than wait forever");
}

TEST_F(FilesTest, ANamedFifoWhoseReaderLeavesFailsWithoutKillingTheProcess) {
    ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0);
    const int reader = ::open(path("pipe").c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    ASSERT_GE(reader, 0);
    // The reader leaves while the writer waits on a full pipe: SIGPIPE would kill
    // the test; the write fails with EPIPE instead.
    std::thread leaving([reader] {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        ::close(reader);
    });
    std::string error;
    EXPECT_FALSE(
        write_file_atomic(path("pipe"), std::string(1 << 20, 'r'), &error, OutputName::Named));
    leaving.join();
    EXPECT_EQ(error, "cannot write " + path("pipe") + ": " + std::strerror(EPIPE));
}

TEST_F(FilesTest, ANamedBlockDeviceIsRefusedBeforeItIsOpened) {
    // 240, 200: a number of the range left to local use, which no driver holds here,
    // so an open would fail with ENXIO: the refusal comes first, from its kind.
    if (::mknod(path("disk").c_str(), S_IFBLK | 0600, makedev(240, 200)) != 0)
        GTEST_SKIP() << "cannot create device nodes here";
    fs::create_symlink(path("disk"), path("link"));
    for (const char* name : {"disk", "link"}) {
        const std::string expected = "cannot write " + path(name) +
                                     ": is a block device: refused, writing would overwrite "
                                     "what it holds";
        std::string error;
        EXPECT_FALSE(check_writable(path(name), &error, OutputName::Named));
        EXPECT_EQ(error, expected);
        EXPECT_FALSE(write_file_atomic(path(name), std::string("x"), &error, OutputName::Named));
        EXPECT_EQ(error, expected);
    }
    EXPECT_TRUE(fs::is_block_file(path("disk")));
    EXPECT_TRUE(fs::is_symlink(path("link")));
}

TEST_F(FilesTest, ANamedRegularFileOrSymlinkIsReplacedAsAMadeNameIs) {
    std::ofstream(path("victim")) << "precious";
    fs::create_symlink(path("victim"), path("report.json"));
    std::string error;
    ASSERT_TRUE(
        write_file_atomic(path("report.json"), std::string("{}"), &error, OutputName::Named))
        << error;
    EXPECT_EQ(read(path("victim")), "precious");
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(path("report.json"))));
}

// `--report /dev/stdout` with stdout redirected to a file: /dev/stdout is a link to
// /proc/self/fd/1, which leads to the regular file. Replacing it by a rename, as any
// other named symlink is, replaced the link in /dev itself (as root); it is refused,
// and the file and the link are left as they are. Before: the link was replaced.
TEST_F(FilesTest, ADescriptorsLinkToARegularFileIsRefusedNotReplaced) {
    std::ofstream(path("redirected")) << "kept";
    const int fd = ::open(path("redirected").c_str(), O_WRONLY | O_CLOEXEC);
    ASSERT_GE(fd, 0);
    fs::create_symlink("/proc/self/fd/" + std::to_string(fd), path("stdout"));
    for (const std::string& name : {path("stdout"), "/dev/fd/" + std::to_string(fd)}) {
        std::string error;
        EXPECT_FALSE(write_file_atomic(name, std::string("{}"), &error, OutputName::Named)) << name;
        EXPECT_NE(error.find("is a descriptor's link to a regular file"), std::string::npos)
            << error;
        EXPECT_FALSE(check_writable(name, &error, OutputName::Named)) << name;
        GrowingFile report;
        EXPECT_FALSE(report.open(name, "{", "}", &error)) << name;
    }
    ::close(fd);
    EXPECT_TRUE(fs::is_symlink(fs::symlink_status(path("stdout"))));
    EXPECT_EQ(read(path("redirected")), "kept");
}

// A folder swapped for a symlink outside between the confined resolution and the
// open (a rename race, made deterministic by the hook): the answer must not say
// whether the name exists outside. Before (issue 20): "no such file" for a missing
// name, "is outside" for an existing one. With openat2 and without (the fallback).
TEST_F(FilesTest, AFolderSwappedForALinkOutsideTellsNothingOfWhatIsOutside) {
    fs::create_directories(dir_ / "shared" / "sub");
    fs::create_directories(dir_ / "outside");
    std::ofstream(path("outside/secret.obj")) << "SECRET";
    std::ofstream(path("shared/sub/inside.obj")) << "inside";
    Confinement confinement;
    std::string error;
    ASSERT_TRUE(Confinement::create(path("shared"), &confinement, &error)) << error;
    auto swap = [&] {
        fs::rename(dir_ / "shared" / "sub", dir_ / "shared" / "away");
        fs::create_directory_symlink(dir_ / "outside", dir_ / "shared" / "sub");
    };
    auto restore = [&] {
        fs::remove(dir_ / "shared" / "sub");
        fs::rename(dir_ / "shared" / "away", dir_ / "shared" / "sub");
    };
    for (const bool openat2 : {true, false}) {
        const bool saved = set_confined_openat2(openat2);
        set_confined_open_hook(swap);
        std::vector<std::string> answers;
        for (const char* name : {"secret.obj", "missing.obj"}) {
            std::string bytes, why;
            EXPECT_FALSE(
                read_regular_file(path("shared/sub/") + name, 1000, &bytes, &why, confinement))
                << name;
            EXPECT_EQ(bytes, "");
            answers.push_back(why);
            restore();
        }
        set_confined_open_hook(nullptr);
        set_confined_openat2(saved);
        EXPECT_EQ(answers[0], confinement.outside()) << "openat2: " << openat2;
        EXPECT_EQ(answers[1], confinement.outside()) << "openat2: " << openat2;
        // Unswapped, the folder's own files read, and a missing one is missing.
        std::string bytes, why;
        EXPECT_TRUE(
            read_regular_file(path("shared/sub/inside.obj"), 1000, &bytes, &why, confinement))
            << why;
        EXPECT_FALSE(
            read_regular_file(path("shared/sub/missing.obj"), 1000, &bytes, &why, confinement));
        EXPECT_EQ(why, "no such file");
    }
}

} // namespace
} // namespace lanterne

// GrowingFile (issue 20): a document that grows by entries before a fixed tail, whole
// after every entry, a regular file replaced (never written through), a device or FIFO
// streamed without waiting for a reader.
#include "base/files.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace lanterne {
namespace {

namespace fs = std::filesystem;

std::string read_all(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

TEST(GrowingFile, HoldsHeadEntriesAndTailAfterEveryEntry) {
    test::TempDir dir;
    const std::string path = dir.path("list.txt");
    GrowingFile file;
    std::string error;
    ASSERT_TRUE(file.open(path, "[", "]\n", &error)) << error;
    EXPECT_EQ(read_all(path), "[]\n");
    ASSERT_TRUE(file.append("1", &error)) << error;
    EXPECT_EQ(read_all(path), "[1]\n");
    ASSERT_TRUE(file.append(",22", &error)) << error;
    EXPECT_EQ(read_all(path), "[1,22]\n");
    ASSERT_TRUE(file.close(&error)) << error;
    EXPECT_EQ(read_all(path), "[1,22]\n");
    // Head and tail once, each entry with a tail: 1 + 2 + (1 + 2) + (3 + 2).
    EXPECT_EQ(file.bytes_written(), 11u);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path(".")), fs::directory_iterator{}), 1)
        << "no temporary left";
}

TEST(GrowingFile, ReplacesASymlinkAtTheTargetAndLeavesWhatItNamed) {
    test::TempDir dir;
    std::ofstream(dir.path("victim")) << "precious";
    fs::create_symlink(dir.path("victim"), dir.path("report.json"));
    GrowingFile file;
    std::string error;
    ASSERT_TRUE(file.open(dir.path("report.json"), "[", "]", &error)) << error;
    ASSERT_TRUE(file.append("1", &error)) << error;
    ASSERT_TRUE(file.close(&error)) << error;
    EXPECT_FALSE(fs::is_symlink(dir.path("report.json")));
    EXPECT_EQ(read_all(dir.path("report.json")), "[1]");
    EXPECT_EQ(read_all(dir.path("victim")), "precious");
}

TEST(GrowingFile, StreamsIntoAFifoWithItsTailAtTheEnd) {
    test::TempDir dir;
    const std::string pipe = dir.path("pipe");
    ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0);
    int reader = ::open(pipe.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    ASSERT_GE(reader, 0);
    std::string error;
    {
        GrowingFile file;
        ASSERT_TRUE(file.open(pipe, "[", "]", &error)) << error;
        EXPECT_TRUE(file.is_stream());
        ASSERT_TRUE(file.append("1", &error)) << error;
        ASSERT_TRUE(file.append(",2", &error)) << error;
    } // destroyed without close: the tail still comes
    char received[32] = {};
    const ssize_t n = ::read(reader, received, sizeof received);
    ::close(reader);
    EXPECT_EQ(std::string(received, n > 0 ? std::size_t(n) : 0), "[1,2]");
    EXPECT_TRUE(fs::is_fifo(pipe));
}

TEST(GrowingFile, AFifoWithoutAReaderIsAnErrorNotAWait) {
    test::TempDir dir;
    const std::string pipe = dir.path("pipe");
    ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0);
    GrowingFile file;
    std::string error;
    EXPECT_FALSE(file.open(pipe, "[", "]", &error));
    EXPECT_NE(error.find("cannot write " + pipe + ": "), std::string::npos) << error;
    EXPECT_TRUE(fs::is_fifo(pipe));
}

TEST(GrowingFile, ABlockDeviceIsRefused) {
    test::TempDir dir;
    const std::string device = dir.path("loop");
    // Our own node of /dev/loop0 (7, 0): nothing is written to it either way.
    if (::mknod(device.c_str(), S_IFBLK | 0600, makedev(7, 0)) != 0)
        GTEST_SKIP() << "cannot create device nodes here";
    GrowingFile file;
    std::string error;
    EXPECT_FALSE(file.open(device, "[", "]", &error));
    EXPECT_NE(error.find("is a block device: refused"), std::string::npos) << error;
    EXPECT_TRUE(fs::is_block_file(device));
}

TEST(GrowingFile, ACharacterDeviceIsStreamedAndStaysADevice) {
    test::TempDir dir;
    const std::string null = dir.path("null");
    if (::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0)
        GTEST_SKIP() << "cannot create device nodes here";
    GrowingFile file;
    std::string error;
    ASSERT_TRUE(file.open(null, "[", "]", &error)) << error;
    EXPECT_TRUE(file.is_stream());
    ASSERT_TRUE(file.append("1", &error)) << error;
    ASSERT_TRUE(file.close(&error)) << error;
    EXPECT_TRUE(fs::is_character_file(null));
}

} // namespace
} // namespace lanterne

// The one atomic writer: every output file goes through write_file_atomic.
#include "core/files.h"
#include "temp_file.h"

#include <gtest/gtest.h>

#include <unistd.h>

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

} // namespace
} // namespace lanterne

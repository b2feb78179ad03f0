// Scratch files and folders for tests, removed when the test is done: unique
// per process, call and random draw, so tests may run at once.
#pragma once

#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <system_error>

#include <unistd.h>

namespace lanterne::test {

class TempFile {
  public:
    explicit TempFile(const std::string& text) {
        static std::atomic<int> counter{0};
        std::random_device rd;
        path_ = (std::filesystem::temp_directory_path() /
                 ("lanterne_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) +
                  "_" + std::to_string(rd()) + ".json"))
                    .string();
        std::ofstream out(path_, std::ios::binary);
        out << text;
    }
    ~TempFile() {
        std::error_code ec;
        std::filesystem::remove(path_, ec);
    }
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;
    const std::string& path() const { return path_; }

  private:
    std::string path_;
};

// A fresh directory under the system temp dir, removed with everything in it.
class TempDir {
  public:
    TempDir() {
        static std::atomic<int> counter{0};
        std::random_device rd;
        root_ = std::filesystem::temp_directory_path() /
                ("lanterne_test_dir_" + std::to_string(::getpid()) + "_" +
                 std::to_string(counter++) + "_" + std::to_string(rd()));
        std::filesystem::create_directories(root_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(root_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    const std::filesystem::path& root() const { return root_; }
    std::string path(const std::string& relative) const { return (root_ / relative).string(); }
    // Writes `text` to `relative` (folders made as needed); returns its path.
    std::string write(const std::string& relative, const std::string& text) const {
        std::filesystem::path p = root_ / relative;
        std::filesystem::create_directories(p.parent_path());
        std::ofstream out(p, std::ios::binary);
        out << text;
        return p.string();
    }

  private:
    std::filesystem::path root_;
};

} // namespace lanterne::test

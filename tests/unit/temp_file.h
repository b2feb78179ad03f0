// A scene or capture script written to a fresh temporary file, removed when the
// test is done: unique per process, call and random draw, so tests may run at once.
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

} // namespace lanterne::test

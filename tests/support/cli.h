// Running the `lanterne` binary from tests: exit status and everything it printed.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace lanterne::cli_test {

namespace fs = std::filesystem;

struct Result {
    int status = -1;
    std::string output; // stdout and stderr together
};

// A shell command line, its stderr with its stdout.
inline Result run_command(const std::string& command_line) {
    std::string command = command_line + " 2>&1";
    Result result;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe)
        return result;
    std::array<char, 4096> buffer;
    while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe))
        result.output.append(buffer.data(), n);
    int status = pclose(pipe);
    result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

inline Result run(const std::string& arguments, const std::string& environment = "") {
    return run_command(environment + " " + LANTERNE_BINARY + " " + arguments);
}

inline std::string data(const std::string& relative) {
    return std::string(LANTERNE_TEST_DATA) + "/" + relative;
}

inline std::string source(const std::string& relative) {
    return std::string(LANTERNE_SOURCE_DIR) + "/" + relative;
}

// A scratch directory per test, removed afterwards.
class Scratch : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("lanterne-cli-" +
                std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
                std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& text) {
        fs::path p = dir_ / name;
        std::ofstream(p) << text;
        return p.string();
    }
    fs::path dir_;
};

#define EXPECT_CONTAINS(haystack, needle)                                                          \
    EXPECT_NE((haystack).find(needle), std::string::npos)                                          \
        << "expected \"" << (needle) << "\" in:\n"                                                 \
        << (haystack)

} // namespace lanterne::cli_test

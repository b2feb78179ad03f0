#include "screenshot.h"
#include "say.h"

#include "base/files.h"
#include "gl/gl.h"
#include "io/image_file.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

namespace lanterne::app {

namespace {

// To the millisecond, and numbered when that name is taken (two in one millisecond,
// or a clock set back).
std::string screenshot_name() {
    const auto now = std::chrono::system_clock::now();
    const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
    const long long milliseconds =
        std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() %
        1000;
    char stem[64];
    std::strftime(stem, sizeof stem, "screenshot-%Y%m%d-%H%M%S", std::localtime(&seconds));
    char with_ms[80];
    std::snprintf(with_ms, sizeof with_ms, "%s-%03lld", stem, milliseconds);
    return first_unused_name(with_ms, ".png");
}

} // namespace

void save_screenshot(int width, int height) {
    std::vector<std::uint8_t> pixels(std::size_t(width) * height * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    std::vector<std::uint8_t> flipped(pixels.size());
    std::size_t row = std::size_t(width) * 4;
    for (int y = 0; y < height; ++y)
        std::copy_n(pixels.begin() + y * row, row, flipped.begin() + (height - 1 - y) * row);
    std::string name = screenshot_name(), error;
    if (write_png_atomic(name, width, height, 4, flipped.data(), &error))
        say(stderr, "lanterne play: saved %s\n", name.c_str());
    else
        say(stderr, "lanterne play: %s\n", error.c_str());
}

} // namespace lanterne::app

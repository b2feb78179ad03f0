// Shared pieces of the GL tests: one hidden context for the whole binary,
// off-screen rendering of a scene, and image comparison with thresholds.
#pragma once

#include "frontend/frontend.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lanterne::test {

struct Picture {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba; // top row first
    int at(int x, int y, int channel) const {
        return rgba[(std::size_t(y) * width + x) * 4 + channel];
    }
};

// Loads a scene (both phases) and fails the test on any error.
Scene load(const std::string& path);
std::string source_path(const std::string& relative); // relative to the repository
std::string data_path(const std::string& relative);   // relative to tests/data

// A tier's settings without mipmaps, as the reference samples textures: what a
// comparison with the reference measures.
RenderSettings tier(Quality quality);

// Renders one frame off-screen into an 8-bit target (GL_SRGB8_ALPHA8 when the
// scene's output is sRGB, else GL_RGBA8) with the given settings;
// `stats`, when given, receives the renderer's counters.
Picture render_frame(const Scene& scene, const RenderSettings& settings, const FrameView& view,
                     const RenderToggles& toggles = {}, FrameStats* stats = nullptr);
// The same frame into a float (RGBA32F) target, top row first: NaN and Inf
// survive there, where an 8-bit target would have stored them as some byte.
std::vector<float> render_frame_float(const Scene& scene, const RenderSettings& settings,
                                      const FrameView& view, const RenderToggles& toggles = {});
// Renders `scene` at `time` off-screen into an RGBA8 target, with the scene's settings.
Picture render(const Scene& scene, double time, int width, int height,
               const RenderToggles& toggles = {});
// The pixels where `object` is visible: a render with every material black,
// that object's glowing white, and no lights.
std::vector<bool> object_mask(const Scene& scene, const std::string& object, int width, int height);

// Thresholds for images that must look the same (see golden_test.cpp for why).
constexpr double golden_max_mean = 0.5;
constexpr double golden_max_fraction_over_8 = 0.005;
constexpr int golden_max_difference = 64;

// report::compare_pixels over the color channels (see report::Channels), the figures
// under the names the GL tests use.
struct Difference {
    double mean = 0.0;        // mean absolute difference over R, G and B, in 8-bit levels
    int max = 0;              // largest channel difference
    double fraction_over = 0; // fraction of pixels with a channel differing by more than `over`
    std::size_t pixels_changed = 0;
};
Difference compare(const Picture& a, const Picture& b, int over = 8,
                   const std::vector<bool>* mask = nullptr);
// Writes a PNG under the test output directory; returns its path.
std::string save(const Picture& picture, const std::string& name);
// |a - b| amplified 8x, for looking at what changed.
Picture difference_image(const Picture& a, const Picture& b);
// Expects `a` and `b` to be the same picture within the golden thresholds (the same
// equation up to float rounding, which moves a few pixels by a level or two; reasons
// in golden_gl_test.cpp); saves both and their difference under `what` when not.
void expect_same(const Picture& a, const Picture& b, const std::string& what);

} // namespace lanterne::test

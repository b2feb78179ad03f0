#include "report/report.h"

#include <algorithm>
#include <cstdlib>

namespace lanterne::report {

using nlohmann::json;

PixelFigures compare_pixels(const std::vector<std::uint8_t>& expected,
                            const std::vector<std::uint8_t>& actual, Channels channels, int beyond,
                            const std::vector<bool>* mask, std::vector<int>* pixel_max) {
    PixelFigures out;
    const std::size_t pixels = std::min(expected.size(), actual.size()) / 4;
    const int read = int(channels);
    if (pixel_max)
        pixel_max->assign(pixels, 0);
    double sum = 0.0;
    for (std::size_t p = 0; p < pixels; ++p) {
        if (mask && !(p < mask->size() && (*mask)[p]))
            continue;
        ++out.pixels;
        int worst = 0;
        for (int c = 0; c < read; ++c) {
            int d = std::abs(int(expected[p * 4 + c]) - int(actual[p * 4 + c]));
            worst = std::max(worst, d);
            sum += d;
        }
        out.max_diff = std::max(out.max_diff, worst);
        out.pixels_beyond += worst > beyond;
        out.pixels_changed += worst > 0;
        if (pixel_max)
            (*pixel_max)[p] = worst;
    }
    if (out.pixels) {
        out.mean_diff = sum / double(out.pixels * std::size_t(read));
        out.fraction_beyond = double(out.pixels_beyond) / double(out.pixels);
    }
    return out;
}

ImageDiff diff_images(const Image& expected, const Image& actual, const DiffLimits& limits,
                      Channels channels) {
    ImageDiff out;
    if (expected.width != actual.width || expected.height != actual.height) {
        out.reason = "expected " + std::to_string(expected.width) + "x" +
                     std::to_string(expected.height) + ", got " + std::to_string(actual.width) +
                     "x" + std::to_string(actual.height);
        return out;
    }
    std::vector<int> pixel_max;
    const PixelFigures figures =
        compare_pixels(expected.rgba, actual.rgba, channels, limits.max_diff, nullptr, &pixel_max);
    out.comparable = true;
    out.pixels = std::size_t(expected.width) * std::size_t(expected.height);
    out.max_diff = figures.max_diff;
    out.mean_diff = figures.mean_diff;
    out.pixels_beyond = figures.pixels_beyond;
    out.fraction_beyond = figures.fraction_beyond;
    out.difference.resize(out.pixels * 4);
    for (std::size_t p = 0; p < out.pixels; ++p) {
        std::uint8_t* shown = &out.difference[p * 4];
        if (pixel_max[p] > limits.max_diff) {
            shown[0] = 255, shown[1] = 0, shown[2] = 0;
        } else {
            // A quarter of the expected image for context; a difference of one
            // level lifts the pixel by 32 so that it cannot be missed.
            for (int c = 0; c < 3; ++c)
                shown[c] =
                    std::uint8_t(std::min(255, expected.rgba[p * 4 + c] / 4 +
                                                   (pixel_max[p] ? 64 + 32 * pixel_max[p] : 0)));
        }
        shown[3] = 255;
    }
    out.within = out.fraction_beyond <= limits.max_fraction;
    return out;
}

json image_diff_json(const std::string& name, const ImageDiff& diff,
                     const std::string& difference_file) {
    if (!diff.comparable)
        return {{"name", name}, {"status", "size mismatch"}, {"reason", diff.reason}};
    return {{"name", name},
            {"status", diff.within ? "pass" : "fail"},
            {"max_diff", diff.max_diff},
            {"mean_diff", diff.mean_diff},
            {"pixels", diff.pixels},
            {"pixels_beyond", diff.pixels_beyond},
            {"fraction_beyond", diff.fraction_beyond},
            {"difference", difference_file.empty() ? json(nullptr) : json(difference_file)}};
}

} // namespace lanterne::report

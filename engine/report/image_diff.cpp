#include "report/report.h"

#include <algorithm>
#include <cstdlib>

namespace lanterne::report {

using nlohmann::json;

ImageDiff diff_images(const Image& expected, const Image& actual, const DiffLimits& limits) {
    ImageDiff out;
    if (expected.width != actual.width || expected.height != actual.height) {
        out.reason = "expected " + std::to_string(expected.width) + "x" +
                     std::to_string(expected.height) + ", got " + std::to_string(actual.width) +
                     "x" + std::to_string(actual.height);
        return out;
    }
    out.comparable = true;
    out.pixels = std::size_t(expected.width) * std::size_t(expected.height);
    out.difference.resize(out.pixels * 4);
    double sum = 0.0;
    for (std::size_t p = 0; p < out.pixels; ++p) {
        int pixel_max = 0;
        for (int c = 0; c < 4; ++c) {
            int d = std::abs(int(expected.rgba[p * 4 + c]) - int(actual.rgba[p * 4 + c]));
            pixel_max = std::max(pixel_max, d);
            sum += d;
        }
        out.max_diff = std::max(out.max_diff, pixel_max);
        std::uint8_t* shown = &out.difference[p * 4];
        if (pixel_max > limits.max_diff) {
            ++out.pixels_beyond;
            shown[0] = 255, shown[1] = 0, shown[2] = 0;
        } else {
            // A quarter of the expected image for context; a difference of one
            // level lifts the pixel by 32 so that it cannot be missed.
            for (int c = 0; c < 3; ++c)
                shown[c] = std::uint8_t(std::min(255, expected.rgba[p * 4 + c] / 4 +
                                                          (pixel_max ? 64 + 32 * pixel_max : 0)));
        }
        shown[3] = 255;
    }
    out.mean_diff = out.pixels ? sum / double(out.pixels * 4) : 0.0;
    out.fraction_beyond = out.pixels ? double(out.pixels_beyond) / double(out.pixels) : 0.0;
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

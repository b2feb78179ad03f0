#include "image_comparison.h"
#include "say.h"

#include "base/files.h"
#include "io/image_file.h"
#include "io/io.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace lanterne::app {

namespace fs = std::filesystem;

const OptionSpec& max_diff_option() {
    static const OptionSpec option{
        "--max-diff", true, false,
        "levels (0 to 255) a channel may differ before its pixel fails (default 0)"};
    return option;
}

const OptionSpec& max_fraction_option() {
    static const OptionSpec option{
        "--max-fraction", true, false,
        "share of pixels (0 to 1) that may fail before the image fails (default 0)"};
    return option;
}

bool limits_from_args(const Args& args, const char* command, report::DiffLimits* limits) {
    if (!whole_option(args, "--max-diff", 0, 255, &limits->max_diff)) {
        say(stderr,
            "lanterne %s: --max-diff: expected a whole number of levels from 0 "
            "to 255, got \"%s\"\n",
            command, args.value("--max-diff", "").c_str());
        return false;
    }
    if (args.has("--max-fraction") &&
        (!parse_double(args.value("--max-fraction", ""), &limits->max_fraction) ||
         limits->max_fraction < 0.0 || limits->max_fraction > 1.0)) {
        say(stderr,
            "lanterne %s: --max-fraction: expected a share from 0 to 1 (0.001: one "
            "pixel in a thousand), got \"%s\"\n",
            command, args.value("--max-fraction", "").c_str());
        return false;
    }
    return true;
}

namespace {

// One image of a pair, or why it cannot be read (bad input, not a difference).
bool read_png(const std::string& path, long long max_pixels, Image* image, std::string* error) {
    Diagnostics diag;
    *image = load_image(path, path, "", diag, {}, max_pixels);
    if (diag.empty())
        return true;
    *error = diag.to_string();
    while (!error->empty() && error->back() == '\n')
        error->pop_back();
    return false;
}

// Both images of the pair, or why one cannot be read. Their headers first: a pair
// whose sizes differ needs no pixel (`expected` and `actual` then hold the sizes
// alone), and one over the limit is refused before either is decoded.
bool read_pair(const ImagePair& pair, long long max_pixels, Image* expected, Image* actual,
               std::string* error) {
    std::string why; // a header that does not read: read_png says why, as for any image
    int ew = 0, eh = 0, aw = 0, ah = 0;
    if (read_image_size(pair.expected, {}, &ew, &eh, &why) &&
        read_image_size(pair.actual, {}, &aw, &ah, &why)) {
        if (ew != aw || eh != ah) {
            *expected = Image{ew, eh, {}};
            *actual = Image{aw, ah, {}};
            return true;
        }
        const long long pixels = static_cast<long long>(ew) * eh;
        if (pixels > max_pixels)
            return read_png(pair.expected, max_pixels, expected, error); // refused by its size
    }
    return read_png(pair.expected, max_pixels, expected, error) &&
           read_png(pair.actual, max_pixels, actual, error);
}

// A pair with no image on one side: a failure, and no difference image.
nlohmann::json unpaired_entry(const ImagePair& pair) {
    const bool missing = pair.actual.empty();
    say(stdout, "%s: %s\n", pair.name.c_str(),
        missing ? "missing: no actual image to compare with the expected one"
                : "unexpected: no expected image (add it to the expected images "
                  "once it is right)");
    auto path_or_null = [](const std::string& path) {
        return path.empty() ? nlohmann::json(nullptr) : nlohmann::json(path);
    };
    return {{"name", pair.name},
            {"status", missing ? "missing" : "unexpected"},
            {"expected", path_or_null(pair.expected)},
            {"actual", path_or_null(pair.actual)}};
}

// Both images of the pair compared, its line printed and its difference image
// written where it fails; `entry` its summary. exit_ok whether it passed or not.
int compare_pair(const ImagePair& pair, const CompareOptions& options, const char* command,
                 const fs::path& difference_file, bool* failed, nlohmann::json* entry) {
    Image expected, actual;
    std::string error;
    std::error_code ec;
    if (!read_pair(pair, options.max_image_pixels, &expected, &actual, &error)) {
        // The images' Diagnostics, one line each, their fields escaped already.
        say_text(stderr, "lanterne " + std::string(command) + ": " + error + "\n");
        return exit_bad_input;
    }
    report::ImageDiff diff = report::diff_images(expected, actual, options.limits);
    std::string written;
    *failed = !diff.within;
    if (!diff.within && diff.comparable) {
        fs::create_directories(options.difference_dir, ec);
        if (!write_png_atomic(difference_file.string(), expected.width, expected.height, 4,
                              diff.difference.data(), &error)) {
            say(stderr, "lanterne %s: %s\n", command, error.c_str());
            return exit_failure;
        }
        written = difference_file.string();
    }
    // The folder shows the differences of this run only: none is left from an
    // earlier one for an image that passes now or fails without one (sizes differ).
    if (written.empty())
        fs::remove(difference_file, ec);
    if (diff.comparable)
        say(stdout, "%s: %s  max %d  mean %.4f  beyond %zu of %zu pixels (%.6f)%s%s\n",
            pair.name.c_str(), diff.within ? "pass" : "FAIL", diff.max_diff, diff.mean_diff,
            diff.pixels_beyond, diff.pixels, diff.fraction_beyond,
            written.empty() ? "" : "  difference: ", written.c_str());
    else
        say(stdout, "%s: FAIL  sizes differ: %s\n", pair.name.c_str(), diff.reason.c_str());
    *entry = report::image_diff_json(pair.name, diff, written);
    (*entry)["expected"] = pair.expected;
    (*entry)["actual"] = pair.actual;
    return exit_ok;
}

} // namespace

int compare_images(const std::vector<ImagePair>& pairs, const CompareOptions& options,
                   const char* command) {
    nlohmann::json images = nlohmann::json::array();
    std::size_t failing = 0;
    std::error_code ec;
    for (const ImagePair& pair : pairs) {
        const fs::path difference_file = options.difference_dir / (pair.name + "_diff.png");
        if (pair.expected.empty() || pair.actual.empty()) {
            images.push_back(unpaired_entry(pair));
            ++failing;
            fs::remove(difference_file, ec); // an earlier run's, now out of date
            continue;
        }
        bool failed = false;
        nlohmann::json entry;
        if (int status = compare_pair(pair, options, command, difference_file, &failed, &entry);
            status != exit_ok)
            return status;
        failing += failed;
        images.push_back(entry);
    }
    nlohmann::json summary = {
        {"expected", options.expected_label},
        {"actual", options.actual_label},
        {"limits",
         {{"max_diff", options.limits.max_diff}, {"max_fraction", options.limits.max_fraction}}},
        {"images", images},
        {"failing", failing},
        {"within_limits", failing == 0}};
    fs::path summary_dir = fs::path(options.summary_path).parent_path();
    if (!summary_dir.empty())
        fs::create_directories(summary_dir, ec);
    std::string error;
    if (!report::write_json(options.summary_path, summary, &error, options.summary_name)) {
        say(stderr, "lanterne %s: %s\n", command, error.c_str());
        return exit_failure;
    }
    say(stdout,
        "%zu image%s compared, %zu beyond the limits (--max-diff %d --max-fraction %g); "
        "summary %s\n",
        pairs.size(), pairs.size() == 1 ? "" : "s", failing, options.limits.max_diff,
        options.limits.max_fraction, options.summary_path.c_str());
    return failing == 0 ? exit_ok : exit_failure;
}

} // namespace lanterne::app

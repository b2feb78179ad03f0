// lanterne compare and merge-reports: captures as regression tests, and
// captures spread over machines joined again.
#include "app.h"

#include "base/files.h"
#include "io/image_file.h"
#include "report/report.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <set>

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
        std::fprintf(stderr,
                     "lanterne %s: --max-diff: expected a whole number of levels from 0 "
                     "to 255, got \"%s\"\n",
                     command, args.value("--max-diff", "").c_str());
        return false;
    }
    if (args.has("--max-fraction") &&
        (!parse_double(args.value("--max-fraction", ""), &limits->max_fraction) ||
         limits->max_fraction < 0.0 || limits->max_fraction > 1.0)) {
        std::fprintf(stderr,
                     "lanterne %s: --max-fraction: expected a share from 0 to 1 (0.001: one "
                     "pixel in a thousand), got \"%s\"\n",
                     command, args.value("--max-fraction", "").c_str());
        return false;
    }
    return true;
}

namespace {

// One image of a pair, or why it cannot be read (bad input, not a difference).
bool read_png(const std::string& path, Image* image, std::string* error) {
    Diagnostics diag;
    // Captures go up to 16384x16384 (--size): compare takes what capture writes.
    *image = load_image(path, path, "", diag, {}, 16384LL * 16384);
    if (diag.empty())
        return true;
    *error = diag.to_string();
    while (!error->empty() && error->back() == '\n')
        error->pop_back();
    return false;
}

} // namespace

int compare_images(const std::vector<ImagePair>& pairs, const CompareOptions& options,
                   const char* command) {
    nlohmann::json images = nlohmann::json::array();
    std::size_t failing = 0;
    std::string error;
    std::error_code ec;
    for (const ImagePair& pair : pairs) {
        const fs::path difference_file = options.difference_dir / (pair.name + "_diff.png");
        if (pair.expected.empty() || pair.actual.empty()) {
            const bool missing = pair.actual.empty();
            std::printf("%s: %s\n", pair.name.c_str(),
                        missing ? "missing: no actual image to compare with the expected one"
                                : "unexpected: no expected image (add it to the expected images "
                                  "once it is right)");
            auto path_or_null = [](const std::string& path) {
                return path.empty() ? nlohmann::json(nullptr) : nlohmann::json(path);
            };
            images.push_back({{"name", pair.name},
                              {"status", missing ? "missing" : "unexpected"},
                              {"expected", path_or_null(pair.expected)},
                              {"actual", path_or_null(pair.actual)}});
            ++failing;
            fs::remove(difference_file, ec); // an earlier run's, now out of date
            continue;
        }
        Image expected, actual;
        if (!read_png(pair.expected, &expected, &error) ||
            !read_png(pair.actual, &actual, &error)) {
            std::fprintf(stderr, "lanterne %s: %s\n", command, error.c_str());
            return exit_bad_input;
        }
        report::ImageDiff diff = report::diff_images(expected, actual, options.limits);
        std::string written;
        if (!diff.within) {
            ++failing;
            if (diff.comparable) {
                fs::create_directories(options.difference_dir, ec);
                if (!write_png_atomic(difference_file.string(), expected.width, expected.height, 4,
                                      diff.difference.data(), &error)) {
                    std::fprintf(stderr, "lanterne %s: %s\n", command, error.c_str());
                    return exit_failure;
                }
                written = difference_file.string();
            }
        }
        // The folder shows the differences of this run only: none is left from an
        // earlier one for an image that passes now or fails without one (sizes differ).
        if (written.empty())
            fs::remove(difference_file, ec);
        if (diff.comparable)
            std::printf("%s: %s  max %d  mean %.4f  beyond %zu of %zu pixels (%.6f)%s%s\n",
                        pair.name.c_str(), diff.within ? "pass" : "FAIL", diff.max_diff,
                        diff.mean_diff, diff.pixels_beyond, diff.pixels, diff.fraction_beyond,
                        written.empty() ? "" : "  difference: ", written.c_str());
        else
            std::printf("%s: FAIL  sizes differ: %s\n", pair.name.c_str(), diff.reason.c_str());
        nlohmann::json entry = report::image_diff_json(pair.name, diff, written);
        entry["expected"] = pair.expected;
        entry["actual"] = pair.actual;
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
    if (!report::write_json(options.summary_path, summary, &error)) {
        std::fprintf(stderr, "lanterne %s: %s\n", command, error.c_str());
        return exit_failure;
    }
    std::printf("%zu image%s compared, %zu beyond the limits (--max-diff %d --max-fraction %g); "
                "summary %s\n",
                pairs.size(), pairs.size() == 1 ? "" : "s", failing, options.limits.max_diff,
                options.limits.max_fraction, options.summary_path.c_str());
    return failing == 0 ? exit_ok : exit_failure;
}

namespace {

const CommandSpec& compare_spec() {
    static const CommandSpec spec{
        "compare",
        "EXPECTED ACTUAL [--max-diff N] [--max-fraction F] [--diff-dir DIR] [--json FILE]",
        "Compares two PNGs, or two capture folders image by image (each PNG of either\n"
        "folder by name; one missing on either side fails). Prints per image the largest\n"
        "and the mean channel difference in levels of 255 and the share of pixels beyond\n"
        "--max-diff; writes a difference image NAME_diff.png of each failing image and a\n"
        "JSON summary. Exit status 0 within the limits, 1 beyond them, 2 on bad input.",
        2,
        2,
        {max_diff_option(),
         max_fraction_option(),
         {"--diff-dir", true, false,
          "where the difference images go (default: diff/ in the ACTUAL folder, or beside\n"
          "                          the ACTUAL image)"},
         {"--json", true, false, "the summary (default: DIFF_DIR/compare.json)"}}};
    return spec;
}

// The PNGs directly in `dir`, by stem.
std::map<std::string, std::string> pngs_in(const fs::path& dir) {
    std::map<std::string, std::string> found;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir))
        if (entry.is_regular_file() && has_extension(entry.path().string(), ".png"))
            found[entry.path().stem().string()] = entry.path().string();
    return found;
}

} // namespace

int run_compare(const std::vector<std::string>& argv) {
    int status = exit_ok;
    std::optional<Args> args = parse_args(compare_spec(), argv, &status);
    if (!args)
        return status;
    CompareOptions options;
    if (!limits_from_args(*args, "compare", &options.limits))
        return exit_bad_input;
    const fs::path expected = args->positional[0], actual = args->positional[1];
    for (const fs::path& p : {expected, actual})
        if (!fs::exists(p)) {
            std::fprintf(stderr, "lanterne compare: %s: no such file or folder\n", p.c_str());
            return exit_bad_input;
        }
    const bool folders = fs::is_directory(expected);
    if (folders != fs::is_directory(actual)) {
        std::fprintf(stderr,
                     "lanterne compare: %s is a %s and %s a %s: compare two PNGs or two "
                     "capture folders\n",
                     expected.c_str(), folders ? "folder" : "file", actual.c_str(),
                     folders ? "file" : "folder");
        return exit_bad_input;
    }
    std::vector<ImagePair> pairs;
    if (folders) {
        std::map<std::string, std::string> want = pngs_in(expected), got = pngs_in(actual);
        if (want.empty()) {
            std::fprintf(stderr, "lanterne compare: %s: no PNG in the expected folder\n",
                         expected.c_str());
            return exit_bad_input;
        }
        std::set<std::string> names;
        for (const auto& [name, path] : want)
            names.insert(name);
        for (const auto& [name, path] : got)
            names.insert(name);
        for (const std::string& name : names)
            pairs.push_back(
                {name, want.count(name) ? want[name] : "", got.count(name) ? got[name] : ""});
    } else {
        for (const fs::path& p : {expected, actual})
            if (!has_extension(p.string(), ".png")) {
                std::fprintf(stderr, "lanterne compare: %s: expected a .png file\n", p.c_str());
                return exit_bad_input;
            }
        pairs.push_back({actual.stem().string(), expected.string(), actual.string()});
    }
    options.difference_dir =
        args->value("--diff-dir", ((folders ? actual : actual.parent_path()) / "diff").string());
    options.summary_path =
        args->value("--json", (options.difference_dir / "compare.json").string());
    options.expected_label = expected.string();
    options.actual_label = actual.string();
    return compare_images(pairs, options, "compare");
}

namespace {

const CommandSpec& merge_spec() {
    static const CommandSpec spec{
        "merge-reports",
        "REPORT.json... --out FILE.json [--without-timing]",
        "Joins the reports of a capture spread over runs (capture --frames A-B) into the\n"
        "report of the whole: the frames in order, checked to cover the whole list once,\n"
        "from runs of the same scene, settings and renderer. The result depends only on\n"
        "the frame entries, not on how the frames were split; --without-timing drops\n"
        "what differs between any two runs (gpu_ms, cpu_ms, reference_seconds), so that\n"
        "merged shards and a merged single run are byte for byte the same.",
        1,
        100000,
        {{"--out", true, false, "the merged report (required)"},
         {"--without-timing", false, false, "leave out gpu_ms, cpu_ms and reference_seconds"}}};
    return spec;
}

} // namespace

int run_merge_reports(const std::vector<std::string>& argv) {
    int status = exit_ok;
    std::optional<Args> args = parse_args(merge_spec(), argv, &status);
    if (!args)
        return status;
    if (args->value("--out", "").empty()) {
        std::fprintf(stderr, "lanterne merge-reports: --out FILE.json is required\n");
        return exit_bad_input;
    }
    std::vector<nlohmann::json> reports;
    for (const std::string& path : args->positional) {
        std::ifstream in(path);
        if (!in) {
            std::fprintf(stderr, "lanterne merge-reports: %s: cannot read\n", path.c_str());
            return exit_bad_input;
        }
        nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
        if (report.is_discarded()) {
            std::fprintf(stderr, "lanterne merge-reports: %s: not valid JSON\n", path.c_str());
            return exit_bad_input;
        }
        reports.push_back(std::move(report));
    }
    nlohmann::json merged;
    std::string error;
    if (!report::merge_capture_reports(args->positional, reports, args->has("--without-timing"),
                                       &merged, &error)) {
        std::fprintf(stderr, "lanterne merge-reports: %s\n", error.c_str());
        return exit_bad_input;
    }
    if (!report::write_json(args->value("--out", ""), merged, &error)) {
        std::fprintf(stderr, "lanterne merge-reports: %s\n", error.c_str());
        return exit_failure;
    }
    std::printf("%s: %zu frames from %zu report%s\n", args->value("--out", "").c_str(),
                merged["frames"].size(), reports.size(), reports.size() == 1 ? "" : "s");
    return exit_ok;
}

} // namespace lanterne::app

// lanterne compare: captures as regression tests.
#include "commands.h"
#include "image_comparison.h"
#include "options.h"
#include "say.h"

#include "base/run_files.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

namespace lanterne::app {

namespace fs = std::filesystem;

namespace {

const CommandSpec& compare_spec() {
    static const CommandSpec spec{
        "compare",
        "EXPECTED ACTUAL",
        "Compares two PNGs, or two capture folders image by image (each PNG of either\n"
        "folder by name; one missing on either side fails). Prints per image the largest\n"
        "and the mean channel difference in levels of 255 and the share of pixels beyond\n"
        "--max-diff; writes a difference image NAME_diff.png of each failing image and a\n"
        "JSON summary. Exit status 0 within the limits, 1 beyond them, 2 on bad input.\n"
        "Both headers are read first: images of different sizes are not decoded, and an\n"
        "image of more pixels than --max-image-pixels is refused (exit 2) before any is.",
        2,
        2,
        {max_diff_option(),
         max_fraction_option(),
         {"--diff-dir", true, false,
          "where the difference images go (default: diff/ in the ACTUAL folder, or beside\n"
          "                          the ACTUAL image)"},
         {"--json", true, false, "the summary (default: DIFF_DIR/compare.json)"},
         max_image_pixels_option()}};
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

// No difference image or summary may be one of the images compared, or another
// output: all are named before any is decoded.
bool outputs_clear(const std::vector<ImagePair>& pairs, const CompareOptions& options) {
    RunFiles files;
    for (const ImagePair& pair : pairs) {
        files.input(pair.expected, "the expected image");
        files.input(pair.actual, "the image compared");
    }
    for (const ImagePair& pair : pairs)
        files.output((options.difference_dir / (pair.name + "_diff.png")).string(),
                     "the difference image of \"" + pair.name + "\"");
    files.output(options.summary_path,
                 options.summary_name == OutputName::Named ? "--json" : "the summary");
    std::string error;
    if (files.check(&error))
        return true;
    say(stderr, "lanterne compare: %s\n", error.c_str());
    return false;
}

} // namespace

int run_compare(const std::vector<std::string>& argv) {
    int status = exit_ok;
    std::optional<Args> args = parse_args(compare_spec(), argv, &status);
    if (!args)
        return status;
    CompareOptions options;
    LoadOptions load; // --max-image-pixels, as the commands that load scenes read it
    if (!limits_from_args(*args, "compare", &options.limits) ||
        !load_options_from_args(*args, "compare", &load))
        return exit_bad_input;
    options.max_image_pixels = load.max_image_pixels;
    const fs::path expected = args->positional[0], actual = args->positional[1];
    for (const fs::path& p : {expected, actual})
        if (!fs::exists(p)) {
            say(stderr, "lanterne compare: %s: no such file or folder\n", p.c_str());
            return exit_bad_input;
        }
    const bool folders = fs::is_directory(expected);
    if (folders != fs::is_directory(actual)) {
        say(stderr,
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
            say(stderr, "lanterne compare: %s: no PNG in the expected folder\n", expected.c_str());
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
                say(stderr, "lanterne compare: %s: expected a .png file\n", p.c_str());
                return exit_bad_input;
            }
        pairs.push_back({actual.stem().string(), expected.string(), actual.string()});
    }
    options.difference_dir =
        args->value("--diff-dir", ((folders ? actual : actual.parent_path()) / "diff").string());
    options.summary_path =
        args->value("--json", (options.difference_dir / "compare.json").string());
    if (args->has("--json"))
        options.summary_name = OutputName::Named;
    if (!outputs_clear(pairs, options))
        return exit_bad_input;
    options.expected_label = expected.string();
    options.actual_label = actual.string();
    return compare_images(pairs, options, "compare");
}

} // namespace lanterne::app

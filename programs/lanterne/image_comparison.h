// Images compared within limits, pair by pair, with a difference image of each
// failing one and a JSON summary: `lanterne compare` and `capture --expect`.
#pragma once

#include "args.h"

#include "base/limits.h"
#include "report/report.h"

#include <filesystem>
#include <string>
#include <vector>

namespace lanterne::app {

struct ImagePair {
    std::string name;     // the stem, as the summary and the difference image name it
    std::string expected; // "" when there is no expected image
    std::string actual;   // "" when the expected image has no counterpart
};
struct CompareOptions {
    report::DiffLimits limits;
    std::filesystem::path difference_dir; // NAME_diff.png of each failing image
    std::string summary_path;             // the JSON summary
    // Named: --json gave summary_path; Made: the default in difference_dir.
    OutputName summary_name = OutputName::Made;
    std::string expected_label, actual_label;
    // The most pixels an image of a pair may decode to, checked from both headers
    // before either is decoded (a pair of different sizes decodes neither).
    long long max_image_pixels = kMaxImagePixels;
};
// --max-diff and --max-fraction.
const OptionSpec& max_diff_option();
const OptionSpec& max_fraction_option();
// The limits from those options; false after printing what is wrong.
bool limits_from_args(const Args& args, const char* command, report::DiffLimits* limits);
// Compares each pair, prints a line per image, writes each failing image's
// difference (and removes a stale one of an image that now passes) and the
// summary. exit_ok within the limits, exit_failure beyond them or with an image
// missing on either side, exit_bad_input when an image cannot be read.
int compare_images(const std::vector<ImagePair>& pairs, const CompareOptions& options,
                   const char* command);

} // namespace lanterne::app

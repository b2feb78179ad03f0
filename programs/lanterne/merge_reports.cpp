// lanterne merge-reports: captures spread over machines joined again.
#include "args.h"
#include "commands.h"
#include "say.h"

#include "base/run_files.h"
#include "report/report.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace lanterne::app {

namespace {

const CommandSpec& merge_spec() {
    static const CommandSpec spec{
        "merge-reports",
        "REPORT.json...",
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
        say(stderr, "lanterne merge-reports: --out FILE.json is required\n");
        return exit_bad_input;
    }
    const std::string out = args->value("--out", "");
    std::string error;
    RunFiles files;
    for (const std::string& path : args->positional)
        files.input(path, "the report");
    files.output(out, "--out");
    if (!files.check(&error)) {
        say(stderr, "lanterne merge-reports: %s\n", error.c_str());
        return exit_bad_input;
    }
    std::vector<nlohmann::json> reports;
    for (const std::string& path : args->positional) {
        nlohmann::json report;
        if (!report::read_report(path, &report, &error)) {
            say(stderr, "lanterne merge-reports: %s\n", error.c_str());
            return exit_bad_input;
        }
        reports.push_back(std::move(report));
    }
    nlohmann::json merged;
    if (!report::merge_capture_reports(args->positional, reports, args->has("--without-timing"),
                                       &merged, &error)) {
        say(stderr, "lanterne merge-reports: %s\n", error.c_str());
        return exit_bad_input;
    }
    if (!report::write_json(args->value("--out", ""), merged, &error)) {
        say(stderr, "lanterne merge-reports: %s\n", error.c_str());
        return exit_failure;
    }
    say(stdout, "%s: %zu frames from %zu report%s\n", args->value("--out", "").c_str(),
        merged["frames"].size(), reports.size(), reports.size() == 1 ? "" : "s");
    return exit_ok;
}

} // namespace lanterne::app

#include "bench.h"
#include "say.h"

#include "base/files.h"
#include "gl/gl.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

namespace lanterne::app {

namespace {

// The values the error is measured on: those of the output, as report::compare_frame
// and the reference take them (ErrorReport::space).
const char* error_space(const Scene& scene) {
    return scene.color.output == ColorEncoding::Srgb ? "srgb" : "linear";
}

// The rows, in the table's order, as the report's functions take them.
std::vector<const report::BenchRow*> rows_of(const std::vector<Setting>& settings) {
    std::vector<const report::BenchRow*> rows;
    for (const Setting& s : settings)
        rows.push_back(&s.row);
    return rows;
}

} // namespace

void print_notes(const Scene& scene) {
    say(stdout, "error     on [0,1] %s values of the output (the scene's \"output\": %s)\n",
        scene.color.output == ColorEncoding::Srgb ? "sRGB-encoded" : "linear RGB",
        error_space(scene));
    if (report::is_software_renderer(gl::renderer_string()))
        say(stdout,
            "gpu ms    meaningless here: the renderer is a software rasterizer, whose timer\n"
            "          query times the CPU drawing; compare wall ms of rows of this run, and\n"
            "          no figure with a GPU's\n");
    say(stdout, "\n");
}

// The table; false when a comparison is invalid (named on stderr).
bool print_rows(const std::vector<Setting>& settings) {
    say(stdout, "%-9s %11s %9s %9s %9s %8s %8s %8s %9s  %s\n", "tier", "attenuation", "gpu ms",
        "wall ms", "rmse", "psnr dB", "max", "p99", "shadow px", "pareto");
    const std::vector<const report::BenchRow*> rows = rows_of(settings);
    const std::vector<report::ParetoMark> marks = report::pareto_marks(rows);
    bool all_valid = true;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const report::BenchRow& row = *rows[i];
        const std::string pareto = report::pareto_text(marks[i], rows);
        ErrorReport e = row.pooled();
        std::string size = row.attenuation_size ? std::to_string(row.attenuation_size) : "analytic";
        double gpu = report::median(row.gpu_ms), wall = report::median(row.wall_ms);
        // The tier and attenuation columns; "tutorial aa4" (a multisampled row, its
        // samples as the GL gave them) takes three of the attenuation column's blanks.
        char head[64];
        if (row.antialias > 1)
            std::snprintf(head, sizeof head, "%-12s %8s",
                          (row.tier + " aa" + std::to_string(row.antialias)).c_str(), size.c_str());
        else
            std::snprintf(head, sizeof head, "%-9s %11s", row.tier.c_str(), size.c_str());
        if (row.measured())
            say(stdout, "%s %9.2f %9.2f %9.5f %8.2f %8.4f %8.4f %9zu  %s\n", head, gpu, wall,
                e.rmse, e.psnr, e.max_abs, e.p99, e.shadow_boundary_pixels, pareto.c_str());
        else
            say(stdout, "%s %9.2f %9.2f %9s %8s %8s %8s %9s  %s\n", head, gpu, wall, "-", "-", "-",
                row.errors.empty() ? "-" : "invalid", "-", pareto.c_str());
        if (!row.errors.empty() && !e.valid()) {
            say(stderr, "lanterne bench: %s: invalid comparison with the reference %s\n",
                row.label().c_str(), e.invalid_reason.c_str());
            all_valid = false;
        }
    }
    return all_valid;
}

namespace {

// Each row's wall time over the tutorial's (naive, no mipmaps) in the same frame:
// frames are interleaved, so the ratio of each frame cancels the machine's drift.
double median_ratio_to(const report::BenchRow& row, const report::BenchRow& base) {
    std::vector<double> ratios;
    for (std::size_t i = 0; i < row.wall_ms.size() && i < base.wall_ms.size(); ++i)
        if (base.wall_ms[i] > 0.0)
            ratios.push_back(row.wall_ms[i] / base.wall_ms[i]);
    return report::median(ratios);
}

const report::BenchRow& naive_row(const std::vector<Setting>& settings) {
    for (const Setting& s : settings)
        if (s.row.mode == "naive" && s.row.mipmaps == "off")
            return s.row;
    return settings.front().row;
}

} // namespace

// The --modes table; false when a comparison is invalid (named on stderr).
bool print_mode_rows(const std::vector<Setting>& settings) {
    say(stdout, "%-8s %7s %9s %15s %8s %9s %8s %8s %8s  %s\n", "mode", "mipmaps", "wall ms",
        "middle half ms", "x naive", "rmse", "psnr dB", "max", "p99", "pareto");
    const report::BenchRow& naive = naive_row(settings);
    const std::vector<const report::BenchRow*> rows = rows_of(settings);
    const std::vector<report::ParetoMark> marks = report::pareto_marks(rows);
    bool all_valid = true;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const report::BenchRow& row = *rows[i];
        const std::string pareto = report::pareto_text(marks[i], rows);
        ErrorReport e = row.pooled();
        char spread[32];
        std::snprintf(spread, sizeof spread, "%.2f-%.2f", report::quantile(row.wall_ms, 0.25),
                      report::quantile(row.wall_ms, 0.75));
        say(stdout, "%-8s %7s %9.2f %15s %8.3f ", row.mode.c_str(), row.mipmaps.c_str(),
            report::median(row.wall_ms), spread, median_ratio_to(row, naive));
        if (row.measured())
            say(stdout, "%9.5f %8.2f %8.4f %8.4f  %s\n", e.rmse, e.psnr, e.max_abs, e.p99,
                pareto.c_str());
        else
            say(stdout, "%9s %8s %8s %8s  %s\n", "-", "-", "-",
                row.errors.empty() ? "-" : "invalid", pareto.c_str());
        if (!row.errors.empty() && !e.valid()) {
            say(stderr, "lanterne bench: %s: invalid comparison with the reference %s\n",
                row.label().c_str(), e.invalid_reason.c_str());
            all_valid = false;
        }
    }
    return all_valid;
}

namespace {

// The dominated rows of `with` that a row without it dominates, one a line
// ("  economy, mipmaps on: by naive, mipmaps off"), after `head`; nothing when none.
template <class With>
void print_dominated_by_without(const std::vector<const report::BenchRow*>& rows,
                                const std::vector<report::ParetoMark>& marks, With with,
                                const char* head, const char* why) {
    bool any = false;
    for (std::size_t i = 0; i < rows.size(); ++i)
        if (marks[i].dominated && with(*rows[i]) && !with(*rows[marks[i].by])) {
            if (!any)
                say_text(stdout, std::string(head) + "\n");
            any = true;
            say(stdout, "  %s: by %s\n", rows[i]->label(), rows[marks[i].by]->label());
        }
    if (any)
        say_text(stdout, why);
}

// How to read the pareto column, and the rows dominated on an error figure that
// cannot see what they are for: mipmaps (--modes) and multisampling.
void print_pareto_notes(const std::vector<Setting>& settings) {
    const std::vector<const report::BenchRow*> rows = rows_of(settings);
    const std::vector<report::ParetoMark> marks = report::pareto_marks(rows);
    if (std::none_of(marks.begin(), marks.end(), [](const auto& m) { return m.compared; }))
        return;
    say(stdout,
        "\npareto: a row is dominated when another is no slower (median wall ms) and no\n"
        "farther from the reference (PSNR), one of them strictly; named is the fastest such\n"
        "row, its time over this row's and its PSNR less this row's. \"within noise\": its\n"
        "median lies between this row's first and third quartile of wall ms, so the times\n"
        "may be equal. front: no row dominates it. Rows not compared take no part.\n");
    print_dominated_by_without(
        rows, marks,
        [](const report::BenchRow& r) { return !r.mode.empty() && r.mipmaps != "off"; },
        "Dominated by the error figure only, rows with mipmaps by a row without:",
        "The reference samples bilinearly without mipmaps and cannot see what they are for\n"
        "(the shimmer of minified textures in motion): with them a row's error only gains\n"
        "the filtering's difference, so rows with and without are not comparable in error.\n");
    print_dominated_by_without(
        rows, marks, [](const report::BenchRow& r) { return r.antialias > 1; },
        "Dominated by the error figure only, multisampled rows by a row without:",
        "An aaN row's error counts its silhouettes, which rows without multisampling leave\n"
        "out (their stairs are not measured), so the two are not comparable at the edges.\n");
}

} // namespace

void print_summary(const Bench& b, const std::vector<Setting>& settings) {
    if (b.error_frames > 0) {
        // Summed over the compared frames: a pixel that no averaged figure may hide.
        std::string line = "no compared pixel is black in one image and lit in the other";
        bool first = true;
        for (const Setting& s : settings)
            if (std::size_t n = s.row.pooled().black_mismatch_pixels) {
                line = (first ? "pixels black in one image and lit in the other, so out of any "
                                "bound: "
                              : line + ", ") +
                       s.row.label() + ": " + std::to_string(n);
                first = false;
            }
        say(stdout, "\nblack     %s\n", line.c_str());
    }
    const FrameStats& work = settings.front().row.work;
    say(stdout,
        "\nwork      %d passes, %d draws, %llu triangles, %llu fragments shaded by the "
        "light\n          passes, %llu of them useful (%.2f shaded per useful), at time 0\n",
        work.passes, work.draws, static_cast<unsigned long long>(work.triangles),
        static_cast<unsigned long long>(work.fragments_shaded),
        static_cast<unsigned long long>(work.fragments_useful),
        work.fragments_useful ? double(work.fragments_shaded) / double(work.fragments_useful)
                              : 0.0);
    if (b.modes)
        say(stdout,
            "\nx naive: the median over frames of the row's wall time over that of the naive\n"
            "row without mipmaps (the tutorial's pipeline: a full pass per light, bilinear\n"
            "filtering) in the same frame. middle half: the first to third quartile.\n"
            "Errors on [0,1] per channel of the output values (see error above), silhouette\n"
            "and shadow-boundary pixels excluded;\n"
            "each row compared with its own filtering: the reference samples bilinearly\n"
            "without mipmaps, so with them the error adds the filtering's difference where\n"
            "textures are minified.\n");
    else
        say(stdout,
            "\nattenuation: the 3D texture's side, or computed in the program (fast, precise).\n"
            "Errors on [0,1] per channel of the output values (see error above), silhouette\n"
            "and shadow-boundary pixels excluded\n"
            "(shadow px: the shadow-boundary pixels, summed over the compared frames); frames\n"
            "compared without mipmaps since the reference samples bilinearly without them.\n"
            "aaN: the tier multisampled, N samples per pixel as the GL gave them, compared with\n"
            "its silhouettes against the reference supersampled at the GL's sample positions.\n");
    print_pareto_notes(settings);
}

// --json and --chart.
int write_outputs(const Bench& b, const std::vector<Setting>& settings) {
    const Args& args = b.args;
    const Scene& scene = b.scene;
    std::string error;
    if (args.has("--json")) {
        nlohmann::json rows = nlohmann::json::array();
        const std::vector<const report::BenchRow*> benched = rows_of(settings);
        const std::vector<report::ParetoMark> marks = report::pareto_marks(benched);
        for (std::size_t i = 0; i < benched.size(); ++i) {
            rows.push_back(report::bench_row_json(*benched[i]));
            rows.back().update(report::pareto_json(marks[i], benched));
            if (b.modes)
                rows.back()["wall_vs_naive"] = median_ratio_to(*benched[i], naive_row(settings));
        }
        nlohmann::json report = {
            {"scene", scene.file},
            {"renderer", gl::renderer_string()},
            {"gl_version", gl::version_string()},
            {"gl_context", b.context.kind},
            {"size", {b.width, b.height}},
            {"frames", b.frames},
            {"error_frames", b.error_frames},
            {"error_space", error_space(scene)},
            {"software_renderer", report::is_software_renderer(gl::renderer_string())},
            {"texture_filtering",
             b.modes ? "each row timed and compared with its own filtering"
                     : "timed as played (--mipmaps auto); error measured without mipmaps, as "
                       "the reference samples"},
            {"rows", rows}};
        if (!report::write_json(args.value("--json", ""), report, &error)) {
            say(stderr, "lanterne bench: %s\n", error.c_str());
            return exit_failure;
        }
    }
    if (args.has("--chart")) {
        std::string title = "Error against time: " + scene.file + ", " + std::to_string(b.width) +
                            "x" + std::to_string(b.height) + ", " + gl::renderer_string();
        std::vector<const report::BenchRow*> plotted;
        for (const Setting& s : settings)
            if (s.row.pooled().valid())
                plotted.push_back(&s.row);
        if (plotted.empty()) {
            say(stderr, "lanterne bench: no chart: no row has a valid comparison\n");
            return exit_failure;
        }
        if (!write_file_atomic(args.value("--chart", ""), report::bench_chart_svg(plotted, title),
                               &error, OutputName::Named)) {
            say(stderr, "lanterne bench: %s\n", error.c_str());
            return exit_failure;
        }
    }
    return exit_ok;
}

// --json and --chart are neither a file of the scene nor each other.
bool bench_outputs_clear(Bench& b) {
    RunFiles files;
    b.add_scene_inputs(files);
    for (const char* option : {"--json", "--chart"})
        if (b.args.has(option))
            files.output(b.args.value(option, ""), option);
    return b.outputs_clear(files);
}

} // namespace lanterne::app

// lanterne bench: what each quality setting costs and how far it is from the
// exact answer, in one table, one run.
#include "app.h"

#include "reference/reference.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace lanterne::app {

namespace {

struct Row {
    RenderSettings settings;
    std::unique_ptr<Renderer> timed;      // mipmapped, as played
    std::unique_ptr<Renderer> comparable; // without mipmaps, as the reference samples
    std::vector<double> gpu_ms, wall_ms;
    std::vector<ErrorReport> errors;
    std::vector<double> error_times; // scene time of each of `errors`
    FrameStats work;                 // counters of one frame (time 0)

    std::string tier() const { return quality_name(settings.quality); }
    // The attenuation texture's side, or 0 when computed in the program.
    int attenuation_size() const {
        return settings.quality == Quality::Precise ? 0 : attenuation_texture_size(settings);
    }
    std::string label() const {
        return attenuation_size() ? tier() + " " + std::to_string(attenuation_size()) : tier();
    }
    // Errors pooled over the compared frames: RMSE from the mean squared error,
    // max and p99 as the worst frame's, counts summed. Invalid when any frame's
    // comparison is (its reason, with the frame's time), with no figures then.
    ErrorReport pooled() const {
        ErrorReport p;
        double squares = 0.0;
        bool identical = true;
        for (std::size_t k = 0; k < errors.size(); ++k) {
            const ErrorReport& e = errors[k];
            if (!e.valid() && p.valid())
                p.invalid_reason = "at t=" + format_time(error_times[k]) + ": " + e.invalid_reason;
            squares += e.rmse * e.rmse;
            identical = identical && e.psnr == 100.0;
            p.max_abs = std::max(p.max_abs, e.max_abs);
            p.p99 = std::max(p.p99, e.p99);
            p.compared_pixels += e.compared_pixels;
            p.excluded_pixels += e.excluded_pixels;
            p.black_mismatch_pixels += e.black_mismatch_pixels;
            p.nan_count += e.nan_count;
            p.inf_count += e.inf_count;
            p.reference_nan_count += e.reference_nan_count;
            p.reference_inf_count += e.reference_inf_count;
        }
        if (!p.valid()) {
            p.rmse = p.psnr = p.max_abs = p.p99 = std::numeric_limits<double>::quiet_NaN();
            return p;
        }
        p.rmse = errors.empty() ? 0.0 : std::sqrt(squares / double(errors.size()));
        // As compare_with_reference: 100 dB for identical images alone.
        p.psnr = identical ? 100.0 : std::min(99.99, -20.0 * std::log10(p.rmse));
        return p;
    }
    static std::string format_time(double t) {
        char s[32];
        std::snprintf(s, sizeof s, "%.3f", t);
        return s;
    }
};

// Points no other row beats on both time and error.
std::vector<bool> pareto_front(const std::vector<double>& time, const std::vector<double>& error) {
    std::vector<bool> front(time.size(), true);
    for (std::size_t i = 0; i < time.size(); ++i)
        for (std::size_t j = 0; j < time.size(); ++j)
            if (j != i && time[j] <= time[i] && error[j] <= error[i] &&
                (time[j] < time[i] || error[j] < error[i]))
                front[i] = false;
    return front;
}

// Rows with an invalid comparison have no error to plot and are left out.
std::string chart_svg(const std::vector<const Row*>& rows, const std::string& title) {
    std::vector<double> time, error;
    for (const Row* r : rows) {
        time.push_back(median(r->wall_ms));
        error.push_back(r->pooled().rmse);
    }
    std::vector<bool> front = pareto_front(time, error);
    const double W = 720, H = 460, left = 80, right = 30, top = 50, bottom = 60;
    // Time spans the rows' range (differences are what matter), error starts at 0.
    double t_lo = *std::min_element(time.begin(), time.end());
    double t_hi = *std::max_element(time.begin(), time.end());
    double pad = std::max((t_hi - t_lo) * 0.15, t_hi * 0.02 + 1e-3);
    t_lo = std::max(0.0, t_lo - pad);
    t_hi += pad;
    double e_max = *std::max_element(error.begin(), error.end()) * 1.15;
    if (e_max <= 0)
        e_max = 1;
    auto x = [&](double t) { return left + (t - t_lo) / (t_hi - t_lo) * (W - left - right); };
    auto y = [&](double e) { return H - bottom - e / e_max * (H - top - bottom); };
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << W / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" << title
      << "</text>\n";
    // Axes and ticks.
    s << "<line x1=\"" << left << "\" y1=\"" << H - bottom << "\" x2=\"" << W - right << "\" y2=\""
      << H - bottom << "\" stroke=\"black\"/>\n"
      << "<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left << "\" y2=\""
      << H - bottom << "\" stroke=\"black\"/>\n";
    for (int i = 0; i <= 5; ++i) {
        double t = t_lo + (t_hi - t_lo) * i / 5, e = e_max * i / 5;
        char label[32];
        std::snprintf(label, sizeof label, "%.2f", t);
        s << "<text x=\"" << x(t) << "\" y=\"" << H - bottom + 18 << "\" text-anchor=\"middle\">"
          << label << "</text>\n";
        std::snprintf(label, sizeof label, "%.4f", e);
        s << "<text x=\"" << left - 6 << "\" y=\"" << y(e) + 4 << "\" text-anchor=\"end\">" << label
          << "</text>\n"
          << "<line x1=\"" << left << "\" y1=\"" << y(e) << "\" x2=\"" << W - right << "\" y2=\""
          << y(e) << "\" stroke=\"#eee\"/>\n";
    }
    s << "<text x=\"" << (left + W - right) / 2 << "\" y=\"" << H - 16
      << "\" text-anchor=\"middle\">wall ms per frame (median)</text>\n"
      << "<text x=\"18\" y=\"" << (top + H - bottom) / 2
      << "\" text-anchor=\"middle\" transform=\"rotate(-90 18 " << (top + H - bottom) / 2
      << ")\">RMSE against the reference</text>\n";
    // The Pareto front, joined in order of time.
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < rows.size(); ++i)
        if (front[i])
            order.push_back(i);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return time[a] < time[b]; });
    s << "<polyline fill=\"none\" stroke=\"#d33\" stroke-width=\"2\" stroke-dasharray=\"6 4\" "
         "points=\"";
    for (std::size_t i : order)
        s << x(time[i]) << "," << y(error[i]) << " ";
    s << "\"/>\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
        s << "<circle cx=\"" << x(time[i]) << "\" cy=\"" << y(error[i]) << "\" r=\"5\" fill=\""
          << (front[i] ? "#d33" : "#777")
          << "\"/>\n"
          // Alternate labels above and below: settings of similar cost sit close.
          << "<text x=\"" << x(time[i]) + 8 << "\" y=\"" << y(error[i]) + (i % 2 ? 16 : -8) << "\">"
          << rows[i]->label() << "</text>\n";
    }
    s << "<text x=\"" << W - right << "\" y=\"" << top - 8
      << "\" text-anchor=\"end\" fill=\"#d33\">red: Pareto front (nothing both faster and "
         "closer)</text>\n"
      << "</svg>\n";
    return s.str();
}

bool write_text_atomic(const std::string& path, const std::string& text) {
    std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp);
        out << text;
        if (!out)
            return false;
    }
    return std::rename(tmp.c_str(), path.c_str()) == 0;
}

} // namespace

int run_bench(const std::vector<std::string>& argv) {
    const CommandSpec spec{
        "bench",
        "[SCENE] [--size WxH] [--frames N] [--json FILE] [--chart FILE.svg] | --scale [...]",
        "Renders each quality tier (and each attenuation texture size of the tutorial tier)\n"
        "over N frames of the scene's first 10 seconds, off-screen, and prints a table of\n"
        "median GPU and wall milliseconds per frame with the error against the reference\n"
        "(RMSE, PSNR, max and 99th percentile on [0,1] values). Frames are interleaved\n"
        "across settings so machine noise hits all rows alike. The error is measured on\n"
        "--error-frames frames rendered without mipmaps, as the reference samples.\n"
        "A benchmark, not a test: compare rows of one run.",
        0,
        1,
        {{"--size", true, false, "WxH (default 1280x720)"},
         {"--frames", true, false, "frames to time per setting (default 30)"},
         {"--warmup", true, false, "untimed frames first (default 3)"},
         {"--error-frames", true, false, "frames compared with the reference (default 3)"},
         {"--json", true, false, "also write the table as JSON"},
         {"--chart", true, false, "draw error against time as an SVG"},
         {"--scale", false, false,
          "instead: the generated hall, frame time against the number of lights,\n"
          "                          with and without the economy"},
         {"--objects", true, false, "with --scale: objects on the hall's grid (default 1000)"},
         {"--relief", true, false, "with --scale: triangles of the relief mesh (default 1000000)"},
         {"--lights", true, false, "with --scale: light counts (default 1,4,16,64,256)"},
         disable_option()}};
    int status = exit_ok;
    std::optional<Args> args = parse_args(spec, argv, &status);
    if (!args)
        return status;
    int width = 1280, height = 720;
    if (!size_from_args(*args, "bench", &width, &height))
        return exit_bad_input;
    if (!args->has("--scale"))
        for (const char* option : {"--objects", "--relief", "--lights"})
            if (args->has(option)) {
                std::fprintf(stderr, "lanterne bench: %s goes with --scale\n", option);
                return exit_bad_input;
            }
    double frames_d = 30, warmup_d = 3, error_frames_d = 3;
    auto whole = [](double v, double lo, double hi) {
        return v == std::floor(v) && v >= lo && v <= hi;
    };
    if (!parse_double(args->value("--frames", "30"), &frames_d) || !whole(frames_d, 1, 100000) ||
        !parse_double(args->value("--warmup", "3"), &warmup_d) || !whole(warmup_d, 0, 100000) ||
        !parse_double(args->value("--error-frames", "3"), &error_frames_d) ||
        !whole(error_frames_d, 0, 1000)) {
        std::fprintf(stderr,
                     "lanterne bench: --frames, --warmup and --error-frames take whole numbers\n");
        return exit_bad_input;
    }
    if (args->has("--chart") && error_frames_d == 0) {
        std::fprintf(stderr, "lanterne bench: --chart plots error against time: it needs "
                             "--error-frames of 1 or more\n");
        return exit_bad_input;
    }
    RenderToggles toggles;
    std::string error;
    if (args->has("--disable") && !parse_disabled(args->value("--disable", ""), &toggles, &error)) {
        std::fprintf(stderr, "lanterne bench: --disable: %s\n", error.c_str());
        return exit_bad_input;
    }
    if (args->has("--scale"))
        return run_scale_bench(*args, width, height, toggles);
    std::string path = args->positional.empty() ? default_scene() : args->positional[0];
    Scene scene;
    if (!load_scene_or_report(path, scene))
        return exit_bad_input;
    Window window;
    if (int status = open_offscreen_context(window); status != exit_ok)
        return status;

    std::vector<Row> rows;
    auto add = [&](Quality quality, int size) {
        Row row;
        row.settings.quality = quality;
        row.settings.attenuation_size = size;
        row.timed = build_renderer(scene, row.settings);
        RenderSettings comparable = row.settings;
        comparable.mipmaps = false;
        row.comparable = build_renderer(scene, comparable);
        rows.push_back(std::move(row));
        return bool(rows.back().timed && rows.back().comparable);
    };
    bool built = add(Quality::Fast, 0);
    for (int size : {16, 32, 64, 128})
        built = add(Quality::Tutorial, size) && built;
    built = add(Quality::Precise, 0) && built;
    if (!built)
        return exit_bad_input;
    gl::RenderTarget target;
    if (!target.create(width, height, GL_RGBA8, &error)) {
        std::fprintf(stderr, "lanterne bench: %s\n", error.c_str());
        return exit_missing_gl;
    }
    gl::Query timer = gl::make_query();

    const int frames = int(frames_d), warmup = int(warmup_d), error_frames = int(error_frames_d);
    for (int i = -warmup; i < frames; ++i) {
        double time = 10.0 * std::max(i, 0) / frames;
        FrameView view = view_at(scene.camera, time, width, height);
        for (Row& row : rows) {
            TimedFrame t = render_timed(*row.timed, target, view, toggles, timer);
            if (i >= 0) {
                row.gpu_ms.push_back(t.gpu_ms);
                row.wall_ms.push_back(t.cpu_ms);
            }
        }
    }
    for (Row& row : rows) {
        FrameView view = view_at(scene.camera, 0.0, width, height);
        view.count_fragments = true;
        target.bind();
        row.work = row.timed->render(view, toggles);
    }
    ReferenceOptions options = reference_options(toggles);
    double reference_seconds = 0.0;
    gl::RenderTarget floats;
    if (error_frames > 0 && !floats.create(width, height, GL_RGBA32F, &error)) {
        std::fprintf(stderr, "lanterne bench: %s\n", error.c_str());
        return exit_missing_gl;
    }
    for (int k = 0; k < error_frames; ++k) {
        double time = 10.0 * (k + 0.5) / error_frames;
        FrameView view = view_at(scene.camera, time, width, height);
        ReferenceImage reference =
            render_reference(scene, view.camera, time, width, height, options);
        reference_seconds += reference.seconds;
        for (Row& row : rows) {
            render_timed(*row.comparable, target, view, toggles, timer);
            std::vector<std::uint8_t> pixels = target.read_rgba8();
            // As capture: NaN and Inf only survive in a float render of the frame.
            floats.bind();
            row.comparable->render(view, toggles);
            row.errors.push_back(compare_with_reference(pixels, floats.read_rgba32f(), reference));
            row.error_times.push_back(time);
        }
    }

    std::printf("scene     %s\nrenderer  %s (%s)\nsize      %dx%d; %d timed frames per setting, "
                "interleaved; error over %d frames (reference: %.1f s on the CPU)\n\n",
                scene.file.c_str(), gl::renderer_string().c_str(), gl::version_string().c_str(),
                width, height, frames, error_frames, reference_seconds);
    std::printf("%-9s %11s %9s %9s %9s %8s %8s %8s\n", "tier", "attenuation", "gpu ms", "wall ms",
                "rmse", "psnr dB", "max", "p99");
    nlohmann::json json_rows = nlohmann::json::array();
    bool all_valid = true;
    std::vector<std::string> mismatches;
    for (const Row& row : rows) {
        ErrorReport e = row.pooled();
        std::string size =
            row.attenuation_size() ? std::to_string(row.attenuation_size()) : "analytic";
        // No error figure without frames compared (--error-frames 0), nor for an
        // invalid comparison: null, not a number that reads as a score.
        const bool measured_ok = !row.errors.empty() && e.valid();
        auto measured = [&](double v) {
            return measured_ok ? nlohmann::json(v) : nlohmann::json(nullptr);
        };
        if (measured_ok)
            std::printf("%-9s %11s %9.2f %9.2f %9.5f %8.2f %8.4f %8.4f\n", row.tier().c_str(),
                        size.c_str(), median(row.gpu_ms), median(row.wall_ms), e.rmse, e.psnr,
                        e.max_abs, e.p99);
        else
            std::printf("%-9s %11s %9.2f %9.2f %9s %8s %8s %8s\n", row.tier().c_str(), size.c_str(),
                        median(row.gpu_ms), median(row.wall_ms), "-", "-", "-",
                        row.errors.empty() ? "-" : "invalid");
        if (!row.errors.empty() && !e.valid()) {
            std::fprintf(stderr, "lanterne bench: %s: invalid comparison with the reference %s\n",
                         row.label().c_str(), e.invalid_reason.c_str());
            all_valid = false;
        }
        if (e.black_mismatch_pixels)
            mismatches.push_back(row.label() + ": " + std::to_string(e.black_mismatch_pixels));
        json_rows.push_back(
            {{"tier", row.tier()},
             {"attenuation_size", row.attenuation_size() ? nlohmann::json(row.attenuation_size())
                                                         : nlohmann::json(nullptr)},
             {"gpu_ms", median(row.gpu_ms)},
             {"wall_ms", median(row.wall_ms)},
             {"valid", row.errors.empty() ? nlohmann::json(nullptr) : nlohmann::json(e.valid())},
             {"invalid_reason",
              e.valid() ? nlohmann::json(nullptr) : nlohmann::json(e.invalid_reason)},
             {"rmse", measured(e.rmse)},
             {"psnr", measured(e.psnr)},
             {"max_abs", measured(e.max_abs)},
             {"p99", measured(e.p99)},
             {"excluded_pixels", e.excluded_pixels},
             {"black_mismatch_pixels", row.errors.empty()
                                           ? nlohmann::json(nullptr)
                                           : nlohmann::json(e.black_mismatch_pixels)},
             {"passes", row.work.passes},
             {"draws", row.work.draws},
             {"triangles", row.work.triangles},
             {"fragments_shaded", row.work.fragments_shaded},
             {"fragments_useful", row.work.fragments_useful}});
    }
    if (error_frames > 0) {
        // Summed over the compared frames: a pixel that no averaged figure may hide.
        std::string line = "no compared pixel is black in one image and lit in the other";
        for (std::size_t i = 0; i < mismatches.size(); ++i)
            line = (i ? line + ", "
                      : "pixels black in one image and lit in the other, so out of any bound: ") +
                   mismatches[i];
        std::printf("\nblack     %s\n", line.c_str());
    }
    const FrameStats& work = rows.front().work;
    std::printf(
        "\nwork      %d passes, %d draws, %llu triangles, %llu fragments shaded by the "
        "light\n          passes, %llu of them useful (%.2f shaded per useful), at time 0\n",
        work.passes, work.draws, static_cast<unsigned long long>(work.triangles),
        static_cast<unsigned long long>(work.fragments_shaded),
        static_cast<unsigned long long>(work.fragments_useful),
        work.fragments_useful ? double(work.fragments_shaded) / double(work.fragments_useful)
                              : 0.0);
    std::printf("\nattenuation: the 3D texture's side, or computed in the program (precise).\n"
                "Errors on [0,1] per channel, silhouette pixels excluded; frames compared without\n"
                "mipmaps since the reference samples bilinearly without them.\n");
    if (args->has("--json")) {
        nlohmann::json report = {
            {"scene", scene.file},
            {"renderer", gl::renderer_string()},
            {"gl_version", gl::version_string()},
            {"size", {width, height}},
            {"frames", frames},
            {"error_frames", error_frames},
            {"texture_filtering",
             "timed with mipmaps; error measured without, as the reference samples"},
            {"rows", json_rows}};
        if (!write_text_atomic(args->value("--json", ""), report.dump(2) + "\n")) {
            std::fprintf(stderr, "lanterne bench: cannot write %s\n",
                         args->value("--json", "").c_str());
            return exit_failure;
        }
    }
    if (args->has("--chart")) {
        std::string title = "Error against time: " + scene.file + ", " + std::to_string(width) +
                            "x" + std::to_string(height) + ", " + gl::renderer_string();
        std::vector<const Row*> plotted;
        for (const Row& row : rows)
            if (row.pooled().valid())
                plotted.push_back(&row);
        if (plotted.empty()) {
            std::fprintf(stderr, "lanterne bench: no chart: no row has a valid comparison\n");
            return exit_failure;
        }
        if (!write_text_atomic(args->value("--chart", ""), chart_svg(plotted, title))) {
            std::fprintf(stderr, "lanterne bench: cannot write %s\n",
                         args->value("--chart", "").c_str());
            return exit_failure;
        }
    }
    return all_valid ? exit_ok : exit_failure;
}

} // namespace lanterne::app

// lanterne bench: what each quality setting costs and how far it is from the
// exact answer, in one table, one run.
#include "app.h"

#include "backend/backend.h"
#include "base/files.h"
#include "io/io.h"
#include "reference/reference.h"
#include "report/report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

namespace lanterne::app {

namespace {

const CommandSpec& bench_spec() {
    static const CommandSpec spec{
        "bench",
        "[SCENE] [--size WxH] [--frames N] [--json FILE] [--chart FILE.svg] | --scale [...]",
        "Renders each quality tier (and each attenuation texture size of the tutorial tier)\n"
        "over N frames of the scene's first 10 seconds, off-screen, and prints a table of\n"
        "median GPU and wall milliseconds per frame with the error against the reference\n"
        "(RMSE, PSNR, max and 99th percentile on [0,1] values). Frames are interleaved\n"
        "across settings so machine noise hits all rows alike. The error is measured on\n"
        "--error-frames frames rendered without mipmaps, as the reference samples\n"
        "(timed as played: --mipmaps auto; --modes compares the filterings).\n"
        "A benchmark, not a test: compare rows of one run.\n" +
            std::string(offscreen_context_help()),
        0,
        1,
        {{"--size", true, false, "WxH (default 1280x720)"},
         {"--frames", true, false, "frames to time per setting (default 30)"},
         {"--warmup", true, false, "untimed frames first (default 3)"},
         {"--error-frames", true, false, "frames compared with the reference (default 3)"},
         {"--json", true, false, "also write the table as JSON"},
         {"--chart", true, false, "draw error against time as an SVG"},
         {"--modes", false, false,
          "instead of the tiers: the scene's tier with the economy in each --mipmaps\n"
          "                          setting and without it (naive: as --no-economy) with and\n"
          "                          without mipmaps, each row compared with its own filtering"},
         {"--scale", false, false,
          "instead: the generated hall, frame time against the number of lights,\n"
          "                          with and without the economy, and with the scissor\n"
          "                          alone (no light volumes)"},
         {"--objects", true, false, "with --scale: objects on the hall's grid (default 1000)"},
         {"--relief", true, false, "with --scale: triangles of the relief mesh (default 1000000)"},
         {"--lights", true, false, "with --scale: light counts (default 1,4,16,64,256)"},
         light_volumes_option(),
         disable_option(),
         confine_option(),
         max_image_pixels_option(),
         quiet_option()}};
    return spec;
}

struct Bench {
    int width = 1280, height = 720;
    int frames = 30, warmup = 3, error_frames = 3;
    bool modes = false;
    RenderToggles toggles;
    RenderSettings::LightVolumes light_volumes = RenderSettings::LightVolumes::Auto;
};

// One setting: its renderers and what was measured of it.
struct Setting {
    RenderSettings settings;
    std::unique_ptr<Renderer> timed;      // mipmapped, as played
    std::unique_ptr<Renderer> comparable; // without mipmaps, as the reference samples
    report::BenchRow row;
    // --modes compares filterings too, so each row is compared as it is timed.
    Renderer& compared() { return comparable ? *comparable : *timed; }
};

int read_options(const Args& args, Bench& b) {
    if (!size_from_args(args, "bench", &b.width, &b.height))
        return exit_bad_input;
    if (!args.has("--scale"))
        for (const char* option : {"--objects", "--relief", "--lights"})
            if (args.has(option)) {
                std::fprintf(stderr, "lanterne bench: %s goes with --scale\n", option);
                return exit_bad_input;
            }
    if (!whole_option(args, "--frames", 1, 100000, &b.frames) ||
        !whole_option(args, "--warmup", 0, 100000, &b.warmup) ||
        !whole_option(args, "--error-frames", 0, 1000, &b.error_frames)) {
        std::fprintf(stderr,
                     "lanterne bench: --frames, --warmup and --error-frames take whole numbers\n");
        return exit_bad_input;
    }
    if (args.has("--chart") && !has_extension(args.value("--chart", ""), ".svg")) {
        std::fprintf(stderr,
                     "lanterne bench: --chart: \"%s\": the chart is drawn as SVG; name "
                     "the file .svg\n",
                     args.value("--chart", "").c_str());
        return exit_bad_input;
    }
    b.modes = args.has("--modes");
    if (b.modes && args.has("--scale")) {
        std::fprintf(stderr, "lanterne bench: --modes and --scale are two different tables; "
                             "give one\n");
        return exit_bad_input;
    }
    if (args.has("--chart") && b.error_frames == 0) {
        std::fprintf(stderr, "lanterne bench: --chart plots error against time: it needs "
                             "--error-frames of 1 or more\n");
        return exit_bad_input;
    }
    std::string error;
    RenderSettings light_volumes;
    if (args.has("--light-volumes") &&
        !parse_light_volumes(args.value("--light-volumes", ""), &light_volumes)) {
        std::fprintf(stderr,
                     "lanterne bench: --light-volumes: expected auto, on or off, got "
                     "\"%s\"\n",
                     args.value("--light-volumes", "").c_str());
        return exit_bad_input;
    }
    b.light_volumes = light_volumes.light_volumes;
    if (args.has("--disable") && !parse_disabled(args.value("--disable", ""), &b.toggles, &error)) {
        std::fprintf(stderr, "lanterne bench: --disable: %s\n", error.c_str());
        return exit_bad_input;
    }
    return exit_ok;
}

// Every tier, and every attenuation size of the tutorial tier.
bool build_settings(const Scene& scene, const Bench& b, std::vector<Setting>& settings) {
    auto add = [&](Quality quality, int size) {
        Setting s;
        s.settings.light_volumes = b.light_volumes;
        s.settings.quality = quality;
        s.settings.attenuation_size = size;
        s.timed = build_renderer(scene, s.settings);
        RenderSettings comparable = s.settings;
        comparable.mipmaps = false;
        s.comparable = build_renderer(scene, comparable);
        s.row.tier = quality_name(quality);
        s.row.attenuation_size =
            quality == Quality::Precise ? 0 : attenuation_texture_size(s.settings);
        settings.push_back(std::move(s));
        return bool(settings.back().timed && settings.back().comparable);
    };
    bool built = add(Quality::Fast, 0);
    for (int size : {16, 32, 64, 128})
        built = add(Quality::Tutorial, size) && built;
    return add(Quality::Precise, 0) && built;
}

// --modes: the scene's own tier, with the economy in each --mipmaps setting and
// without it (naive) with and without mipmaps; the last is the tutorial's pipeline.
bool build_mode_settings(const Scene& scene, const Bench& b, std::vector<Setting>& settings) {
    const struct {
        bool economy;
        const char* mipmaps;
    } modes[] = {{true, "auto"}, {true, "on"}, {true, "off"}, {false, "on"}, {false, "off"}};
    bool built = true;
    for (const auto& mode : modes) {
        Setting s;
        s.settings = settings_of(scene);
        s.settings.light_volumes = b.light_volumes;
        s.settings.economy = mode.economy;
        parse_mipmaps(mode.mipmaps, &s.settings);
        s.timed = build_renderer(scene, s.settings);
        s.row.tier = quality_name(s.settings.quality);
        s.row.attenuation_size =
            s.settings.quality == Quality::Precise ? 0 : attenuation_texture_size(s.settings);
        s.row.mode = mode.economy ? "economy" : "naive";
        s.row.mipmaps = mode.mipmaps;
        built = bool(s.timed) && built;
        settings.push_back(std::move(s));
    }
    return built;
}

// Frames interleaved across settings, so machine noise hits all rows alike;
// then the counters of one frame (time 0), which need queries of their own.
void time_settings(const Bench& b, const Scene& scene, std::vector<Setting>& settings,
                   const gl::RenderTarget& target, const gl::Query& timer, Progress& progress) {
    for (int i = -b.warmup; i < b.frames; ++i) {
        progress.show(b.warmup + i);
        FrameView view = view_at(scene.camera, 10.0 * std::max(i, 0) / b.frames, b.width, b.height);
        for (Setting& s : settings) {
            TimedFrame t = render_timed(*s.timed, target, view, b.toggles, timer);
            if (i >= 0) {
                s.row.gpu_ms.push_back(t.gpu_ms);
                s.row.wall_ms.push_back(t.cpu_ms);
            }
        }
    }
    for (Setting& s : settings) {
        FrameView view = view_at(scene.camera, 0.0, b.width, b.height);
        view.count_fragments = true;
        target.bind();
        s.row.work = s.timed->render(view, b.toggles);
    }
}

// Each setting's error on `error_frames` frames; the reference's CPU seconds.
int measure_errors(const Bench& b, const Scene& scene, std::vector<Setting>& settings,
                   const gl::RenderTarget& target, const gl::Query& timer, double* seconds,
                   Progress& progress) {
    gl::RenderTarget floats;
    std::string error;
    if (b.error_frames > 0 && !floats.create(b.width, b.height, GL_RGBA32F, &error)) {
        std::fprintf(stderr, "lanterne bench: %s\n", error.c_str());
        return exit_missing_gl;
    }
    for (int k = 0; k < b.error_frames; ++k) {
        progress.show(b.warmup + b.frames + k);
        double time = 10.0 * (k + 0.5) / b.error_frames;
        FrameView view = view_at(scene.camera, time, b.width, b.height);
        ReferenceImage reference = render_reference(scene, view.camera, time, b.width, b.height,
                                                    reference_options(b.toggles));
        *seconds += reference.seconds;
        for (Setting& s : settings) {
            render_timed(s.compared(), target, view, b.toggles, timer);
            std::vector<std::uint8_t> pixels = target.read_rgba8();
            // As capture: NaN and Inf only survive in a float render of the frame.
            floats.bind();
            s.compared().render(view, b.toggles);
            s.row.errors.push_back(
                compare_with_reference(pixels, floats.read_rgba32f(), reference));
            s.row.error_times.push_back(time);
        }
    }
    return exit_ok;
}

// The table; false when a comparison is invalid (named on stderr).
bool print_rows(const std::vector<Setting>& settings) {
    std::printf("%-9s %11s %9s %9s %9s %8s %8s %8s %9s\n", "tier", "attenuation", "gpu ms",
                "wall ms", "rmse", "psnr dB", "max", "p99", "shadow px");
    bool all_valid = true;
    for (const Setting& s : settings) {
        const report::BenchRow& row = s.row;
        ErrorReport e = row.pooled();
        std::string size = row.attenuation_size ? std::to_string(row.attenuation_size) : "analytic";
        double gpu = report::median(row.gpu_ms), wall = report::median(row.wall_ms);
        if (row.measured())
            std::printf("%-9s %11s %9.2f %9.2f %9.5f %8.2f %8.4f %8.4f %9zu\n", row.tier.c_str(),
                        size.c_str(), gpu, wall, e.rmse, e.psnr, e.max_abs, e.p99,
                        e.shadow_boundary_pixels);
        else
            std::printf("%-9s %11s %9.2f %9.2f %9s %8s %8s %8s %9s\n", row.tier.c_str(),
                        size.c_str(), gpu, wall, "-", "-", "-",
                        row.errors.empty() ? "-" : "invalid", "-");
        if (!row.errors.empty() && !e.valid()) {
            std::fprintf(stderr, "lanterne bench: %s: invalid comparison with the reference %s\n",
                         row.label().c_str(), e.invalid_reason.c_str());
            all_valid = false;
        }
    }
    return all_valid;
}

// The `q` quantile of `values` (0.25: the first quartile), interpolated.
double quantile(std::vector<double> values, double q) {
    if (values.empty())
        return 0.0;
    std::sort(values.begin(), values.end());
    const double at = q * double(values.size() - 1);
    const std::size_t below = std::size_t(at);
    const std::size_t above = std::min(below + 1, values.size() - 1);
    return values[below] + (at - double(below)) * (values[above] - values[below]);
}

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

// The --modes table; false when a comparison is invalid (named on stderr).
bool print_mode_rows(const std::vector<Setting>& settings) {
    std::printf("%-8s %7s %9s %15s %8s %9s %8s %8s %8s\n", "mode", "mipmaps", "wall ms",
                "middle half ms", "x naive", "rmse", "psnr dB", "max", "p99");
    const report::BenchRow& naive = naive_row(settings);
    bool all_valid = true;
    for (const Setting& s : settings) {
        const report::BenchRow& row = s.row;
        ErrorReport e = row.pooled();
        char spread[32];
        std::snprintf(spread, sizeof spread, "%.2f-%.2f", quantile(row.wall_ms, 0.25),
                      quantile(row.wall_ms, 0.75));
        std::printf("%-8s %7s %9.2f %15s %8.3f ", row.mode.c_str(), row.mipmaps.c_str(),
                    report::median(row.wall_ms), spread, median_ratio_to(row, naive));
        if (row.measured())
            std::printf("%9.5f %8.2f %8.4f %8.4f\n", e.rmse, e.psnr, e.max_abs, e.p99);
        else
            std::printf("%9s %8s %8s %8s\n", "-", "-", "-", row.errors.empty() ? "-" : "invalid");
        if (!row.errors.empty() && !e.valid()) {
            std::fprintf(stderr, "lanterne bench: %s: invalid comparison with the reference %s\n",
                         row.label().c_str(), e.invalid_reason.c_str());
            all_valid = false;
        }
    }
    return all_valid;
}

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
        std::printf("\nblack     %s\n", line.c_str());
    }
    const FrameStats& work = settings.front().row.work;
    std::printf(
        "\nwork      %d passes, %d draws, %llu triangles, %llu fragments shaded by the "
        "light\n          passes, %llu of them useful (%.2f shaded per useful), at time 0\n",
        work.passes, work.draws, static_cast<unsigned long long>(work.triangles),
        static_cast<unsigned long long>(work.fragments_shaded),
        static_cast<unsigned long long>(work.fragments_useful),
        work.fragments_useful ? double(work.fragments_shaded) / double(work.fragments_useful)
                              : 0.0);
    if (b.modes)
        std::printf(
            "\nx naive: the median over frames of the row's wall time over that of the naive\n"
            "row without mipmaps (the tutorial's pipeline: a full pass per light, bilinear\n"
            "filtering) in the same frame. middle half: the first to third quartile.\n"
            "Errors on [0,1] per channel, silhouette and shadow-boundary pixels excluded;\n"
            "each row compared with its own filtering: the reference samples bilinearly\n"
            "without mipmaps, so with them the error adds the filtering's difference where\n"
            "textures are minified.\n");
    else
        std::printf(
            "\nattenuation: the 3D texture's side, or computed in the program (precise).\n"
            "Errors on [0,1] per channel, silhouette and shadow-boundary pixels excluded\n"
            "(shadow px: the shadow-boundary pixels, summed over the compared frames); frames\n"
            "compared without mipmaps since the reference samples bilinearly without them.\n");
}

// --json and --chart.
int write_outputs(const Args& args, const Bench& b, const Scene& scene,
                  const std::vector<Setting>& settings, const std::string& gl_context) {
    std::string error;
    if (args.has("--json")) {
        nlohmann::json rows = nlohmann::json::array();
        for (const Setting& s : settings) {
            rows.push_back(report::bench_row_json(s.row));
            if (b.modes)
                rows.back()["wall_vs_naive"] = median_ratio_to(s.row, naive_row(settings));
        }
        nlohmann::json report = {
            {"scene", scene.file},
            {"renderer", gl::renderer_string()},
            {"gl_version", gl::version_string()},
            {"gl_context", gl_context},
            {"size", {b.width, b.height}},
            {"frames", b.frames},
            {"error_frames", b.error_frames},
            {"texture_filtering",
             b.modes ? "each row timed and compared with its own filtering"
                     : "timed as played (--mipmaps auto); error measured without mipmaps, as "
                       "the reference samples"},
            {"rows", rows}};
        if (!report::write_json(args.value("--json", ""), report, &error)) {
            std::fprintf(stderr, "lanterne bench: %s\n", error.c_str());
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
            std::fprintf(stderr, "lanterne bench: no chart: no row has a valid comparison\n");
            return exit_failure;
        }
        if (!write_file_atomic(args.value("--chart", ""), report::bench_chart_svg(plotted, title),
                               &error)) {
            std::fprintf(stderr, "lanterne bench: %s\n", error.c_str());
            return exit_failure;
        }
    }
    return exit_ok;
}

} // namespace

int run_bench(const std::vector<std::string>& argv) {
    int status = exit_ok;
    std::optional<Args> args = parse_args(bench_spec(), argv, &status);
    if (!args)
        return status;
    Bench b;
    if ((status = read_options(*args, b)) != exit_ok)
        return status;
    if (args->has("--scale"))
        return run_scale_bench(*args, b.width, b.height, b.toggles, b.light_volumes);
    LoadOptions load_options;
    if (!load_options_from_args(*args, "bench", &load_options))
        return exit_bad_input;
    Scene scene;
    if (!load_scene_or_report(args->positional.empty() ? default_scene() : args->positional[0],
                              load_options, scene))
        return exit_bad_input;
    OffscreenContext context;
    if ((status = open_offscreen_context(context)) != exit_ok)
        return status;
    std::vector<Setting> settings;
    if (!(b.modes ? build_mode_settings(scene, b, settings) : build_settings(scene, b, settings)))
        return exit_bad_input;
    gl::RenderTarget target;
    std::string error;
    if (!target.create(b.width, b.height,
                       gl::output_color_format(scene.color.output == ColorEncoding::Srgb),
                       &error)) {
        std::fprintf(stderr, "lanterne bench: %s\n", error.c_str());
        return exit_missing_gl;
    }
    gl::Query timer = gl::make_query();
    double reference_seconds = 0.0;
    {
        // A frame here renders every setting; an error frame also the reference.
        Progress progress("bench", b.warmup + b.frames + b.error_frames, *args);
        time_settings(b, scene, settings, target, timer, progress);
        if ((status = measure_errors(b, scene, settings, target, timer, &reference_seconds,
                                     progress)) != exit_ok)
            return status;
    }

    std::printf("scene     %s\nrenderer  %s (%s), %s\nsize      %dx%d; %d timed frames per "
                "setting, interleaved; error over %d frames (reference: %.1f s on the CPU)\n\n",
                scene.file.c_str(), gl::renderer_string().c_str(), gl::version_string().c_str(),
                context.kind.c_str(), b.width, b.height, b.frames, b.error_frames,
                reference_seconds);
    bool all_valid = b.modes ? print_mode_rows(settings) : print_rows(settings);
    print_summary(b, settings);
    if ((status = write_outputs(*args, b, scene, settings, context.kind)) != exit_ok)
        return status;
    return all_valid ? exit_ok : exit_failure;
}

} // namespace lanterne::app

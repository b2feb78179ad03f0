// lanterne bench: what each quality setting costs and how far it is from the
// exact answer, in one table, one run.
#include "bench.h"
#include "commands.h"
#include "frame_timing.h"
#include "options.h"
#include "progress.h"
#include "resources.h"
#include "say.h"

#include "backend/backend.h"
#include "gl/gl.h"
#include "reference/reference.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

namespace lanterne::app {

namespace {

const CommandSpec& bench_spec() {
    static const CommandSpec spec{
        "bench",
        "[SCENE]",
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
          "instead of the tiers: the scene's tier with the economy in each --mipmaps setting\n"
          "                          and without it (naive), each compared with its own filtering"},
         {"--scale", false, false,
          "instead: the generated hall, ms per frame against the number of lights, with\n"
          "                          and without the economy, and with the scissor alone"},
         {"--objects", true, false, "with --scale: objects on the hall's grid (default 1000)"},
         {"--relief", true, false, "with --scale: triangles of the relief mesh (default 1000000)"},
         {"--lights", true, false, "with --scale: light counts (default 1,4,16,64,256)"},
         light_volumes_option(),
         antialias_option(),
         reversed_depth_option(),
         disable_option(),
         confine_option(),
         background_option(),
         max_image_pixels_option(),
         max_total_image_pixels_option(),
         quiet_option()}};
    return spec;
}

int read_options(const Args& args, Bench& b) {
    if (!size_from_args(args, "bench", &b.width, &b.height))
        return exit_bad_input;
    if (!args.has("--scale"))
        for (const char* option : {"--objects", "--relief", "--lights"})
            if (args.has(option)) {
                say(stderr, "lanterne bench: %s goes with --scale\n", option);
                return exit_bad_input;
            }
    if (!whole_option(args, "--frames", 1, 100000, &b.frames) ||
        !whole_option(args, "--warmup", 0, 100000, &b.warmup) ||
        !whole_option(args, "--error-frames", 0, 1000, &b.error_frames)) {
        say(stderr, "lanterne bench: --frames, --warmup and --error-frames take whole numbers\n");
        return exit_bad_input;
    }
    if (args.has("--chart") && !has_extension(args.value("--chart", ""), ".svg")) {
        say(stderr,
            "lanterne bench: --chart: \"%s\": the chart is drawn as SVG; name "
            "the file .svg\n",
            args.value("--chart", "").c_str());
        return exit_bad_input;
    }
    b.modes = args.has("--modes");
    if (b.modes && args.has("--scale")) {
        say(stderr, "lanterne bench: --modes and --scale are two different tables; "
                    "give one\n");
        return exit_bad_input;
    }
    if (args.has("--chart") && b.error_frames == 0) {
        say(stderr, "lanterne bench: --chart plots error against time: it needs "
                    "--error-frames of 1 or more\n");
        return exit_bad_input;
    }
    RenderSettings given;
    for (const auto& [option, parse] : {std::pair{"--light-volumes", parse_light_volumes},
                                        std::pair{"--reversed-depth", parse_reversed_depth}})
        if (args.has(option) && !parse(args.value(option, ""), &given)) {
            say(stderr, "lanterne bench: %s: expected auto, on or off, got \"%s\"\n", option,
                args.value(option, "").c_str());
            return exit_bad_input;
        }
    std::string error;
    int samples = 0;
    if (!antialias_from_args(args, &samples, &error)) {
        say(stderr, "lanterne bench: %s\n", error.c_str());
        return exit_bad_input;
    }
    if (samples > 0)
        b.antialias = {samples};
    b.light_volumes = given.light_volumes;
    b.reversed_depth = given.reversed_depth;
    return toggles_from_args(args, "bench", &b.toggles) ? exit_ok : exit_bad_input;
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
        // The samples the GL gave, which may be more than asked.
        if (const gl::MultisampleTarget& m = s.timed->back_end().multisample_target())
            s.row.antialias = m.samples();
    }
    // A request the GL rounded up to a count already benched (llvmpipe: 4 for 2).
    std::set<int> seen;
    settings.erase(std::remove_if(settings.begin(), settings.end(),
                                  [&](const Setting& s) {
                                      return s.row.antialias > 1 &&
                                             !seen.insert(s.row.antialias).second;
                                  }),
                   settings.end());
}

// Each setting's error on `error_frames` frames; the reference's CPU seconds.
int measure_errors(const Bench& b, const Scene& scene, std::vector<Setting>& settings,
                   const gl::RenderTarget& target, const gl::Query& timer, double* seconds,
                   Progress& progress) {
    gl::RenderTarget floats;
    std::string error;
    if (b.error_frames > 0 && !floats.create(b.width, b.height, GL_RGBA32F, &error)) {
        say(stderr, "lanterne bench: %s\n", error.c_str());
        return exit_missing_gl;
    }
    for (int k = 0; k < b.error_frames; ++k) {
        progress.show(b.warmup + b.frames + k);
        double time = 10.0 * (k + 0.5) / b.error_frames;
        FrameView view = view_at(scene.camera, time, b.width, b.height);
        ReferenceOptions options = reference_options(b.toggles);
        if (!settings.empty())
            options.texture_side_limit =
                texture_side_limit(settings.front().settings.max_texture_size);
        // One reference per sample count, supersampled at the GL's positions.
        std::map<int, ReferenceImage> references;
        for (Setting& s : settings) {
            render_timed(s.compared(), target, view, b.toggles, timer);
            std::vector<std::uint8_t> pixels = target.read_rgba8();
            const int samples = s.compared().settings().antialias;
            if (!references.count(samples)) {
                options.sample_positions = reference_sample_positions(s.compared());
                references[samples] =
                    render_reference(scene, view.camera, time, b.width, b.height, options);
                *seconds += references[samples].seconds;
            }
            const ReferenceImage& reference = references[samples];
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

} // namespace

int run_bench(const std::vector<std::string>& argv) {
    Bench b;
    if (!b.parse(bench_spec(), argv))
        return b.status;
    int status = read_options(b.args, b);
    if (status != exit_ok)
        return status;
    if (b.args.has("--scale"))
        return run_scale_bench(b, b.width, b.height, b.light_volumes);
    if (!b.load_scene(b.args.positional.empty() ? default_scene() : b.args.positional[0]) ||
        !bench_outputs_clear(b) || !b.open_context())
        return b.status;
    const Scene& scene = b.scene;
    std::vector<Setting> settings;
    if (!(b.modes ? build_mode_settings(scene, b, settings) : build_settings(scene, b, settings)))
        return exit_bad_input;
    gl::RenderTarget target;
    std::string error;
    if (!target.create(b.width, b.height,
                       gl::output_color_format(scene.color.output == ColorEncoding::Srgb),
                       &error)) {
        say(stderr, "lanterne bench: %s\n", error.c_str());
        return exit_missing_gl;
    }
    gl::Query timer = gl::make_query();
    double reference_seconds = 0.0;
    {
        // A frame here renders every setting; an error frame also the reference.
        Progress progress("bench", b.warmup + b.frames + b.error_frames, b.args);
        time_settings(b, scene, settings, target, timer, progress);
        if ((status = measure_errors(b, scene, settings, target, timer, &reference_seconds,
                                     progress)) != exit_ok)
            return status;
    }

    say(stdout,
        "scene     %s\nrenderer  %s (%s), %s\nsize      %dx%d; %d timed frames per "
        "setting, interleaved; error over %d frames (reference: %.1f s on the CPU)\n",
        scene.file.c_str(), gl::renderer_string().c_str(), gl::version_string().c_str(),
        b.context.kind.c_str(), b.width, b.height, b.frames, b.error_frames, reference_seconds);
    print_notes(scene);
    bool all_valid = b.modes ? print_mode_rows(settings) : print_rows(settings);
    print_summary(b, settings);
    if ((status = write_outputs(b, settings)) != exit_ok)
        return status;
    return all_valid ? exit_ok : exit_failure;
}

} // namespace lanterne::app

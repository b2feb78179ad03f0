// lanterne reference: the exact answer, rendered on the CPU.
#include "commands.h"
#include "options.h"
#include "prologue.h"
#include "say.h"

#include "io/image_file.h"
#include "io/io.h"
#include "reference/reference.h"
#include "scene/state.h"

#include <cmath>
#include <cstdio>

namespace lanterne::app {

namespace {

const CommandSpec& reference_spec() {
    static const CommandSpec spec{
        "reference",
        "SCENE",
        "Renders the scene at one time on the CPU by ray casting, computing the lighting\n"
        "equation of the GPU programs in double precision: exact tangent frames, light\n"
        "and eye vectors at every pixel, exact normalization, analytic attenuation and\n"
        "bilinear texture sampling without mipmaps. No GL needed. Writes an 8-bit PNG\n"
        "(written atomically) and, with --pfm, the linear float image.",
        1,
        1,
        {{"--time", true, false, "the scene time in seconds (default 0)"},
         {"--size", true, false, "WxH (default 640x480)"},
         {"--out", true, false, "the PNG to write (required)"},
         {"--pfm", true, false, "also write the float image as PFM (little-endian RGB)"},
         {"--threads", true, false, "worker threads (default 0: one per hardware thread)"},
         disable_option(),
         antialias_option(),
         confine_option(),
         background_option(),
         max_image_pixels_option(),
         max_total_image_pixels_option()}};
    return spec;
}

struct ReferenceRequest {
    std::string out;
    double time = 0.0;
    int width = 640, height = 480;
    ReferenceOptions options;
};

// The options besides the scene; false after printing what is wrong.
bool request_from_args(const Args& args, ReferenceRequest* r) {
    if (!args.has("--out")) {
        say_text(stderr, "lanterne reference: --out FILE.png is required\nusage: " +
                             usage_line(reference_spec()) + " (see --help)\n");
        return false;
    }
    r->out = args.value("--out", "");
    if (r->out.empty()) {
        say(stderr, "lanterne reference: --out: expected a file name\n");
        return false;
    }
    // The encoders write PNG and PFM whatever the name says: a photo.jpg that
    // holds a PNG is refused here rather than written.
    if (!has_extension(r->out, ".png")) {
        say(stderr,
            "lanterne reference: --out: \"%s\": the reference is written as PNG; name "
            "the file .png\n",
            r->out.c_str());
        return false;
    }
    if (args.has("--pfm") && !has_extension(args.value("--pfm", ""), ".pfm")) {
        say(stderr,
            "lanterne reference: --pfm: \"%s\": the float image is written as PFM; "
            "name the file .pfm\n",
            args.value("--pfm", "").c_str());
        return false;
    }
    if (args.has("--time") && !parse_double(args.value("--time", ""), &r->time)) {
        say(stderr, "lanterne reference: --time: \"%s\" is not a number of seconds\n",
            args.value("--time", "").c_str());
        return false;
    }
    if (!size_from_args(args, "reference", &r->width, &r->height))
        return false;
    if (!whole_option(args, "--threads", 0, 4096, &r->options.threads)) {
        say(stderr,
            "lanterne reference: --threads: expected a whole number (0: one per "
            "hardware thread), got \"%s\"\n",
            args.value("--threads", "").c_str());
        return false;
    }
    if (args.has("--disable")) {
        RenderToggles toggles;
        if (!toggles_from_args(args, "reference", &toggles))
            return false;
        const int threads = r->options.threads;
        r->options = reference_options(toggles);
        r->options.threads = threads; // --threads given before or after --disable
    }
    return true;
}

// The PNG shows a NaN as black: a reference that is not a number anywhere is no
// answer, and says so rather than pass for a dark pixel.
bool report_non_finite(const ReferenceImage& image) {
    std::size_t nan_count = 0, inf_count = 0;
    for (double v : image.rgb) {
        nan_count += std::isnan(v);
        inf_count += std::isinf(v);
    }
    if (nan_count + inf_count == 0)
        return false;
    say(stderr,
        "lanterne reference: the image has %zu NaN and %zu Inf colour values (written "
        "black in the PNG): an error of the reference or the scene\n",
        nan_count, inf_count);
    return true;
}

} // namespace

int run_reference(const std::vector<std::string>& argv) {
    Prologue p("reference");
    if (!p.parse(reference_spec(), argv))
        return p.status;
    ReferenceRequest r;
    if (!request_from_args(p.args, &r))
        return exit_bad_input;
    if (!p.load_scene(p.args.positional[0]))
        return p.status;
    const Scene& scene = p.scene;
    const Args& args = p.args;
    // Without a GL context, the standard positions of the GL's patterns (Mesa's).
    int samples = scene.antialias;
    std::string error;
    if (!antialias_from_args(args, &samples, &error)) {
        say(stderr, "lanterne reference: %s\n", error.c_str());
        return exit_bad_input;
    }
    r.options.sample_positions = standard_sample_positions(samples);
    RunFiles files;
    p.add_scene_inputs(files);
    files.output(r.out, "--out");
    if (args.has("--pfm"))
        files.output(args.value("--pfm", ""), "--pfm");
    if (!p.outputs_clear(files))
        return p.status;

    const CameraState camera = camera_at(scene.camera, r.time);
    const ReferenceImage image =
        render_reference(scene, camera, r.time, r.width, r.height, r.options);
    const std::vector<std::uint8_t> pixels = to_rgba8(image);
    if (!write_png_atomic(r.out, r.width, r.height, 4, pixels.data(), &error, OutputName::Named) ||
        (args.has("--pfm") && !write_pfm(args.value("--pfm", ""), image, &error))) {
        say(stderr, "lanterne reference: %s\n", error.c_str());
        return exit_failure;
    }
    say(stdout, "%s  %dx%d  t=%.3f  %.3f s on %d thread%s\n", r.out.c_str(), r.width, r.height,
        r.time, image.seconds, image.threads_used, image.threads_used == 1 ? "" : "s");
    if (args.has("--pfm"))
        say(stdout, "%s\n", args.value("--pfm", "").c_str());
    return report_non_finite(image) ? exit_failure : exit_ok;
}

} // namespace lanterne::app

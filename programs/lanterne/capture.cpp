// lanterne check, capture and bench: everything that renders without a visible window.
#include "app.h"

#include "backend/backend.h"
#include "base/files.h"
#include "gl/gl.h"
#include "io/image_file.h"
#include "io/io.h"
#include "reference/reference.h"
#include "report/report.h"
#include "scene/color.h"
#include "scene/framing.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

namespace lanterne::app {

namespace fs = std::filesystem;

namespace {

// Real models come in any unit (a chair 7.5 tall, a box 560 wide): the world
// bounds of the scene and of each object, as a scene without a camera is framed
// with them, tell where to put the camera and how large to make the lights.
void print_world_bounds(const Scene& scene) {
    const SceneBounds bounds = world_bounds(scene);
    auto vec = [](const glm::dvec3& v) {
        char text[96];
        std::snprintf(text, sizeof text, "[%.4g, %.4g, %.4g]", v.x, v.y, v.z);
        return std::string(text);
    };
    if (bounds.scene.empty()) {
        std::printf("  bounds: nothing to draw\n");
        return;
    }
    const glm::dvec3 size = bounds.scene.max - bounds.scene.min;
    std::printf("  bounds: %s to %s (%.4g x %.4g x %.4g)\n", vec(bounds.scene.min).c_str(),
                vec(bounds.scene.max).c_str(), size.x, size.y, size.z);
    constexpr std::size_t listed = 20;
    for (std::size_t i = 0; i < bounds.objects.size() && i < listed; ++i) {
        const WorldBox& o = bounds.objects[i];
        if (!o.empty())
            std::printf("    %s: %s to %s\n", scene.objects[i].name.c_str(), vec(o.min).c_str(),
                        vec(o.max).c_str());
        else
            std::printf("    %s: no triangles\n", scene.objects[i].name.c_str());
    }
    if (bounds.objects.size() > listed)
        std::printf("    ... and %zu more objects\n", bounds.objects.size() - listed);
}

} // namespace

int run_check(const std::vector<std::string>& argv) {
    const CommandSpec spec{
        "check",
        "SCENE [--confine DIR] [--max-image-pixels N]",
        "Validates a scene and every asset it names (meshes, MTL files, images,\n"
        "custom programs' files) without opening a window. Lists every error.\n"
        "Custom ARB programs are read, not compiled: that needs a GL context,\n"
        "and capture and play report their errors.",
        1,
        1,
        {confine_option(), max_image_pixels_option()}};
    int status = exit_ok;
    std::optional<Args> args = parse_args(spec, argv, &status);
    if (!args)
        return status;
    LoadOptions load_options;
    if (!load_options_from_args(*args, "check", &load_options))
        return exit_bad_input;
    Scene scene;
    LoadRecord record;
    if (!load_scene_or_report(args->positional[0], load_options, scene, true, &record))
        return exit_bad_input;
    std::size_t triangles = 0;
    for (const Mesh& m : scene.meshes)
        triangles += m.triangle_count();
    std::printf("%s: ok: %zu objects, %zu lights, %zu materials, %zu textures, %zu meshes "
                "(%zu triangles)\n",
                scene.file.c_str(), scene.objects.size(), scene.lights.size(),
                scene.materials.size(), scene.textures.size(), scene.meshes.size(), triangles);
    print_world_bounds(scene);
    std::printf("color: %s\n", describe(scene.color).c_str());
    // How the MTL files were read: only here, so that capture and play stay quiet.
    for (const Diagnostic& note : record.notes)
        std::printf("  %s\n", note.to_string().c_str());
    return exit_ok;
}

namespace {

const CommandSpec& capture_spec() {
    static const CommandSpec spec{
        "capture",
        "SCENE [--script CAPTURE.json] [--time T]... [--frames A-B] [--size WxH] [--out DIR]\n"
        "       [--report FILE] [--expect DIR [--max-diff N] [--max-fraction F]] [--confine DIR] "
        "[--max-image-pixels N]",
        "Renders the scene off-screen (a framebuffer object) at the given scene times and\n"
        "writes one PNG per frame, each written atomically. Without --script or --time,\n"
        "renders time 0. The report (JSON) gives per frame its index, file, time, gpu_ms,\n"
        "cpu_ms, passes, draws and triangles, and each program's native instruction count;\n"
        "it is rewritten (atomically) after every frame, so an interrupted capture leaves\n"
        "the report of the frames it finished. --frames renders part of the list with the\n"
        "names and report entries of the whole run (merge-reports joins the parts).\n"
        "--expect compares each frame with DIR/NAME.png as `lanterne compare` does and\n"
        "exits 1 when one is beyond the limits.\n" +
            std::string(offscreen_context_help()),
        1,
        1,
        {{"--script", true, false, "capture script: {\"size\": [w, h], \"frames\": [...]}"},
         {"--time", true, true, "a scene time in seconds (repeatable)"},
         {"--frames", true, false,
          "A-B: only frames A to B (from 0, both included) of the script's, then the\n"
          "                          --time values' list"},
         {"--size", true, false, "WxH (default: the script's, else 640x480)"},
         {"--out", true, false, "output directory (default: out)"},
         {"--report", true, false, "write the JSON report to FILE"},
         quality_option(),
         attenuation_size_option(),
         mipmaps_option(),
         light_volumes_option(),
         {"--no-economy", false, false,
          "draw every light on every object over the whole screen with the full program\n"
          "                          (the tutorial's naive cost, to measure what the economy "
          "saves)"},
         {"--reference", false, false,
          "compare each frame with the CPU reference: error figures in the report and a\n"
          "                          heat map NAME_error.png (textures sampled without mipmaps, as "
          "the reference does);\n"
          "                          exits 1 when a comparison is invalid (NaN or Inf in either "
          "image)"},
         disable_option(),
         {"--expect", true, false,
          "folder of expected images: compare each frame, differences in OUT/diff/"},
         max_diff_option(),
         max_fraction_option(),
         confine_option(),
         max_image_pixels_option(),
         quiet_option()}};
    return spec;
}

// Everything a capture needs, checked before a window opens.
struct Capture {
    Scene scene;
    RenderSettings settings;
    RenderToggles toggles;
    LoadOptions load_options; // the scene's and the script's
    CaptureScript script;
    bool with_reference = false;
    fs::path out_dir;
    bool comparisons_valid = true;
    // The frames of the whole list, and the index in it of script.frames[0].
    std::size_t frames_total = 0, first_index = 0;
    std::string expect_dir;
    report::DiffLimits limits;
    std::string gl_context; // OffscreenContext::kind
};

void fail(const std::string& message) {
    std::fprintf(stderr, "lanterne capture: %s\n", message.c_str());
}

// The script's frames, then one per --time.
int read_frames(const Args& args, Capture& c) {
    if (args.has("--script")) {
        Diagnostics diag;
        c.script =
            parse_capture_script(args.value("--script", ""), c.scene.camera, diag, c.load_options);
        if (!diag.empty()) {
            std::fputs(diag.to_string().c_str(), stderr);
            return exit_bad_input;
        }
    }
    for (const std::string& time : args.all("--time")) {
        CaptureFrame frame;
        if (!parse_double(time, &frame.time)) {
            fail("--time: \"" + time + "\" is not a number of seconds");
            return exit_bad_input;
        }
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04zu", c.script.frames.size());
        frame.name = name;
        c.script.frames.push_back(frame);
    }
    if (c.script.frames.size() > kMaxCaptureFrames) {
        fail("--time: " + std::to_string(c.script.frames.size()) +
             " frames in all (the script's and --time's), more than the limit of " +
             std::to_string(kMaxCaptureFrames));
        return exit_bad_input;
    }
    if (c.script.frames.empty())
        c.script.frames.push_back({0.0, "frame_0000", false, {}});
    c.frames_total = c.script.frames.size();
    if (args.has("--frames")) {
        const std::string range = args.value("--frames", "");
        const std::size_t dash = range.find('-', 1);
        const double last = double(c.frames_total - 1);
        int first = 0, last_frame = 0;
        if (dash == std::string::npos || !parse_whole(range.substr(0, dash), 0, last, &first) ||
            !parse_whole(range.substr(dash + 1), first, last, &last_frame)) {
            fail("--frames: expected A-B with 0 <= A <= B <= " +
                 std::to_string(c.frames_total - 1) + " (frames counted from 0 of the " +
                 std::to_string(c.frames_total) + " in the list), got \"" + range + "\"");
            return exit_bad_input;
        }
        c.first_index = std::size_t(first);
        c.script.frames = std::vector<CaptureFrame>(c.script.frames.begin() + first,
                                                    c.script.frames.begin() + last_frame + 1);
    }
    return size_from_args(args, "capture", &c.script.width, &c.script.height) ? exit_ok
                                                                              : exit_bad_input;
}

// Frame "a" has its heat map in a_error.png: a frame named "a_error" would be
// overwritten by it (or overwrite it). Refused before anything is rendered, so
// that the person renames the frame rather than finding one output missing.
int check_heat_map_names(const CaptureScript& script) {
    std::set<std::string> names;
    for (const CaptureFrame& frame : script.frames)
        names.insert(frame.name);
    for (const CaptureFrame& frame : script.frames)
        if (names.count(frame.name + "_error")) {
            fail("--reference: frame \"" + frame.name + "_error\" has the name of frame \"" +
                 frame.name + "\"'s heat map " + frame.name +
                 "_error.png: rename one of the two frames");
            return exit_bad_input;
        }
    return exit_ok;
}

int prepare(const Args& args, Capture& c) {
    std::string error;
    if (args.has("--disable") && !parse_disabled(args.value("--disable", ""), &c.toggles, &error)) {
        fail("--disable: " + error);
        return exit_bad_input;
    }
    if (!load_options_from_args(args, "capture", &c.load_options) ||
        !load_scene_or_report(args.positional[0], c.load_options, c.scene))
        return exit_bad_input;
    if (!settings_from_args(args, c.scene, &c.settings, &error)) {
        fail(error);
        return exit_bad_input;
    }
    c.settings.economy = !args.has("--no-economy");
    c.with_reference = args.has("--reference");
    if (args.has("--expect")) {
        c.expect_dir = args.value("--expect", "");
        if (!fs::is_directory(c.expect_dir)) {
            fail("--expect: no folder " + c.expect_dir);
            return exit_bad_input;
        }
    } else if (args.has("--max-diff") || args.has("--max-fraction")) {
        fail("--max-diff and --max-fraction go with --expect");
        return exit_bad_input;
    }
    if (!limits_from_args(args, "capture", &c.limits))
        return exit_bad_input;
    if (c.with_reference)
        c.settings.mipmaps = false; // so the error measures the lighting, not filtering
    if (int status = read_frames(args, c); status != exit_ok)
        return status;
    return c.with_reference ? check_heat_map_names(c.script) : exit_ok;
}

// A report that cannot be written is found out before any frame is rendered,
// once the output folder exists: the report may go inside it.
int prepare_outputs(const Args& args, Capture& c) {
    c.out_dir = args.value("--out", "out");
    std::error_code ec;
    fs::create_directories(c.out_dir, ec);
    if (ec) {
        fail("cannot create " + c.out_dir.string() + ": " + ec.message());
        return exit_failure;
    }
    if (args.has("--report")) {
        const std::string report = args.value("--report", "");
        fs::path dir = fs::path(report).parent_path();
        if (!dir.empty() && !fs::is_directory(dir)) {
            fail("--report: no directory " + dir.string());
            return exit_bad_input;
        }
        std::string error;
        if (!check_writable(report, &error)) {
            fail(error);
            return exit_failure;
        }
    }
    return exit_ok;
}

const char* texture_filtering_text(const Capture& c) {
    if (c.with_reference)
        return "bilinear without mipmaps, as the reference samples, so the error measures the "
               "lighting and not filtering";
    if (!c.settings.mipmaps)
        return "bilinear without mipmaps (--mipmaps off)";
    return c.settings.mipmaps_where_minified
               ? "trilinear where a texture may be minified, bilinear where it is magnified all "
                 "over (--mipmaps auto)"
               : "trilinear with mipmaps (--mipmaps on)";
}

nlohmann::json report_header(const Capture& c) {
    return {{"scene", c.scene.file},
            {"renderer", gl::renderer_string()},
            {"gl_version", gl::version_string()},
            {"gl_context", c.gl_context},
            {"size", {c.script.width, c.script.height}},
            {"frames_total", c.frames_total},
            {"quality", quality_name(c.settings.quality)},
            {"economy", c.settings.economy},
            // null where the tier computes attenuation in its program
            {"attenuation_size", c.settings.quality == Quality::Precise
                                     ? nlohmann::json(nullptr)
                                     : nlohmann::json(attenuation_texture_size(c.settings))},
            {"texture_filtering", texture_filtering_text(c)},
            {"frames", nlohmann::json::array()}};
}

// Adds the frame's error against the reference to `entry` and writes its heat
// map. An invalid comparison (a NaN or Inf in either image, no pixel compared)
// clears `comparisons_valid`: capture then fails once everything is written.
int compare_frame(Capture& c, Renderer& renderer, const FrameView& view,
                  const std::vector<std::uint8_t>& pixels, const std::string& name,
                  nlohmann::json& entry) {
    ReferenceImage reference = render_reference(c.scene, view.camera, view.time, view.width,
                                                view.height, reference_options(c.toggles));
    // An 8-bit framebuffer cannot hold NaN or Inf: they are counted on a float
    // render of the same frame, where whatever the programs computed survives.
    gl::RenderTarget floats;
    std::string error;
    if (!floats.create(view.width, view.height, GL_RGBA32F, &error)) {
        fail(error);
        return exit_missing_gl;
    }
    floats.bind();
    renderer.render(view, c.toggles);
    report::FrameComparison compared =
        report::compare_frame(pixels, floats.read_rgba32f(), reference);
    const fs::path heat_map = c.out_dir / (name + "_error.png");
    if (!write_png_atomic(heat_map.string(), view.width, view.height, 4, compared.heat_map.data(),
                          &error)) {
        fail(error);
        return exit_failure;
    }
    const ErrorReport& e = compared.error;
    if (e.valid()) {
        std::printf("    error: rmse %.5f  psnr %.2f dB  max %.4f  p99 %.4f  %zu black "
                    "mismatches  (%zu silhouette and %zu shadow-boundary pixels excluded; "
                    "reference %.2f s)\n",
                    e.rmse, e.psnr, e.max_abs, e.p99, e.black_mismatch_pixels,
                    e.excluded_pixels - e.shadow_boundary_pixels, e.shadow_boundary_pixels,
                    reference.seconds);
    } else {
        std::printf("    error: invalid comparison: %s\n", e.invalid_reason.c_str());
        std::fprintf(stderr,
                     "lanterne capture: %s (t=%.3f): invalid comparison with the "
                     "reference: %s\n",
                     name.c_str(), view.time, e.invalid_reason.c_str());
        c.comparisons_valid = false;
    }
    report::add_comparison(entry, e, reference.seconds, heat_map.string());
    return exit_ok;
}

// Renders, writes and reports one frame (and its comparison with --reference).
int capture_frame(Capture& c, Renderer& renderer, const gl::RenderTarget& target,
                  const gl::Query& timer, const CaptureFrame& frame, std::size_t index,
                  nlohmann::json& frames) {
    const Camera& camera = frame.has_camera ? frame.camera : c.scene.camera;
    FrameView view = view_at(camera, frame.time, c.script.width, c.script.height);
    TimedFrame timed = render_timed(renderer, target, view, c.toggles, timer);
    std::vector<std::uint8_t> pixels = target.read_rgba8();
    fs::path file = c.out_dir / (frame.name + ".png");
    std::string error;
    if (!write_png_atomic(file.string(), c.script.width, c.script.height, 4, pixels.data(),
                          &error)) {
        fail(error);
        return exit_failure;
    }
    std::printf("%s  t=%.3f  %.2f ms  %d passes  %d draws\n", file.c_str(), frame.time,
                timed.cpu_ms, timed.stats.passes, timed.stats.draws);
    // The counters need occlusion queries and an extra pass per light: a second
    // render of the same frame, so the timing above is not disturbed.
    FrameView counting = view;
    counting.count_fragments = true;
    target.bind();
    report::CapturedFrame captured{file.string(),
                                   frame.name,
                                   frame.time,
                                   timed.gpu_ms,
                                   timed.cpu_ms,
                                   timed.stats,
                                   renderer.render(counting, c.toggles)};
    nlohmann::json entry = report::captured_frame_json(captured);
    // Its place in the whole list, the same in a part (--frames) as in one run.
    entry["index"] = index;
    if (c.with_reference)
        if (int status = compare_frame(c, renderer, view, pixels, frame.name, entry);
            status != exit_ok)
            return status;
    frames.push_back(entry);
    return exit_ok;
}

// Each frame written against EXPECT/NAME.png; heat maps are derived and left out.
int compare_with_expected(const Capture& c) {
    std::vector<ImagePair> pairs;
    for (const CaptureFrame& frame : c.script.frames) {
        const fs::path expected = fs::path(c.expect_dir) / (frame.name + ".png");
        pairs.push_back({frame.name, fs::exists(expected) ? expected.string() : "",
                         (c.out_dir / (frame.name + ".png")).string()});
    }
    CompareOptions options;
    options.limits = c.limits;
    options.difference_dir = c.out_dir / "diff";
    options.summary_path = (options.difference_dir / "compare.json").string();
    options.expected_label = c.expect_dir;
    options.actual_label = c.out_dir.string();
    const int status = compare_images(pairs, options, "capture");
    if (status == exit_failure)
        fail("frames differ from the expected images in " + c.expect_dir + " (see above)");
    return status;
}

} // namespace

int run_capture(const std::vector<std::string>& argv) {
    int status = exit_ok;
    std::optional<Args> args = parse_args(capture_spec(), argv, &status);
    if (!args)
        return status;
    Capture c;
    if ((status = prepare(*args, c)) != exit_ok)
        return status;
    OffscreenContext context;
    if ((status = open_offscreen_context(context)) != exit_ok)
        return status;
    c.gl_context = context.kind;
    std::unique_ptr<Renderer> renderer = build_renderer(c.scene, c.settings);
    if (!renderer)
        return exit_bad_input;
    gl::RenderTarget target;
    std::string error;
    if (!target.create(c.script.width, c.script.height,
                       gl::output_color_format(c.scene.color.output == ColorEncoding::Srgb),
                       &error)) {
        fail(error);
        return exit_missing_gl;
    }
    if ((status = prepare_outputs(*args, c)) != exit_ok)
        return status;

    gl::Query timer = gl::make_query();
    nlohmann::json report = report_header(c);
    report["programs"] = report::programs_json(renderer->programs());
    const int frame_count = static_cast<int>(c.script.frames.size());
    Progress progress("capture", frame_count, *args);
    for (int k = 0; k < frame_count; ++k) {
        progress.clear();
        if ((status = capture_frame(c, *renderer, target, timer, c.script.frames[k],
                                    c.first_index + k, report["frames"])) != exit_ok)
            return status;
        if (args->has("--report") &&
            !report::write_json(args->value("--report", ""), report, &error)) {
            fail(error);
            return exit_failure;
        }
        progress.show(k + 1);
    }
    progress.clear();
    if (!c.comparisons_valid) {
        fail("a comparison with the reference is invalid (see above): no error figure for it");
        return exit_failure;
    }
    return c.expect_dir.empty() ? exit_ok : compare_with_expected(c);
}

} // namespace lanterne::app

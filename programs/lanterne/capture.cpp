// lanterne capture: frames rendered off-screen, written, reported and compared.
#include "capture.h"
#include "commands.h"
#include "frame_timing.h"
#include "image_comparison.h"
#include "options.h"
#include "progress.h"
#include "say.h"
#include "version.h"

#include "backend/backend.h"
#include "base/files.h"
#include "gl/gl.h"
#include "io/image_file.h"
#include "reference/reference.h"
#include "renderer/renderer.h"
#include "report/report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

namespace lanterne::app {

namespace fs = std::filesystem;

namespace {

const char* texture_filtering_text(const Capture& c) {
    if (c.with_reference)
        return "bilinear without mipmaps, as the reference samples, so the error measures the "
               "lighting and not filtering";
    if (!c.settings.mipmaps)
        return "bilinear without mipmaps (--mipmaps off)";
    if (!samples_mipmaps(c.settings))
        return "bilinear without mipmaps (the fast tier's; --mipmaps auto or on for mipmaps)";
    return c.settings.mipmaps_where_minified
               ? "trilinear where a texture may be minified, bilinear where it is magnified all "
                 "over (--mipmaps auto)"
               : "trilinear with mipmaps (--mipmaps on)";
}

// null where the tier computes attenuation in its program
nlohmann::json attenuation_size_json(const RenderSettings& settings) {
    const int side = tier_attenuation_size(settings);
    return side ? nlohmann::json(side) : nlohmann::json(nullptr);
}

nlohmann::json report_header(const Capture& c) {
    return {{"lanterne_version", version()},
            {"scene", c.scene.file},
            // null without --script: the frames are --time's (or time 0)
            {"script", c.args.has("--script") ? nlohmann::json(c.args.value("--script", ""))
                                              : nlohmann::json(nullptr)},
            {"renderer", gl::renderer_string()},
            {"gl_version", gl::version_string()},
            {"gl_context", c.context.kind},
            {"size", {c.script.width, c.script.height}},
            {"frames_total", c.frames_total},
            {"quality", quality_name(c.settings.quality)},
            {"economy", c.settings.economy},
            {"antialias", c.settings.antialias},
            {"attenuation_size", attenuation_size_json(c.settings)},
            {"texture_filtering", texture_filtering_text(c)}};
}

// Adds the frame's error against the reference to `entry` and writes its heat
// map. An invalid comparison (a NaN or Inf in either image, no pixel compared)
// clears `comparisons_valid`: capture then fails once everything is written.
int compare_frame(Capture& c, Renderer& renderer, const FrameView& view,
                  const std::vector<std::uint8_t>& pixels, const std::string& name,
                  nlohmann::json& entry) {
    ReferenceOptions options = reference_options(c.toggles);
    options.texture_side_limit = texture_side_limit(renderer.settings().max_texture_size);
    options.sample_positions = reference_sample_positions(renderer);
    ReferenceImage reference =
        render_reference(c.scene, view.camera, view.time, view.width, view.height, options);
    // An 8-bit framebuffer cannot hold NaN or Inf: they are counted on a float
    // render of the same frame, where whatever the programs computed survives.
    gl::RenderTarget floats;
    std::string error;
    if (!floats.create(view.width, view.height, GL_RGBA32F, &error)) {
        capture_error(error);
        return exit_missing_gl;
    }
    floats.bind();
    renderer.render(view, c.toggles);
    report::FrameComparison compared =
        report::compare_frame(pixels, floats.read_rgba32f(), reference);
    const fs::path heat_map = c.out_dir / (name + "_error.png");
    if (!write_png_atomic(heat_map.string(), view.width, view.height, 4, compared.heat_map.data(),
                          &error)) {
        capture_error(error);
        return exit_failure;
    }
    const ErrorReport& e = compared.error;
    if (e.valid()) {
        say(stdout,
            "    error: rmse %.5f  psnr %.2f dB  max %.4f  p99 %.4f  %zu black "
            "mismatches  (%zu silhouette and %zu shadow-boundary pixels excluded; "
            "reference %.2f s)\n",
            e.rmse, e.psnr, e.max_abs, e.p99, e.black_mismatch_pixels,
            e.excluded_pixels - e.shadow_boundary_pixels, e.shadow_boundary_pixels,
            reference.seconds);
    } else {
        say(stdout, "    error: invalid comparison: %s\n", e.invalid_reason.c_str());
        say(stderr,
            "lanterne capture: %s (t=%.3f): invalid comparison with the "
            "reference: %s\n",
            name.c_str(), view.time, e.invalid_reason.c_str());
        c.comparisons_valid = false;
    }
    report::add_comparison(entry, e, reference.seconds, heat_map.string());
    if (c.keep_reference) {
        const fs::path kept = c.out_dir / (name + "_reference.png");
        const std::vector<std::uint8_t> rgba = to_rgba8(reference);
        if (!write_png_atomic(kept.string(), view.width, view.height, 4, rgba.data(), &error)) {
            capture_error(error);
            return exit_failure;
        }
        entry["reference_image"] = kept.string();
    }
    return exit_ok;
}

nlohmann::json vector_json(const glm::dvec3& v) {
    return {v.x, v.y, v.z};
}

// The camera the frame was rendered with, after the script and the scene's motion.
nlohmann::json camera_entry(const CameraState& camera) {
    return {{"position", vector_json(camera.position)},
            {"target", vector_json(camera.target)},
            {"up", vector_json(camera.up)},
            {"fov_y_deg", camera.fov_y_deg},
            {"near", camera.near},
            {"far", camera.far}};
}

// Renders, writes and reports one frame (and its comparison with --reference).
int capture_frame(Capture& c, Renderer& renderer, const gl::RenderTarget& target,
                  const gl::Query& timer, const CaptureFrame& frame, std::size_t index,
                  report::CaptureReport& report) {
    const Camera& camera = frame.has_camera ? frame.camera : c.scene.camera;
    FrameView view = view_at(camera, frame.time, c.script.width, c.script.height);
    TimedFrame timed = render_timed(renderer, target, view, c.toggles, timer);
    std::vector<std::uint8_t> pixels = target.read_rgba8();
    fs::path file = c.out_dir / (frame.name + ".png");
    std::string error;
    if (!write_png_atomic(file.string(), c.script.width, c.script.height, 4, pixels.data(),
                          &error)) {
        capture_error(error);
        return exit_failure;
    }
    say(stdout, "%s  t=%.3f  %.2f ms  %d passes  %d draws\n", file.c_str(), frame.time,
        timed.cpu_ms, timed.stats.passes, timed.stats.draws);
    // The report's counters need occlusion queries and an extra pass per light: a
    // second render of the same frame, so the timing above is not disturbed. Without
    // a report nothing reads them, and the frame is rendered once.
    report::CapturedFrame captured{file.string(), frame.name,  frame.time, timed.gpu_ms,
                                   timed.cpu_ms,  timed.stats, timed.stats};
    if (report.file().is_open()) {
        FrameView counting = view;
        counting.count_fragments = true;
        target.bind();
        captured.work = renderer.render(counting, c.toggles);
    }
    // A shadow the stencil may count wrong (issue 19) is said, not silently drawn.
    Diagnostics shadows;
    shadow_overflow_warnings(c.scene, captured.work, shadows);
    for (const Diagnostic& w : shadows.warnings())
        say(stderr, "lanterne capture: %s (t=%.3f): warning: %s\n", frame.name.c_str(), frame.time,
            w.to_string().c_str());
    nlohmann::json entry = report::captured_frame_json(captured, c.report_lights);
    // Its place in the whole list, the same in a part (--frames) as in one run.
    entry["index"] = index;
    entry["camera"] = camera_entry(view.camera);
    if (c.with_reference)
        if (int status = compare_frame(c, renderer, view, pixels, frame.name, entry);
            status != exit_ok)
            return status;
    // Appended as it is finished: the report is valid after every frame.
    if (report.file().is_open() && !report.add_frame(entry, &error)) {
        capture_error(error);
        return exit_failure;
    }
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
    // The frames are the capture's own size, which may be larger than the limit (a
    // capture goes up to 16384x16384): an expected image of that size is compared.
    options.max_image_pixels = std::max(c.load_options.max_image_pixels,
                                        static_cast<long long>(c.script.width) * c.script.height);
    const int status = compare_images(pairs, options, "capture");
    if (status == exit_failure)
        capture_error("frames differ from the expected images in " + c.expect_dir + " (see above)");
    return status;
}

} // namespace

int run_capture(const std::vector<std::string>& argv) {
    Capture c;
    if (!c.parse(capture_spec(), argv))
        return c.status;
    int status = prepare(c);
    if (status != exit_ok)
        return status;
    if (!c.open_context() || !c.build_renderer())
        return c.status;
    gl::RenderTarget target;
    std::string error;
    if (!target.create(c.script.width, c.script.height,
                       gl::output_color_format(c.scene.color.output == ColorEncoding::Srgb),
                       &error)) {
        capture_error(error);
        return exit_missing_gl;
    }
    if ((status = prepare_outputs(c)) != exit_ok)
        return status;

    gl::Query timer = gl::make_query();
    report::CaptureReport report;
    if (c.args.has("--report")) {
        nlohmann::json header = report_header(c);
        header["programs"] = report::programs_json(c.renderer->programs());
        if (!report.open(c.args.value("--report", ""), header, &error)) {
            capture_error(error);
            return exit_failure;
        }
    }
    const int frame_count = static_cast<int>(c.script.frames.size());
    Progress progress("capture", frame_count, c.args);
    for (int k = 0; k < frame_count; ++k) {
        progress.clear();
        if ((status = capture_frame(c, *c.renderer, target, timer, c.script.frames[k],
                                    c.first_index + k, report)) != exit_ok)
            return status;
        progress.show(k + 1);
    }
    progress.clear();
    if (!report.close(&error)) {
        capture_error(error);
        return exit_failure;
    }
    if (!c.comparisons_valid) {
        capture_error(
            "a comparison with the reference is invalid (see above): no error figure for it");
        return exit_failure;
    }
    return c.expect_dir.empty() ? exit_ok : compare_with_expected(c);
}

} // namespace lanterne::app

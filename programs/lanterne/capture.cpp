// lanterne check, capture and bench: everything that renders without a visible window.
#include "app.h"

#include "gl/gl.h"
#include "reference/reference.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace lanterne::app {

namespace fs = std::filesystem;

int run_check(const std::vector<std::string>& argv) {
    const CommandSpec spec{
        "check",
        "SCENE",
        "Validates a scene and every asset it names (meshes, MTL files, images,\n"
        "custom programs' files) without opening a window. Lists every error.\n"
        "Custom ARB programs are read, not compiled: that needs a GL context,\n"
        "and capture and play report their errors.",
        1,
        1,
        {}};
    int status = exit_ok;
    std::optional<Args> args = parse_args(spec, argv, &status);
    if (!args)
        return status;
    Scene scene;
    if (!load_scene_or_report(args->positional[0], scene))
        return exit_bad_input;
    std::size_t triangles = 0;
    for (const Mesh& m : scene.meshes)
        triangles += m.triangle_count();
    std::printf("%s: ok: %zu objects, %zu lights, %zu materials, %zu textures, %zu meshes "
                "(%zu triangles)\n",
                scene.file.c_str(), scene.objects.size(), scene.lights.size(),
                scene.materials.size(), scene.textures.size(), scene.meshes.size(), triangles);
    return exit_ok;
}

namespace {

std::string black_mismatch_rule() {
    char rule[160];
    std::snprintf(rule, sizeof rule,
                  "compared pixels black (every channel below 0.5/255) in one image and lit (a "
                  "channel above %.0f/255) in the other",
                  kBlackMismatchLit * 255.0);
    return rule;
}

// Adds the frame's error against the reference to `entry` and writes its heat map.
// `*valid` is cleared when the comparison is invalid (a NaN or Inf in either
// image, no pixel compared): capture then fails once everything is written.
int compare_frame(const Scene& scene, Renderer& renderer, const FrameView& view,
                  const RenderToggles& toggles, const std::vector<std::uint8_t>& pixels,
                  const fs::path& heat_map_path, nlohmann::json& entry, bool* valid) {
    ReferenceOptions options = reference_options(toggles);
    ReferenceImage reference =
        render_reference(scene, view.camera, view.time, view.width, view.height, options);

    // An 8-bit framebuffer cannot hold NaN or Inf: they are counted on a float
    // render of the same frame, where whatever the programs computed survives.
    gl::RenderTarget floats;
    std::string error;
    if (!floats.create(view.width, view.height, GL_RGBA32F, &error)) {
        std::fprintf(stderr, "lanterne capture: %s\n", error.c_str());
        return exit_missing_gl;
    }
    floats.bind();
    renderer.render(view, toggles);
    std::vector<float> unclamped = floats.read_rgba32f();
    ErrorReport e = compare_with_reference(pixels, unclamped, reference);

    // The heat map is of the float render, so that a NaN shows as full error
    // where the 8-bit frame would have hidden it.
    std::vector<float> frame(pixels.size());
    for (std::size_t i = 0; i < pixels.size(); ++i)
        frame[i] = std::isfinite(unclamped[i]) ? pixels[i] / 255.0f : unclamped[i];
    std::vector<std::uint8_t> heat = error_heat_map(frame, reference);
    if (!write_png_atomic(heat_map_path.string(), view.width, view.height, 4, heat.data(),
                          &error)) {
        std::fprintf(stderr, "lanterne capture: %s\n", error.c_str());
        return exit_failure;
    }
    if (e.valid())
        std::printf("    error: rmse %.5f  psnr %.2f dB  max %.4f  p99 %.4f  %zu black "
                    "mismatches  (%zu silhouette pixels excluded; reference %.2f s)\n",
                    e.rmse, e.psnr, e.max_abs, e.p99, e.black_mismatch_pixels, e.excluded_pixels,
                    reference.seconds);
    else {
        std::printf("    error: invalid comparison: %s\n", e.invalid_reason.c_str());
        std::fprintf(stderr,
                     "lanterne capture: %s (t=%.3f): invalid comparison with the "
                     "reference: %s\n",
                     entry.value("name", "").c_str(), view.time, e.invalid_reason.c_str());
        *valid = false;
    }
    // No figure for an invalid comparison: null, not a number that reads as a score.
    auto figure = [&](double v) { return e.valid() ? nlohmann::json(v) : nlohmann::json(nullptr); };
    entry["error"] = {
        {"valid", e.valid()},
        {"invalid_reason", e.valid() ? nlohmann::json(nullptr) : nlohmann::json(e.invalid_reason)},
        {"rmse", figure(e.rmse)},
        {"psnr", figure(e.psnr)},
        {"max_abs", figure(e.max_abs)},
        {"p99", figure(e.p99)},
        {"compared_pixels", e.compared_pixels},
        {"excluded_pixels", e.excluded_pixels},
        {"excluded_reason",
         "silhouette edges, where rasterization and ray casting may legitimately "
         "see different surfaces (from the reference's object ids and depths)"},
        {"black_mismatch_pixels", e.black_mismatch_pixels},
        {"black_mismatch_rule", black_mismatch_rule()}};
    entry["nan_count"] = e.nan_count;
    entry["inf_count"] = e.inf_count;
    entry["reference_nan_count"] = e.reference_nan_count;
    entry["reference_inf_count"] = e.reference_inf_count;
    entry["reference_seconds"] = reference.seconds;
    entry["heat_map"] = heat_map_path.string();
    return exit_ok;
}

} // namespace

int run_capture(const std::vector<std::string>& argv) {
    const CommandSpec spec{
        "capture",
        "SCENE [--script CAPTURE.json] [--time T]... [--size WxH] [--out DIR] [--report FILE]",
        "Renders the scene off-screen (a framebuffer object) at the given scene times and\n"
        "writes one PNG per frame, each written atomically. Without --script or --time,\n"
        "renders time 0. The report (JSON) gives per frame its file, time, gpu_ms, cpu_ms,\n"
        "passes, draws and triangles, and each program's native instruction count.",
        1,
        1,
        {{"--script", true, false, "capture script: {\"size\": [w, h], \"frames\": [...]}"},
         {"--time", true, true, "a scene time in seconds (repeatable)"},
         {"--size", true, false, "WxH (default: the script's, else 640x480)"},
         {"--out", true, false, "output directory (default: out)"},
         {"--report", true, false, "write the JSON report to FILE"},
         quality_option(),
         attenuation_size_option(),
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
         disable_option()}};
    int status = exit_ok;
    std::optional<Args> args = parse_args(spec, argv, &status);
    if (!args)
        return status;
    RenderToggles toggles;
    std::string error;
    if (args->has("--disable") && !parse_disabled(args->value("--disable", ""), &toggles, &error)) {
        std::fprintf(stderr, "lanterne capture: --disable: %s\n", error.c_str());
        return exit_bad_input;
    }
    Scene scene;
    if (!load_scene_or_report(args->positional[0], scene))
        return exit_bad_input;
    RenderSettings settings;
    if (!settings_from_args(*args, scene, &settings, &error)) {
        std::fprintf(stderr, "lanterne capture: %s\n", error.c_str());
        return exit_bad_input;
    }

    settings.economy = !args->has("--no-economy");
    const bool with_reference = args->has("--reference");
    if (with_reference)
        settings.mipmaps = false; // so the error measures the lighting, not filtering
    CaptureScript script;
    if (args->has("--script")) {
        Diagnostics diag;
        script = parse_capture_script(args->value("--script", ""), scene.camera, diag);
        if (!diag.empty()) {
            std::fputs(diag.to_string().c_str(), stderr);
            return exit_bad_input;
        }
    }
    std::vector<std::string> times = args->all("--time");
    for (std::size_t i = 0; i < times.size(); ++i) {
        CaptureFrame frame;
        if (!parse_double(times[i], &frame.time)) {
            std::fprintf(stderr, "lanterne capture: --time: \"%s\" is not a number of seconds\n",
                         times[i].c_str());
            return exit_bad_input;
        }
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04zu", script.frames.size());
        frame.name = name;
        script.frames.push_back(frame);
    }
    if (script.frames.empty())
        script.frames.push_back({0.0, "frame_0000", false, {}});
    if (!size_from_args(*args, "capture", &script.width, &script.height))
        return exit_bad_input;

    Window window;
    if (int status = open_offscreen_context(window); status != exit_ok)
        return status;
    std::unique_ptr<Renderer> renderer = build_renderer(scene, settings);
    if (!renderer)
        return exit_bad_input;
    gl::RenderTarget target;
    if (!target.create(script.width, script.height, GL_RGBA8, &error)) {
        std::fprintf(stderr, "lanterne capture: %s\n", error.c_str());
        return exit_missing_gl;
    }
    // A report that cannot be written is found out before any frame is rendered.
    if (args->has("--report")) {
        fs::path dir = fs::path(args->value("--report", "")).parent_path();
        if (!dir.empty() && !fs::is_directory(dir)) {
            std::fprintf(stderr, "lanterne capture: --report: no directory %s\n", dir.c_str());
            return exit_bad_input;
        }
    }
    fs::path out_dir = args->value("--out", "out");
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) {
        std::fprintf(stderr, "lanterne capture: cannot create %s: %s\n", out_dir.c_str(),
                     ec.message().c_str());
        return exit_failure;
    }

    gl::Query timer = gl::make_query();
    nlohmann::json report = {
        {"scene", scene.file},
        {"renderer", gl::renderer_string()},
        {"gl_version", gl::version_string()},
        {"size", {script.width, script.height}},
        {"quality", quality_name(settings.quality)},
        {"economy", settings.economy},
        // null where the tier computes attenuation in its program
        {"attenuation_size", settings.quality == Quality::Precise
                                 ? nlohmann::json(nullptr)
                                 : nlohmann::json(attenuation_texture_size(settings))},
        {"texture_filtering", with_reference
                                  ? "bilinear without mipmaps, as the reference samples, so "
                                    "the error measures the lighting and not filtering"
                                  : "trilinear with mipmaps"},
        {"frames", nlohmann::json::array()}};
    bool comparisons_valid = true;
    for (const CaptureFrame& frame : script.frames) {
        const Camera& camera = frame.has_camera ? frame.camera : scene.camera;
        FrameView view = view_at(camera, frame.time, script.width, script.height);
        TimedFrame timed = render_timed(*renderer, target, view, toggles, timer);
        std::vector<std::uint8_t> pixels = target.read_rgba8();
        fs::path file = out_dir / (frame.name + ".png");
        if (!write_png_atomic(file.string(), script.width, script.height, 4, pixels.data(),
                              &error)) {
            std::fprintf(stderr, "lanterne capture: %s\n", error.c_str());
            return exit_failure;
        }
        std::printf("%s  t=%.3f  %.2f ms  %d passes  %d draws\n", file.c_str(), frame.time,
                    timed.cpu_ms, timed.stats.passes, timed.stats.draws);
        // The counters need occlusion queries and an extra pass per light: a second
        // render of the same frame, so the timing above is not disturbed.
        FrameView counting = view;
        counting.count_fragments = true;
        target.bind();
        FrameStats work = renderer->render(counting, toggles);
        nlohmann::json lights = nlohmann::json::array();
        for (const LightStats& light : work.lights)
            lights.push_back(
                {{"name", light.name},
                 {"skipped", light.skipped != nullptr},
                 {"skip_reason", light.skipped ? light.skipped : ""},
                 {"draws", light.draws},
                 {"triangles", light.triangles},
                 {"fragments_shaded", light.fragments_shaded},
                 {"fragments_useful", light.fragments_useful},
                 {"scissor",
                  {light.scissor[0], light.scissor[1], light.scissor[2], light.scissor[3]}}});
        nlohmann::json entry = {{"file", file.string()},
                                {"name", frame.name},
                                {"time", frame.time},
                                {"gpu_ms", timed.gpu_ms},
                                {"cpu_ms", timed.cpu_ms},
                                {"passes", timed.stats.passes},
                                {"draws", timed.stats.draws},
                                {"triangles", timed.stats.triangles},
                                {"fragments_shaded", work.fragments_shaded},
                                {"fragments_useful", work.fragments_useful},
                                {"lights", lights}};
        if (with_reference) {
            if (int status =
                    compare_frame(scene, *renderer, view, toggles, pixels,
                                  out_dir / (frame.name + "_error.png"), entry, &comparisons_valid);
                status != exit_ok)
                return status;
        }
        report["frames"].push_back(entry);
    }
    nlohmann::json programs = nlohmann::json::array();
    for (const ProgramReport& p : renderer->programs())
        programs.push_back({{"name", p.name},
                            {"features", p.features},
                            {"target", p.target},
                            {"native_instructions", p.native_instructions}});
    report["programs"] = programs;
    if (args->has("--report")) {
        std::string path = args->value("--report", "");
        std::string tmp = path + ".tmp";
        {
            std::ofstream out(tmp);
            out << report.dump(2) << "\n";
            if (!out) {
                fs::remove(tmp, ec);
                std::fprintf(stderr, "lanterne capture: cannot write %s\n", path.c_str());
                return exit_failure;
            }
        }
        fs::rename(tmp, path, ec);
        if (ec) {
            fs::remove(tmp, ec);
            std::fprintf(stderr, "lanterne capture: cannot write %s: %s\n", path.c_str(),
                         ec.message().c_str());
            return exit_failure;
        }
    }
    if (!comparisons_valid) {
        std::fprintf(stderr, "lanterne capture: a comparison with the reference is invalid (see "
                             "above): no error figure for it\n");
        return exit_failure;
    }
    return exit_ok;
}

} // namespace lanterne::app

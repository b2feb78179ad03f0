// lanterne check, capture and bench: everything that renders without a visible window.
#include "app.h"

#include "gl/gl.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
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
        "custom programs' files) without opening a window. Lists every error.",
        1,
        1,
        {}};
    std::optional<Args> args = parse_args(spec, argv);
    if (!args)
        return exit_bad_input;
    if (args->help) {
        std::fputs(help_text(spec).c_str(), stdout);
        return exit_ok;
    }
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
         disable_option()}};
    std::optional<Args> args = parse_args(spec, argv);
    if (!args)
        return exit_bad_input;
    if (args->help) {
        std::fputs(help_text(spec).c_str(), stdout);
        return exit_ok;
    }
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
    if (args->has("--size") &&
        !parse_size(args->value("--size", ""), &script.width, &script.height)) {
        std::fprintf(stderr, "lanterne capture: --size: expected WxH such as 640x480, got \"%s\"\n",
                     args->value("--size", "").c_str());
        return exit_bad_input;
    }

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
    fs::path out_dir = args->value("--out", "out");
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) {
        std::fprintf(stderr, "lanterne capture: cannot create %s: %s\n", out_dir.c_str(),
                     ec.message().c_str());
        return exit_failure;
    }

    gl::Query timer = gl::make_query();
    nlohmann::json report = {{"scene", scene.file},
                             {"renderer", gl::renderer_string()},
                             {"gl_version", gl::version_string()},
                             {"size", {script.width, script.height}},
                             {"quality", quality_name(settings.quality)},
                             {"attenuation_size", attenuation_texture_size(settings)},
                             {"frames", nlohmann::json::array()}};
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
        report["frames"].push_back({{"file", file.string()},
                                    {"name", frame.name},
                                    {"time", frame.time},
                                    {"gpu_ms", timed.gpu_ms},
                                    {"cpu_ms", timed.cpu_ms},
                                    {"passes", timed.stats.passes},
                                    {"draws", timed.stats.draws},
                                    {"triangles", timed.stats.triangles}});
    }
    nlohmann::json programs = nlohmann::json::array();
    for (const ProgramReport& p : renderer->programs())
        programs.push_back({{"name", p.name},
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
                std::fprintf(stderr, "lanterne capture: cannot write %s\n", path.c_str());
                return exit_failure;
            }
        }
        fs::rename(tmp, path, ec);
        if (ec) {
            std::fprintf(stderr, "lanterne capture: cannot write %s: %s\n", path.c_str(),
                         ec.message().c_str());
            return exit_failure;
        }
    }
    return exit_ok;
}

} // namespace lanterne::app

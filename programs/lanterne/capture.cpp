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

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string default_scene() {
    if (fs::exists("configs/tutorial.json"))
        return "configs/tutorial.json";
    return std::string(LANTERNE_SOURCE_DIR) + "/configs/tutorial.json";
}

// One rendered frame, timed on the GPU (timer query) and on the CPU (until glFinish).
struct TimedFrame {
    FrameStats stats;
    double gpu_ms = -1.0;
    double cpu_ms = 0.0;
};

TimedFrame render_timed(Renderer& renderer, const gl::RenderTarget& target, const FrameView& view,
                        const RenderToggles& toggles, const gl::Query& timer) {
    TimedFrame out;
    target.bind();
    glFinish();
    auto start = Clock::now();
    glBeginQuery(GL_TIME_ELAPSED, timer.id());
    out.stats = renderer.render(view, toggles);
    glEndQuery(GL_TIME_ELAPSED);
    glFinish();
    out.cpu_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    GLuint64 ns = 0;
    glGetQueryObjectui64v(timer.id(), GL_QUERY_RESULT, &ns);
    out.gpu_ms = double(ns) / 1e6;
    return out;
}

FrameView view_at(const Camera& camera, double time, int width, int height) {
    FrameView view;
    view.camera = camera_at(camera, time);
    view.width = width;
    view.height = height;
    view.time = time;
    return view;
}

double median(std::vector<double> v) {
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double> v, double p) {
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    std::size_t i = std::min(v.size() - 1, std::size_t(p * double(v.size() - 1) + 0.5));
    return v[i];
}

// Builds the engine for `scene` on the current context, reporting bad custom programs.
std::unique_ptr<Renderer> build_renderer(const Scene& scene) {
    Diagnostics diag;
    std::unique_ptr<Renderer> renderer = Renderer::create(scene, diag);
    if (!renderer) {
        std::fputs(diag.to_string().c_str(), stderr);
        std::fprintf(stderr, "lanterne: %zu error%s in the programs of %s\n", diag.size(),
                     diag.size() == 1 ? "" : "s", scene.file.c_str());
    }
    return renderer;
}

const OptionSpec disable_option{"--disable", true, false,
                                "leave parts out: specular,parallax,attenuation,emissive,normal"};

} // namespace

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
         disable_option}};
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
    std::unique_ptr<Renderer> renderer = build_renderer(scene);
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

int run_bench(const std::vector<std::string>& argv) {
    const CommandSpec spec{
        "bench",
        "[SCENE] [--size WxH] [--frames N]",
        "Renders N frames spread over the scene's first 10 seconds off-screen and prints\n"
        "milliseconds per frame: median and 10th/90th percentiles of wall time (until\n"
        "glFinish) and GPU time (timer query). A benchmark, not a test: run it on a quiet\n"
        "machine and compare figures from the same run.",
        0,
        1,
        {{"--size", true, false, "WxH (default 1280x720)"},
         {"--frames", true, false, "frames to time (default 60)"},
         {"--warmup", true, false, "untimed frames first (default 5)"},
         disable_option}};
    std::optional<Args> args = parse_args(spec, argv);
    if (!args)
        return exit_bad_input;
    if (args->help) {
        std::fputs(help_text(spec).c_str(), stdout);
        return exit_ok;
    }
    int width = 1280, height = 720;
    if (args->has("--size") && !parse_size(args->value("--size", ""), &width, &height)) {
        std::fprintf(stderr, "lanterne bench: --size: expected WxH such as 1280x720\n");
        return exit_bad_input;
    }
    double frames_d = 60, warmup_d = 5;
    if (!parse_double(args->value("--frames", "60"), &frames_d) || frames_d < 1 ||
        !parse_double(args->value("--warmup", "5"), &warmup_d) || warmup_d < 0) {
        std::fprintf(stderr, "lanterne bench: --frames and --warmup take whole numbers\n");
        return exit_bad_input;
    }
    RenderToggles toggles;
    std::string error;
    if (args->has("--disable") && !parse_disabled(args->value("--disable", ""), &toggles, &error)) {
        std::fprintf(stderr, "lanterne bench: --disable: %s\n", error.c_str());
        return exit_bad_input;
    }
    std::string path = args->positional.empty() ? default_scene() : args->positional[0];
    Scene scene;
    if (!load_scene_or_report(path, scene))
        return exit_bad_input;
    Window window;
    if (int status = open_offscreen_context(window); status != exit_ok)
        return status;
    std::unique_ptr<Renderer> renderer = build_renderer(scene);
    if (!renderer)
        return exit_bad_input;
    gl::RenderTarget target;
    if (!target.create(width, height, GL_RGBA8, &error)) {
        std::fprintf(stderr, "lanterne bench: %s\n", error.c_str());
        return exit_missing_gl;
    }
    gl::Query timer = gl::make_query();
    int frames = int(frames_d), warmup = int(warmup_d);
    std::vector<double> wall, gpu;
    FrameStats stats;
    for (int i = -warmup; i < frames; ++i) {
        double time = 10.0 * std::max(i, 0) / frames;
        TimedFrame t = render_timed(*renderer, target, view_at(scene.camera, time, width, height),
                                    toggles, timer);
        if (i >= 0) {
            wall.push_back(t.cpu_ms);
            gpu.push_back(t.gpu_ms);
            stats = t.stats;
        }
    }
    std::printf("scene     %s\nrenderer  %s (%s)\nsize      %dx%d, %d frames\n", scene.file.c_str(),
                gl::renderer_string().c_str(), gl::version_string().c_str(), width, height, frames);
    std::printf("work      %d passes, %d draws, %llu triangles per frame\n", stats.passes,
                stats.draws, static_cast<unsigned long long>(stats.triangles));
    std::printf("%-10s %10s %10s %10s\n", "ms/frame", "median", "p10", "p90");
    std::printf("%-10s %10.2f %10.2f %10.2f\n", "wall", median(wall), percentile(wall, 0.1),
                percentile(wall, 0.9));
    std::printf("%-10s %10.2f %10.2f %10.2f\n", "gpu", median(gpu), percentile(gpu, 0.1),
                percentile(gpu, 0.9));
    return exit_ok;
}

} // namespace lanterne::app

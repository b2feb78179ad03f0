// Off-screen rendering shared by capture and bench: timing, views, statistics.
#include "app.h"

#include "backend/backend.h"
#include "gl/gl.h"
#include "scene/state.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

namespace lanterne::app {

namespace fs = std::filesystem;

std::string resource_path(const std::string& relative, bool working_directory_first) {
    std::vector<fs::path> candidates;
    if (working_directory_first)
        candidates.push_back(relative);
    // Not argv[0]: it need not be a path (a binary found through PATH).
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        fs::path prefix = exe.parent_path().parent_path();
        candidates.push_back(prefix / relative);
        candidates.push_back(prefix / "share" / "lanterne" / relative);
    }
    for (const fs::path& candidate : candidates)
        if (fs::exists(candidate, ec))
            return candidate.lexically_normal().string();
    return candidates.empty() ? relative : candidates.front().lexically_normal().string();
}

std::string default_scene() {
    return resource_path("configs/tutorial.json", true);
}

const OptionSpec& disable_option() {
    static const OptionSpec option{
        "--disable", true, false,
        "leave parts out: specular,parallax,attenuation,emissive,normal,shadows"};
    return option;
}

TimedFrame render_timed(Renderer& renderer, const gl::RenderTarget& target, const FrameView& view,
                        const RenderToggles& toggles, const gl::Query& timer) {
    using Clock = std::chrono::steady_clock;
    TimedFrame out;
    target.bind();
    // The GPU's interval lies within the CPU's (glFinish on both sides). Mesa's
    // llvmpipe in an EGL surfaceless context answers the first timer query of a
    // fresh context with the clock's absolute reading (the machine's uptime): a
    // reading longer than the CPU's interval is not one, and the frame (drawn the
    // same every time) is timed once more.
    for (int attempt = 0; attempt < 2; ++attempt) {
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
        if (out.gpu_ms <= out.cpu_ms + 1.0)
            break;
    }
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

ReferenceOptions reference_options(const RenderToggles& toggles) {
    ReferenceOptions options;
    options.specular = toggles.specular;
    options.parallax = toggles.parallax;
    options.attenuation = toggles.attenuation;
    options.emissive = toggles.emissive;
    options.normal_maps = toggles.normal_maps;
    options.shadows = toggles.shadows;
    return options;
}

std::unique_ptr<Renderer> build_renderer(const Scene& scene, const RenderSettings& settings) {
    Diagnostics diag;
    std::unique_ptr<Renderer> renderer = Renderer::create(scene, settings, diag);
    std::fputs(diag.warnings_to_string().c_str(), stderr);
    if (!renderer) {
        std::fputs(diag.to_string().c_str(), stderr);
        std::fprintf(stderr, "lanterne: %zu error%s in the programs of %s\n", diag.size(),
                     diag.size() == 1 ? "" : "s", scene.file.c_str());
    }
    return renderer;
}

} // namespace lanterne::app

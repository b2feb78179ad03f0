#include "frame_timing.h"

#include "reference/reference.h"
#include "scene/state.h"

#include <chrono>

namespace lanterne::app {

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

std::vector<glm::dvec2> reference_sample_positions(const Renderer& renderer) {
    const gl::MultisampleTarget& target = renderer.back_end().multisample_target();
    const int samples = target ? target.samples() : renderer.settings().antialias;
    return sample_positions_for(samples, target ? target.sample_positions() : std::vector<float>{});
}

FrameView view_at(const Camera& camera, double time, int width, int height) {
    FrameView view;
    view.camera = camera_at(camera, time);
    view.width = width;
    view.height = height;
    view.time = time;
    return view;
}

} // namespace lanterne::app

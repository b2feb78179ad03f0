// Frames rendered off-screen and timed, as capture and bench measure them.
#pragma once

#include "backend/backend.h"
#include "frontend/frontend.h"
#include "gl/gl.h"
#include "renderer/renderer.h"
#include "scene/scene.h"

#include <vector>

namespace lanterne::app {

// One rendered frame, timed on the GPU (timer query) and on the CPU (until glFinish).
struct TimedFrame {
    FrameStats stats;
    double gpu_ms = -1.0;
    double cpu_ms = 0.0;
};
TimedFrame render_timed(Renderer& renderer, const gl::RenderTarget& target, const FrameView& view,
                        const RenderToggles& toggles, const gl::Query& timer);
// The sample positions the reference supersamples at to compare with `renderer`'s
// frames: its multisampled target's (GL_SAMPLE_POSITION), else the standard table's;
// none with one sample.
std::vector<glm::dvec2> reference_sample_positions(const Renderer& renderer);
FrameView view_at(const Camera& camera, double time, int width, int height);

} // namespace lanterne::app

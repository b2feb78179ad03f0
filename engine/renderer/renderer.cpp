#include "renderer/renderer.h"

#include "gl/gl.h"

#include <string>

namespace lanterne {

Renderer::Renderer(const Scene& scene, const RenderSettings& settings)
    : front_end_(scene, settings) {}
Renderer::~Renderer() = default;

std::unique_ptr<Renderer> Renderer::create(const Scene& scene, Diagnostics& diag) {
    return create(scene, settings_of(scene), diag);
}

std::unique_ptr<Renderer> Renderer::create(const Scene& scene, const RenderSettings& settings,
                                           Diagnostics& diag) {
    std::unique_ptr<Renderer> renderer(new Renderer(scene, supported_settings(settings)));
    if (renderer->settings().antialias < settings.antialias)
        diag.warning(scene.file, "/antialias",
                     "antialias " + std::to_string(settings.antialias) +
                         " is more samples than this GL multisamples (GL_MAX_SAMPLES " +
                         std::to_string(gl::max_samples()) + "): using " +
                         std::to_string(renderer->settings().antialias));
    renderer->back_end_ =
        BackEnd::create(scene, renderer->settings(), renderer->front_end_.programs(),
                        renderer->front_end_.materials(), diag);
    if (!renderer->back_end_)
        return nullptr;
    return renderer;
}

FrameStats Renderer::render(const FrameView& view, const RenderToggles& toggles) {
    const Target target = Target::bound();
    FrameView planned = view;
    planned.target = target.format;
    return back_end_->execute(front_end_.plan(planned, toggles), target);
}

std::vector<ProgramReport> Renderer::programs() const {
    return back_end_->programs();
}

} // namespace lanterne

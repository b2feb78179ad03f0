// The back end: uploads a scene's meshes, textures and programs once, then draws the
// frames the front end plans. It binds and draws; what to draw and how is the plan's.
#pragma once

#include "base/diagnostics.h"
#include "frontend/frontend.h"
#include "scene/scene.h"

#include <memory>
#include <string>
#include <vector>

namespace lanterne {

class Renderer {
  public:
    // Uploads the scene's meshes and textures and builds every program variant
    // its materials need. A custom program that does not compile is reported to
    // `diag` with its file, line and column; then the result is null.
    // `scene` must outlive the renderer.
    static std::unique_ptr<Renderer> create(const Scene& scene, Diagnostics& diag);
    static std::unique_ptr<Renderer> create(const Scene& scene, const RenderSettings& settings,
                                            Diagnostics& diag);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Draws the frame into the bound framebuffer (viewport set by the caller). The
    // precise tier accumulates in its own 32-bit float target and resolves into the
    // bound framebuffer once at the end.
    FrameStats render(const FrameView& view, const RenderToggles& toggles = {});
    // Every program built, with the driver's native instruction count.
    std::vector<ProgramReport> programs() const;
    const Scene& scene() const;
    const RenderSettings& settings() const;

  private:
    Renderer();
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// What the current context lacks for the pipeline, one line each, all of them:
// the required extensions, then every device limit the passes rely on (program
// parameter slots, texture units and coordinate sets from bindings.h) that it
// does not meet. Empty when the pipeline can run.
std::vector<std::string> missing_gl_capabilities();

// Text in the top-left corner of the bound framebuffer (the player's status and
// errors), drawn over whatever is there. `width`/`height`: the viewport in pixels.
void draw_text_overlay(const std::vector<std::string>& lines, int width, int height,
                       glm::vec3 color = glm::vec3(1.0f));
// The same at (`x`, `y`) pixels from the top-left corner (a light's name beside its
// marker); returns the height the lines took, in pixels.
float draw_text_at(const std::vector<std::string>& lines, float x, float y, int width, int height,
                   glm::vec3 color = glm::vec3(1.0f));

} // namespace lanterne

// The renderer: a front end and a back end made together when a scene is loaded
// (and again on reload). The front end plans each frame; the back end executes the
// plan and decides nothing (back_end.h).
#pragma once

#include "base/diagnostics.h"
#include "frontend/front_end.h"
#include "frontend/frontend.h"
#include "scene/scene.h"

#include <memory>
#include <string>
#include <vector>

namespace lanterne {

class BackEnd;

class Renderer {
  public:
    // Uploads the scene's meshes and textures and compiles every program variant
    // its frames can need. A custom program that does not compile is reported to
    // `diag` with its file, line and column; then the result is null.
    // `scene` must outlive the renderer.
    static std::unique_ptr<Renderer> create(const Scene& scene, Diagnostics& diag);
    static std::unique_ptr<Renderer> create(const Scene& scene, const RenderSettings& settings,
                                            Diagnostics& diag);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Plans the frame for the bound framebuffer (viewport set by the caller) and
    // executes the plan there. The precise tier accumulates in its own 32-bit float
    // target and resolves into the bound framebuffer once at the end.
    FrameStats render(const FrameView& view, const RenderToggles& toggles = {});
    // Every program variant listed (those for every part on), with the driver's
    // native instruction count.
    std::vector<ProgramReport> programs() const;
    const Scene& scene() const { return front_end_.scene(); }
    const RenderSettings& settings() const { return front_end_.settings(); }
    const FrontEnd& front_end() const { return front_end_; }
    BackEnd& back_end() { return *back_end_; }

  private:
    Renderer(const Scene& scene, const RenderSettings& settings);
    FrontEnd front_end_;
    std::unique_ptr<BackEnd> back_end_;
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
// The text's quads alone, in the state the caller set (fixed function, no depth
// test, no culling): the back end's debug overlay.
void draw_text_quads(const std::vector<std::string>& lines, float x, float y, int width, int height,
                     glm::vec3 color);

} // namespace lanterne

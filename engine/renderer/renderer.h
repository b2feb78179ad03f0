// The renderer: a front end and a back end made together when a scene is loaded (and
// again on reload), the one place where the two meet. The front end plans each frame;
// the back end executes the plan and decides nothing (backend/back_end.h). Callers
// that want the plan itself, or to execute a plan of their own, use the two parts.
#pragma once

#include "backend/back_end.h"
#include "base/diagnostics.h"
#include "frontend/front_end.h"
#include "frontend/frontend.h"
#include "scene/scene.h"

#include <memory>
#include <vector>

namespace lanterne {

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
    const BackEnd& back_end() const { return *back_end_; }

  private:
    Renderer(const Scene& scene, const RenderSettings& settings);
    FrontEnd front_end_;
    std::unique_ptr<BackEnd> back_end_;
};

} // namespace lanterne

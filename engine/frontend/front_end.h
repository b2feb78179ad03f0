// The front end as one object, built when the scene is loaded: its cull data,
// texel densities, material parameters and the list of every program variant the
// scene can need. plan() makes the whole frame's plan, every decision in it as a
// plain value, for the back end to bind and draw.
#pragma once

#include "frontend/frontend.h"
#include "frontend/plan.h"
#include "frontend/program_set.h"
#include "frontend/texture_filtering.h"
#include "scene/scene.h"

namespace lanterne {

class FrontEnd {
  public:
    // `scene` must outlive the front end. `settings` as the back end can honor them
    // (usable_settings in backend.h).
    FrontEnd(const Scene& scene, const RenderSettings& settings);

    FramePlan plan(const FrameView& view, const RenderToggles& toggles = {}) const;

    const Scene& scene() const { return *scene_; }
    const RenderSettings& settings() const { return settings_; }
    const ProgramSet& programs() const { return programs_; }
    const CullData& cull() const { return cull_; }
    // Per material: what its draws bind, the same every frame.
    const std::vector<MaterialParams>& materials() const { return materials_; }

  private:
    void resolve_output(FramePlan& plan, const FrameView& view, const RenderToggles& toggles) const;
    void resolve_draws(FramePlan& plan, const RenderToggles& toggles) const;
    void resolve_light(FramePlan& plan, LightPass& pass, int& guard_mark) const;
    void plan_debug_overlay(FramePlan& plan, const FrameView& view,
                            const RenderToggles& toggles) const;

    const Scene* scene_;
    RenderSettings settings_;
    CullData cull_;
    TexelDensity density_;
    ProgramSet programs_;
    std::vector<MaterialParams> materials_;
};

} // namespace lanterne

// Every program variant a scene can ever draw with, listed when it is loaded: the
// engine's for each material, light type and combination of toggles, the custom
// programs, and those of counting, resolving and the debug views. The back end
// compiles the list at load; a plan names its variants by their index in it.
// Context-free: the list is the programs' text, not GL objects.
#pragma once

#include "frontend/frontend.h"
#include "frontend/plan.h"
#include "scene/scene.h"

#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace lanterne {

struct ProgramVariant {
    enum class Stage { Vertex, Fragment };
    Stage stage = Stage::Vertex;
    std::string name;     // as ProgramReport::name
    std::string features; // as ProgramReport::features
    std::string source;
    // Where a custom program's errors point; empty for the engine's own.
    std::string file;
    // Listed by Renderer::programs(): the variants with every part on, the set the
    // capture report and bench have always listed.
    bool reported = false;
};

class ProgramSet {
  public:
    ProgramSet() = default;
    ProgramSet(const Scene& scene, const RenderSettings& settings);
    const std::vector<ProgramVariant>& variants() const { return variants_; }

    // The id of each kind of variant, no_program when the list lacks it.
    // `vertex_colors`: the variant that hands a mesh's colours on (no_program when
    // no mesh of the scene has any).
    // `tangent_space`: as LightFeatures::tangent_space() of the fragment variant.
    ProgramId light_vertex(LightType type, bool vertex_colors = false,
                           bool tangent_space = true) const;
    ProgramId light_fragment(const LightFeatures& features) const;
    ProgramId ambient_vertex(bool vertex_colors = false) const {
        return vertex_colors ? colored_ambient_vertex_ : ambient_vertex_;
    }
    ProgramId ambient_fragment(const AmbientFeatures& features) const;
    ProgramId shadow_vertex(LightType type) const;
    ProgramId useful_fragment(LightType type) const;
    ProgramId custom_vertex(int material) const;
    ProgramId custom_fragment(int material) const;
    ProgramId surface_vertex(SurfaceView view) const;
    ProgramId marker_vertex() const { return marker_vertex_; }
    ProgramId marker_fragment() const { return marker_fragment_; }
    ProgramId resolve_vertex() const { return resolve_vertex_; }
    ProgramId resolve_fragment(bool keep_non_finite) const {
        return keep_non_finite ? resolve_keeping_non_finite_ : resolve_fragment_;
    }

  private:
    ProgramId add(ProgramVariant::Stage stage, std::string name, std::string features,
                  std::string source, bool reported, std::string file = {});
    void add_lit_variants(const Scene& scene, const RenderSettings& settings);
    void add_custom_programs(const Scene& scene);
    void add_unreported_variants(const Scene& scene, const RenderSettings& settings);
    void add_toggled_variants(const Material& m, const std::set<LightType>& types,
                              const RenderToggles& toggles, const RenderSettings& settings,
                              bool colors);
    void add_light_vertex(LightType type, bool colors, bool tangent_space,
                          const RenderSettings& settings, bool reported);

    std::vector<ProgramVariant> variants_;
    // By light type, vertex colours and tangent space.
    std::map<std::tuple<LightType, bool, bool>, ProgramId> light_vertices_;
    std::map<LightType, ProgramId> shadow_vertices_, useful_fragments_;
    std::map<LightFeatures, ProgramId> light_fragments_;
    std::map<AmbientFeatures, ProgramId> ambient_fragments_;
    std::map<int, ProgramId> custom_vertices_, custom_fragments_;
    std::map<SurfaceView, ProgramId> surface_vertices_;
    ProgramId ambient_vertex_ = no_program, colored_ambient_vertex_ = no_program,
              marker_vertex_ = no_program, marker_fragment_ = no_program,
              resolve_vertex_ = no_program, resolve_fragment_ = no_program,
              resolve_keeping_non_finite_ = no_program;
};

// Every combination of the toggles that choose a program variant (specular,
// parallax, attenuation, emissive, normal maps), the rest at their defaults.
std::vector<RenderToggles> variant_toggles();

} // namespace lanterne

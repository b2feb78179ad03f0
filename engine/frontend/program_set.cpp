#include "frontend/program_set.h"

#include "scene/color.h"
#include "shaders/programs.h"

#include <set>

namespace lanterne {

namespace {

using Stage = ProgramVariant::Stage;

template <typename Ids, typename Key> ProgramId find(const Ids& ids, const Key& key) {
    const auto found = ids.find(key);
    return found == ids.end() ? no_program : found->second;
}

// The light types the scene's passes use; the point light's programs always, as the
// renderer has always built and listed them.
std::set<LightType> light_types(const Scene& scene) {
    std::set<LightType> types = {LightType::Point};
    for (const Light& light : scene.lights)
        types.insert(light.type);
    return types;
}

// The engine's light fragment variant of `m` for a light of `type`, as plan_frame
// picks it.
LightFeatures light_variant(const Material& m, LightType type, const RenderToggles& toggles,
                            const RenderSettings& settings) {
    LightFeatures f = light_features(m, toggles, settings);
    f.light = type;
    f.attenuation = f.attenuation && type != LightType::Directional;
    return f;
}

// The materials drawn on meshes with vertex colours: they also get the "vertex-colors"
// variants. A scene without such meshes has none, and the same programs as before.
std::set<int> colored_materials(const Scene& scene) {
    std::set<int> out;
    for (const Object& object : scene.objects) {
        if (object.mesh < 0 || std::size_t(object.mesh) >= scene.meshes.size() ||
            !scene.meshes[std::size_t(object.mesh)].has_colors())
            continue;
        out.insert(object.submesh_materials.begin(), object.submesh_materials.end());
    }
    return out;
}

template <typename Features> Features colored(Features f) {
    f.vertex_colors = true;
    return f;
}

} // namespace

std::vector<RenderToggles> variant_toggles() {
    std::vector<RenderToggles> all;
    for (int bits = 0; bits < 32; ++bits) {
        RenderToggles t;
        t.specular = !(bits & 1);
        t.parallax = !(bits & 2);
        t.attenuation = !(bits & 4);
        t.emissive = !(bits & 8);
        t.normal_maps = !(bits & 16);
        all.push_back(t);
    }
    return all; // the first: every part on
}

ProgramId ProgramSet::add(Stage stage, std::string name, std::string features, std::string source,
                          bool reported, std::string file) {
    variants_.push_back({stage, std::move(name), std::move(features), std::move(source),
                         std::move(file), reported});
    return ProgramId(variants_.size() - 1);
}

ProgramSet::ProgramSet(const Scene& scene, const RenderSettings& settings) {
    add_lit_variants(scene, settings);
    add_custom_programs(scene);
    add_unreported_variants(scene, settings);
}

// The variants with every part on, in the order programs() has always listed them.
void ProgramSet::add_lit_variants(const Scene& scene, const RenderSettings& settings) {
    const std::set<LightType> types = light_types(scene);
    for (LightType type : types)
        add_light_vertex(type, false, true, settings, true);
    std::set<bool> shadowed; // directional or not
    for (const Light& light : scene.lights)
        if (light.shadows)
            shadowed.insert(light.type == LightType::Directional);
    for (bool directional : shadowed) {
        const ProgramId id =
            add(Stage::Vertex,
                directional ? "directional shadow volume vertex" : "shadow volume vertex", "",
                shadow_volume_vertex_program(directional), true);
        for (LightType type : {LightType::Point, LightType::Spot, LightType::Directional})
            if ((type == LightType::Directional) == directional)
                shadow_vertices_[type] = id;
    }
    const RenderToggles all;
    std::set<LightFeatures> lit;
    std::set<AmbientFeatures> ambient;
    for (const Material& m : scene.materials) {
        for (LightType type : types)
            if (!m.has_program)
                lit.insert(light_variant(m, type, all, settings));
        ambient.insert(ambient_features(m, all, settings));
    }
    const std::set<int> colored_ones = colored_materials(scene);
    for (int i : colored_ones) {
        const Material& m = scene.materials[std::size_t(i)];
        for (LightType type : types)
            if (!m.has_program)
                lit.insert(colored(light_variant(m, type, all, settings)));
        ambient.insert(colored(ambient_features(m, all, settings)));
    }
    for (const LightFeatures& f : lit) {
        add_light_vertex(f.light, f.vertex_colors, f.tangent_space(), settings, true);
        light_fragments_[f] =
            add(Stage::Fragment, "light fragment", f.describe(), light_fragment_program(f), true);
    }
    ambient_vertex_ = add(Stage::Vertex, "ambient vertex", "", ambient_vertex_program(), true);
    if (!colored_ones.empty())
        colored_ambient_vertex_ = add(Stage::Vertex, "ambient vertex", "vertex-colors",
                                      ambient_vertex_program(true), true);
    for (const AmbientFeatures& f : ambient)
        ambient_fragments_[f] = add(Stage::Fragment, "ambient fragment", f.describe(),
                                    ambient_fragment_program(f), true);
}

void ProgramSet::add_custom_programs(const Scene& scene) {
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        if (!m.has_program)
            continue;
        custom_vertices_[int(i)] = add(Stage::Vertex, "custom " + m.program.vertex_path, "",
                                       m.program.vertex_source, true, m.program.vertex_path);
        custom_fragments_[int(i)] = add(Stage::Fragment, "custom " + m.program.fragment_path, "",
                                        m.program.fragment_source, true, m.program.fragment_path);
    }
}

// What a toggle, fragment counting, a resolve or a debug view may ask for.
void ProgramSet::add_unreported_variants(const Scene& scene, const RenderSettings& settings) {
    const std::set<LightType> types = light_types(scene);
    const std::set<int> colored_ones = colored_materials(scene);
    for (const RenderToggles& toggles : variant_toggles())
        for (std::size_t i = 0; i < scene.materials.size(); ++i)
            for (bool colors : {false, true}) {
                if (colors && !colored_ones.count(int(i)))
                    continue;
                add_toggled_variants(scene.materials[i], types, toggles, settings, colors);
            }
    for (LightType type : types)
        useful_fragments_[type] =
            add(Stage::Fragment, "useful-fragment count", light_type_names()[std::size_t(type)],
                useful_fragment_program(type), false);
    const ColorPipeline& color = scene.color;
    if (needs_resolve_program(color)) { // else a float sum is resolved by a blit
        resolve_vertex_ = add(Stage::Vertex, "resolve vertex", "", resolve_vertex_program(), false);
        resolve_fragment_ = add(Stage::Fragment, "resolve fragment", describe(color),
                                resolve_fragment_program(color.tone, color.output), false);
        resolve_keeping_non_finite_ =
            add(Stage::Fragment, "resolve fragment", describe(color),
                resolve_fragment_program(color.tone, color.output, true), false);
    }
    for (SurfaceView view : {SurfaceView::Normals, SurfaceView::Tangents, SurfaceView::Bitangents})
        surface_vertices_[view] = add(Stage::Vertex, std::string(surface_view_name(view)) + " view",
                                      "", surface_view_vertex_program(view), false);
    marker_vertex_ = add(Stage::Vertex, "marker vertex", "", marker_vertex_program(), false);
    marker_fragment_ =
        add(Stage::Fragment, "marker fragment", "", marker_fragment_program(), false);
}

void ProgramSet::add_toggled_variants(const Material& m, const std::set<LightType>& types,
                                      const RenderToggles& toggles, const RenderSettings& settings,
                                      bool colors) {
    for (LightType type : types) {
        LightFeatures f = light_variant(m, type, toggles, settings);
        f.vertex_colors = colors;
        if (m.has_program || light_fragments_.count(f))
            continue;
        add_light_vertex(type, colors, f.tangent_space(), settings, false);
        light_fragments_[f] =
            add(Stage::Fragment, "light fragment", f.describe(), light_fragment_program(f), false);
    }
    AmbientFeatures a = ambient_features(m, toggles, settings);
    a.vertex_colors = colors;
    if (!ambient_fragments_.count(a))
        ambient_fragments_[a] = add(Stage::Fragment, "ambient fragment", a.describe(),
                                    ambient_fragment_program(a), false);
}

// Once per kind; `reported` as the first that asks for it.
void ProgramSet::add_light_vertex(LightType type, bool colors, bool tangent_space,
                                  const RenderSettings& settings, bool reported) {
    const auto key = std::make_tuple(type, colors, tangent_space);
    if (light_vertices_.count(key))
        return;
    const char* names[] = {"light vertex", "spot light vertex", "directional light vertex"};
    std::string features = quality_name(settings.quality);
    if (!tangent_space)
        features += " world-space";
    if (colors)
        features += " vertex-colors";
    light_vertices_[key] =
        add(Stage::Vertex, names[std::size_t(type)], features,
            light_vertex_program(settings.quality, type, colors, tangent_space), reported);
}

ProgramId ProgramSet::light_vertex(LightType type, bool vertex_colors, bool tangent_space) const {
    return find(light_vertices_, std::make_tuple(type, vertex_colors, tangent_space));
}
ProgramId ProgramSet::light_fragment(const LightFeatures& features) const {
    return find(light_fragments_, features);
}
ProgramId ProgramSet::ambient_fragment(const AmbientFeatures& features) const {
    return find(ambient_fragments_, features);
}
ProgramId ProgramSet::shadow_vertex(LightType type) const {
    return find(shadow_vertices_, type);
}
ProgramId ProgramSet::useful_fragment(LightType type) const {
    return find(useful_fragments_, type);
}
ProgramId ProgramSet::custom_vertex(int material) const {
    return find(custom_vertices_, material);
}
ProgramId ProgramSet::custom_fragment(int material) const {
    return find(custom_fragments_, material);
}
ProgramId ProgramSet::surface_vertex(SurfaceView view) const {
    return find(surface_vertices_, view);
}

} // namespace lanterne

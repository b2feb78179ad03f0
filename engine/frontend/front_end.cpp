#include "frontend/front_end.h"

#include "scene/color.h"
#include "scene/state.h"
#include "shaders/bindings.h"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace lanterne {

namespace {

glm::vec4 constant_of(const Slot& slot, glm::vec3 fallback) {
    return glm::vec4(slot.kind == Slot::Kind::Constant ? slot.constant : fallback, 1.0f);
}

// `m` divided by its largest absolute element (see ObjectParams::direction).
glm::dmat4 unit_scaled(const glm::dmat4& m) {
    double largest = 0.0;
    for (int column = 0; column < 3; ++column)
        for (int row = 0; row < 3; ++row)
            largest = std::max(largest, std::abs(m[column][row]));
    return largest > 0.0 && std::isfinite(largest) ? m / largest : m;
}

float sign_of(float v) {
    return v < 0.0f ? -1.0f : 1.0f;
}

// `exposure`: 2^exposure_ev, applied to the constant emissive color here (the light
// colors and the ambient color are exposed per frame).
MaterialParams material_params(const Material& m, float exposure) {
    MaterialParams p;
    p.material = {m.specular_power, m.parallax_scale, m.parallax_bias, 0.0f};
    p.diffuse = constant_of(m.diffuse, glm::vec3(1.0f));
    p.gloss = constant_of(m.gloss, glm::vec3(0.0f));
    p.emissive = constant_of(m.emissive, glm::vec3(0.0f)) * glm::vec4(glm::vec3(exposure), 1.0f);
    // In double: the float length of (3e38, 3e38, 3e38) overflows, and of
    // (1e-30, 0, 0) underflows, and either normalized in float is zero or infinite.
    const glm::dvec3 given(m.normal.constant);
    const glm::vec3 normal = m.normal.kind == Slot::Kind::Constant && glm::length(given) > 0.0
                                 ? glm::vec3(glm::normalize(given))
                                 : glm::vec3(0.0f, 0.0f, 1.0f);
    p.normal = glm::vec4(normal, 0.0f);
    p.height = constant_of(m.height, glm::vec3(0.0f));
    // The swatches of TextureBinding::EveryUnit (plan.h); the height one where the
    // default parallax offset is zero.
    const float neutral_height = m.parallax_scale != 0.0f
                                     ? std::clamp(-m.parallax_bias / m.parallax_scale, 0.0f, 1.0f)
                                     : 0.0f;
    auto unit = [&](int index, const Slot& slot, glm::vec3 swatch) {
        if (slot.kind == Slot::Kind::Constant)
            swatch = slot.constant;
        p.units.push_back({index, slot.is_texture() ? slot.texture : -1, swatch});
    };
    unit(binding::unit_normal, m.normal, {0.5f, 0.5f, 1.0f});
    unit(binding::unit_diffuse, m.diffuse, glm::vec3(1.0f));
    unit(binding::unit_height, m.height, glm::vec3(neutral_height));
    unit(binding::unit_gloss, m.gloss, glm::vec3(0.0f));
    unit(binding::unit_emissive, m.emissive, glm::vec3(0.0f));
    return p;
}

ObjectParams object_params(const Object& object, const glm::dmat4& model, const FramePlan& plan) {
    ObjectParams p;
    p.eye_relative_model = model;
    p.eye_relative_model[3] = glm::dvec4(glm::dvec3(model[3]) - plan.eye, 1.0);
    p.direction = unit_scaled(model);
    p.normal = unit_scaled(glm::dmat4(glm::inverseTranspose(glm::dmat3(model))));
    p.uv_scale = {object.uv_scale.x, object.uv_scale.y, sign_of(object.uv_scale.x),
                  sign_of(object.uv_scale.y)};
    p.modelview = plan.view * model;
    return p;
}

// View coordinates (x, y, z) to (s, t, r, q), composed in double from camera-relative.
glm::dmat4 spot_projection(const LightState& light, const glm::dvec3& eye) {
    glm::dmat4 to_image(0.0);
    to_image[0][0] = 0.5 / light.tan_half_x;
    to_image[1][1] = 0.5 / light.tan_half_y;
    to_image[2] = glm::dvec4(-0.5, -0.5, -1.0 / light.radius, -1.0);
    return to_image * spot_view(light) * glm::translate(glm::dmat4(1.0), eye);
}

} // namespace

FrontEnd::FrontEnd(const Scene& scene, const RenderSettings& settings)
    : scene_(&scene), settings_(settings), cull_(build_cull_data(scene)),
      density_(texel_density(scene, cull_)), programs_(scene, settings) {
    const float exposure = float(exposure_scale(scene.color.exposure_ev));
    for (const Material& m : scene.materials)
        materials_.push_back(material_params(m, exposure));
}

FramePlan FrontEnd::plan(const FrameView& view, const RenderToggles& toggles) const {
    FramePlan plan = plan_frame(*scene_, cull_, settings_, view, toggles);
    if (samples_mipmaps(settings_) && settings_.mipmaps_where_minified)
        mark_magnified_draws(plan, cull_, density_);
    resolve_output(plan, view, toggles);
    resolve_draws(plan, toggles);
    int guard_mark = 0;
    for (LightPass& pass : plan.lights)
        resolve_light(plan, pass, guard_mark);
    plan_debug_overlay(plan, view, toggles);
    return plan;
}

void FrontEnd::resolve_output(FramePlan& plan, const FrameView& view,
                              const RenderToggles& toggles) const {
    plan.surface = toggles.surface_view;
    plan.samples = std::max(settings_.antialias, 1);
    plan.exposure = float(exposure_scale(scene_->color.exposure_ev));
    plan.exposed_ambient = scene_->ambient * plan.exposure;
    plan.exposed_background = toggles.surface_view == SurfaceView::Lit
                                  ? scene_->background * plan.exposure
                                  : glm::vec3(0.0f);
    // Reversed depth needs a float depth buffer, which only the back end's own
    // targets have (a window's framebuffer cannot get one): the float one, or a copy
    // of the target blitted into it at the end.
    const Resolve copied = plan.depth.range == DepthRange::Reversed ? Resolve::Blit : Resolve::None;
    if (plan.surface != SurfaceView::Lit) {
        plan.resolve = copied;
        return; // colors that are data: straight into the target, no tone curve
    }
    const ColorPipeline& color = scene_->color;
    const bool srgb_output = color.output == ColorEncoding::Srgb;
    const bool srgb_destination = srgb_output && view.target.srgb;
    // A tone curve needs the whole linear sum, which 8 bits clamp at 1: such a scene
    // accumulates in the float target in every tier. So does sRGB output into a
    // destination that cannot encode (the resolve program encodes).
    const bool float_sum = settings_.quality == Quality::Precise ||
                           color.tone != ToneCurve::Clamp || (srgb_output && !srgb_destination);
    if (!float_sum) {
        plan.accumulation = srgb_destination ? Accumulation::DirectSrgb : Accumulation::Direct;
        plan.resolve = copied;
        return;
    }
    plan.accumulation = Accumulation::Float;
    // The one conversion to the output's 8 bits, the default pipeline's, is a blit.
    plan.resolve = needs_resolve_program(color) ? Resolve::Program : Resolve::Blit;
    if (plan.resolve == Resolve::Program) {
        plan.resolve_vertex = programs_.resolve_vertex();
        plan.resolve_fragment = programs_.resolve_fragment(view.target.floats);
    }
}

void FrontEnd::resolve_draws(FramePlan& plan, const RenderToggles& toggles) const {
    for (std::size_t o = 0; o < scene_->objects.size(); ++o)
        plan.objects.push_back(object_params(scene_->objects[o], plan.models[o], plan));
    plan.materials = materials_;
    const bool lit = toggles.surface_view == SurfaceView::Lit;
    for (AmbientDraw& d : plan.ambient) {
        d.vertex_program = lit ? programs_.ambient_vertex(d.features.vertex_colors)
                               : programs_.surface_vertex(toggles.surface_view);
        d.fragment_program =
            lit ? programs_.ambient_fragment(d.features) : programs_.marker_fragment();
    }
}

void FrontEnd::resolve_light(FramePlan& plan, LightPass& pass, int& guard_mark) const {
    const LightState& light = pass.state;
    pass.exposed_color = glm::vec3(light.color * light.intensity * double(plan.exposure));
    const glm::dvec3 p =
        light.type == LightType::Directional ? -light.direction : light.position - plan.eye;
    pass.vertex_light = glm::vec4(glm::vec3(p), float(0.5 / light.radius));
    if (light.type == LightType::Spot)
        pass.spot_projection = spot_projection(light, plan.eye);
    pass.light_volume_modelview =
        glm::scale(glm::translate(plan.view, light.position), glm::dvec3(pass.light_volume_radius));
    pass.vertex_program = programs_.light_vertex(light.type);
    pass.useful_fragment_program = programs_.useful_fragment(light.type);
    if (pass.shadows)
        pass.shadow_vertex_program = programs_.shadow_vertex(light.type);
    for (Interaction& interaction : pass.interactions) {
        if (const auto* own = std::get_if<CustomLightProgram>(&interaction.program)) {
            interaction.vertex_program = programs_.custom_vertex(own->material);
            interaction.fragment_program = programs_.custom_fragment(own->material);
        } else {
            const LightFeatures& features = std::get<LightFeatures>(interaction.program);
            interaction.vertex_program = programs_.light_vertex(light.type, features.vertex_colors,
                                                                features.tangent_space());
            interaction.fragment_program = programs_.light_fragment(features);
        }
    }
    if (pass.skip != SkipReason::None)
        return;
    if (pass.shadows || pass.light_volume) {
        pass.stencil = !pass.shadows       ? StencilMode::LightVolume
                       : pass.light_volume ? StencilMode::ShadowsInLightVolume
                                           : StencilMode::Shadows;
        pass.count_useful_through_shadows = plan.count_fragments && pass.shadows;
        // The marks left are counts, not pass numbers: the next pass that guards by
        // pass number starts from a cleared stencil.
        guard_mark = 0;
        return;
    }
    // Pass k marks what it shades with k, so a clear is needed only every 255 passes.
    guard_mark = guard_mark % 255 + 1;
    pass.guard_mark = guard_mark;
    pass.clear_guard = guard_mark == 1 && &pass != &plan.lights.front();
}

namespace {

glm::vec4 marker_color(const LightState& light) {
    const glm::dvec3 c = glm::clamp(light.color, 0.0, 1.0);
    return {float(c.r), float(c.g), float(c.b), 1.0f};
}

ColoredPoint colored(const glm::dvec3& p, const glm::vec4& c) {
    return {{float(p.x), float(p.y), float(p.z)}, {c.r, c.g, c.b, c.a}};
}

// The scissor rectangle of each light pass drawn, outlined in the light's color.
void plan_scissor_outlines(const FramePlan& plan, DebugOverlay& debug) {
    for (const LightPass& pass : plan.lights) {
        if (pass.skip != SkipReason::None)
            continue;
        const glm::vec4 c = marker_color(pass.state);
        // Through the centers of the rectangle's edge pixels.
        const double x0 = pass.scissor.x + 0.5, y0 = pass.scissor.y + 0.5;
        const double x1 = pass.scissor.x + pass.scissor.width - 0.5;
        const double y1 = pass.scissor.y + pass.scissor.height - 0.5;
        const glm::dvec3 corners[5] = {
            {x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}, {x0, y0, 0}};
        for (int i = 0; i < 4; ++i)
            for (int end = 0; end < 2; ++end)
                debug.scissor_lines.push_back(colored(corners[i + end], c));
    }
}

// Each light: a point, its radius sphere as three great circles, and its name beside
// the point when it is in front of the eye.
void plan_light_markers(const Scene& scene, const FramePlan& plan, DebugOverlay& debug) {
    constexpr int segments = 64;
    const glm::dmat4 to_clip = plan.projection * debug.marker_modelview;
    for (const LightPass& pass : plan.lights) {
        const glm::vec4 c = marker_color(pass.state);
        const glm::dvec3 p = pass.state.position - plan.eye; // far from the origin
        debug.marker_points.push_back(colored(p, c));
        for (int axis = 0; axis < 3; ++axis)
            for (int i = 0; i < segments; ++i)
                for (int end = 0; end < 2; ++end) {
                    const double a = 2.0 * 3.14159265358979323846 * (i + end) / segments;
                    glm::dvec3 offset(0.0);
                    offset[(axis + 1) % 3] = std::cos(a) * pass.state.radius;
                    offset[(axis + 2) % 3] = std::sin(a) * pass.state.radius;
                    debug.marker_lines.push_back(colored(p + offset, c));
                }
        const glm::dvec4 clip = to_clip * glm::dvec4(p, 1.0);
        if (clip.w <= 0.0)
            continue;
        const double x = (clip.x / clip.w * 0.5 + 0.5) * plan.viewport.width;
        const double y = (0.5 - clip.y / clip.w * 0.5) * plan.viewport.height;
        if (!(std::abs(x) < 1e6 && std::abs(y) < 1e6))
            continue;
        debug.labels.push_back({scene.lights[std::size_t(pass.light)].name, float(x) + 8.0f,
                                float(y) - 6.0f, glm::vec3(c)});
    }
}

} // namespace

void FrontEnd::plan_debug_overlay(FramePlan& plan, const FrameView& view,
                                  const RenderToggles& toggles) const {
    DebugOverlay& debug = plan.debug;
    debug.shown = toggles.light_markers || toggles.light_scissors;
    if (!debug.shown)
        return;
    debug.vertex_program = programs_.marker_vertex();
    debug.fragment_program = programs_.marker_fragment();
    debug.pixels_to_clip = glm::ortho(0.0, double(view.width), 0.0, double(view.height));
    debug.marker_modelview = glm::translate(plan.view, plan.eye);
    if (toggles.light_scissors)
        plan_scissor_outlines(plan, debug);
    if (toggles.light_markers)
        plan_light_markers(*scene_, plan, debug);
}

} // namespace lanterne

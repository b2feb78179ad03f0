#include "scene/state.h"

#include "geometry/contact.h"
#include "scene/scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace lanterne {

LightState light_at(const Light& light, double time) {
    LightState state;
    state.position = motion_position(light.motion, light.position, time);
    state.color = light.color;
    if (light.color_path && !light.color_path->keys.empty())
        state.color = glm::max(path_value(*light.color_path, time), glm::dvec3(0.0));
    state.intensity = light.intensity;
    if (light.pulse)
        state.intensity *= pulse_factor(*light.pulse, time);
    state.radius = light.radius;
    state.type = light.type;
    if (light.type == LightType::Directional) {
        normalize_direction(light.direction, state.direction);
    } else if (light.type == LightType::Spot) {
        const glm::dvec3 target = motion_position(light.target_motion, light.target, time);
        // A target animated onto the light has no axis: the spot then points down
        // rather than giving NaN (the parser keeps the rest target off the light).
        state.direction = glm::dvec3(0.0, -1.0, 0.0);
        normalize_direction(target - state.position, state.direction);
        state.tan_half_y = std::tan(glm::radians(light.fov_deg) * 0.5);
        state.tan_half_x = state.tan_half_y * light.aspect;
        state.texture = light.texture;
    }
    return state;
}

glm::dmat4 spot_view(const LightState& spot) {
    const glm::dvec3 up =
        std::abs(spot.direction.y) < 0.995 ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(0.0, 0.0, -1.0);
    return glm::lookAt(spot.position, spot.position + spot.direction, up);
}

glm::dvec4 homogeneous_position(const LightState& light) {
    return light.type == LightType::Directional ? glm::dvec4(-light.direction, 0.0)
                                                : glm::dvec4(light.position, 1.0);
}

glm::dvec4 shadow_position(const Scene& scene, const std::vector<glm::dmat4>& models,
                           const LightState& light) {
    if (light.type == LightType::Directional)
        return homogeneous_position(light); // at infinity: on no caster
    glm::dvec3 position = light.position;
    for (std::size_t o = 0; o < scene.objects.size() && o < models.size(); ++o) {
        const Object& object = scene.objects[o];
        if (!object.cast_shadows || object.mesh < 0 ||
            static_cast<std::size_t>(object.mesh) >= scene.meshes.size())
            continue;
        const Mesh& mesh = scene.meshes[static_cast<std::size_t>(object.mesh)];
        const glm::dmat4& model = models[o];
        // The mesh's box in world space (Arvo): its center moved, its half extent, padded
        // by the contact tolerance (twice, for rounding), through the absolute 3x3.
        const glm::dvec3 lo(mesh.bounds_min), hi(mesh.bounds_max);
        const glm::dvec3 center = glm::dvec3(model * glm::dvec4(0.5 * (lo + hi), 1.0));
        const glm::dvec3 half_extent =
            0.5 * (hi - lo) + 2.0 * kLightContactTolerance * mesh_scale(mesh);
        glm::dvec3 half(0.0);
        for (int column = 0; column < 3; ++column)
            half += glm::abs(glm::dvec3(model[column])) * half_extent[column];
        const glm::dvec3 gap = glm::abs(position - center) - half;
        if (!(gap.x <= 0.0 && gap.y <= 0.0 && gap.z <= 0.0))
            continue;
        glm::dvec3 local = glm::dvec3(glm::inverse(model) * glm::dvec4(position, 1.0));
        if (move_light_off_surface(mesh, local))
            position = glm::dvec3(model * glm::dvec4(local, 1.0));
    }
    return glm::dvec4(position, 1.0);
}

bool spot_project(const LightState& spot, const glm::dvec3& p, glm::dvec2* uv, double* depth) {
    const glm::dvec3 q = glm::dvec3(spot_view(spot) * glm::dvec4(p, 1.0));
    *depth = -q.z; // lookAt looks down -z
    if (!(*depth > 0.0))
        return false;
    *uv = glm::dvec2(0.5 + 0.5 * q.x / (*depth * spot.tan_half_x),
                     0.5 + 0.5 * q.y / (*depth * spot.tan_half_y));
    return true;
}

CameraState camera_at(const Camera& camera, double time) {
    CameraState state;
    state.position = motion_position(camera.motion, camera.position, time);
    state.target = camera.target;
    state.up = camera.up;
    // lookAt normalizes target - position by the square root of its squared length,
    // which underflows below ~1e-154 and overflows above ~1e154: such a view direction
    // is kept but given a unit length, and none at all (zero, not finite) becomes -Z,
    // so that a frame is never NaN or black. Unreachable for a loaded scene: the parser
    // keeps every camera state of its motion away from the target, within kCoordinate.
    glm::dvec3 forward = state.target - state.position;
    double length = glm::length(forward);
    if (!(length >= 1e-150 && length <= 1e150)) {
        glm::dvec3 unit(0.0, 0.0, -1.0);
        normalize_direction(forward, unit);
        // Far enough that adding it to a large position is not lost to rounding.
        const double reach = std::max(1.0, glm::length(state.position));
        state.target = state.position + unit * (std::isfinite(reach) ? reach : 1.0);
        forward = unit;
        length = 1.0;
    }
    glm::dvec3 up(0.0, 1.0, 0.0);
    if (!normalize_direction(state.up, up))
        state.up = up;
    else if (!(glm::length(state.up) >= 1e-150 && glm::length(state.up) <= 1e150))
        state.up = up;
    // An animated camera may pass where up lines up with the view: turn up a
    // little rather than lose the view (lookAt would divide by zero).
    if (glm::length(glm::cross(forward / length, up)) < 1e-6)
        state.up = std::abs(forward.z) < 0.9 * length ? glm::dvec3(0, 0, -1) : glm::dvec3(0, 1, 0);
    state.fov_y_deg = camera.fov_y_deg;
    fit_depth_range(camera, state);
    return state;
}

void fit_depth_range(const Camera& camera, CameraState& state) {
    double near = camera_default_near, far = camera_default_far;
    const glm::dvec3 offset = state.target - state.position;
    const double length = glm::length(offset);
    const bool bounded = camera.bounds_min.x <= camera.bounds_max.x &&
                         camera.bounds_min.y <= camera.bounds_max.y &&
                         camera.bounds_min.z <= camera.bounds_max.z;
    if (bounded && length > 0.0 && std::isfinite(length)) {
        const glm::dvec3 forward = offset / length;
        double nearest = HUGE_VAL, farthest = -HUGE_VAL;
        for (int k = 0; k < 8; ++k) {
            const glm::dvec3 corner(k & 1 ? camera.bounds_max.x : camera.bounds_min.x,
                                    k & 2 ? camera.bounds_max.y : camera.bounds_min.y,
                                    k & 4 ? camera.bounds_max.z : camera.bounds_min.z);
            const double depth = glm::dot(corner - state.position, forward);
            nearest = std::min(nearest, depth);
            farthest = std::max(farthest, depth);
        }
        const double fitted_far = fitted_far_margin * farthest;
        const double fitted_near = std::max(0.5 * nearest, fitted_far / fitted_depth_ratio);
        // The defaults hold the box when it ends before 100 and starts beyond 0.1 (or
        // around the eye, where no near would hold all of it): kept, so that the
        // scenes they suited render as before.
        const bool defaults_hold =
            fitted_far <= camera_default_far && (nearest <= 0.0 || fitted_near >= near);
        if (farthest > 0.0 && std::isfinite(farthest) && !defaults_hold) {
            far = fitted_far;
            near = fitted_near;
        }
    }
    // One plane given: the other fitted around it.
    if (camera.far && !camera.near)
        near = std::min(near, 0.5 * *camera.far);
    if (camera.near && !camera.far)
        far = std::max(far, 2.0 * *camera.near);
    if (camera.far)
        far = *camera.far;
    if (camera.near)
        near = *camera.near;
    state.near = near;
    state.far = far;
}

glm::dmat4 object_transform(const Object& object) {
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), object.position);
    m = glm::rotate(m, glm::radians(object.rotation_deg.z), glm::dvec3(0.0, 0.0, 1.0));
    m = glm::rotate(m, glm::radians(object.rotation_deg.y), glm::dvec3(0.0, 1.0, 0.0));
    m = glm::rotate(m, glm::radians(object.rotation_deg.x), glm::dvec3(1.0, 0.0, 0.0));
    return glm::scale(m, object.scale);
}

} // namespace lanterne

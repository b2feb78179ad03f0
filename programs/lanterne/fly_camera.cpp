#include "fly_camera.h"

#include <algorithm>
#include <cmath>

namespace lanterne::app {

glm::dvec3 FlyCamera::forward() const {
    return {std::cos(pitch) * std::sin(yaw), std::sin(pitch), -std::cos(pitch) * std::cos(yaw)};
}

void FlyCamera::take_over(const CameraState& from) {
    active = true;
    position = from.position;
    glm::dvec3 d = from.target - from.position;
    double len = glm::length(d);
    d = len > 0.0 ? d / len : glm::dvec3(0, 0, -1);
    orbit_distance = len > 0.0 ? len : 1.0;
    yaw = std::atan2(d.x, -d.z);
    pitch = std::asin(std::clamp(d.y, -1.0, 1.0));
}

CameraState FlyCamera::steer(const FlyInput& input, CameraState camera, double speed, double dt) {
    const bool dragging = input.looking || input.orbiting;
    const bool cursor_moved = input.cursor_dx != 0.0 || input.cursor_dy != 0.0;
    if ((dragging && cursor_moved) || input.move != glm::dvec3(0.0)) {
        if (!active)
            take_over(camera);
        if (dragging) {
            const glm::dvec3 pivot = position + forward() * orbit_distance;
            // Orbiting turns the view against the drag, so the scene follows the cursor.
            const double turn = input.orbiting ? -1.0 : 1.0;
            yaw += turn * input.cursor_dx * 0.005;
            pitch = std::clamp(pitch - turn * input.cursor_dy * 0.005, -1.55, 1.55);
            if (input.orbiting)
                position = pivot - forward() * orbit_distance;
        }
        const double units_per_second = speed * (input.fast ? 4.0 : 1.0);
        const glm::dvec3 f = forward();
        const glm::dvec3 right = glm::normalize(glm::cross(f, glm::dvec3(0, 1, 0)));
        const glm::dvec3& move = input.move;
        position +=
            (f * move.z + right * move.x + glm::dvec3(0, 1, 0) * move.y) * units_per_second * dt;
    }
    if (active) {
        camera.position = position;
        // The orbit pivot, so a printed camera keeps the point it turns about.
        camera.target = position + forward() * orbit_distance;
        camera.up = {0, 1, 0};
    }
    return camera;
}

} // namespace lanterne::app

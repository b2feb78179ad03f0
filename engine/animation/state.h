// The world-space state of the scene's moving parts at a scene time: pure
// functions of the loaded description and the time, so any frame can be
// evaluated on its own (the renderer, the reference and the checks share them).
#pragma once

#include "animation/animation.h"

#include <glm/glm.hpp>

namespace lanterne {

// scene/scene.h; declared here so that header can include this one.
struct Light;
struct Camera;
struct Object;

struct LightState {
    glm::dvec3 position{0.0};
    glm::dvec3 color{1.0};
    double intensity = 1.0;
    double radius = 1.0;
};
struct CameraState {
    glm::dvec3 position{0.0}, target{0.0, 0.0, -1.0}, up{0.0, 1.0, 0.0};
    double fov_y_deg = 60.0, near = 0.05, far = 100.0;
};
LightState light_at(const Light& light, double time);
CameraState camera_at(const Camera& camera, double time);
// The object's model matrix: translate * rotate(Z) * rotate(Y) * rotate(X) * scale.
glm::dmat4 object_transform(const Object& object);

} // namespace lanterne

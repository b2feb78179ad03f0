// The player's free-flying camera: it takes over from the scene camera on the
// first move or drag, looks and orbits with the mouse and flies with the keys.
#pragma once

#include "scene/state.h"

#include <glm/glm.hpp>

namespace lanterne::app {

// What the hands do in one frame (play_input.cpp reads it from the window).
struct FlyInput {
    double cursor_dx = 0.0, cursor_dy = 0.0; // pixels since the last frame
    bool looking = false;                    // a drag turns the view
    bool orbiting = false;                   // a drag turns about the target
    glm::dvec3 move{0.0};                    // right, up, forward: each -1, 0 or 1
    bool fast = false;
};

struct FlyCamera {
    bool active = false;
    glm::dvec3 position{0.0};
    double yaw = 0.0, pitch = 0.0; // radians; yaw 0 looks down -Z
    // Orbiting turns about the point this far ahead: the scene camera's target when
    // taken over, carried along as the camera flies.
    double orbit_distance = 1.0;

    glm::dvec3 forward() const;
    void take_over(const CameraState& from);
    // `scene_camera`, or the fly camera once a move or a drag took over from it;
    // `speed` in scene units per second.
    CameraState steer(const FlyInput& input, CameraState scene_camera, double speed, double dt);
};

} // namespace lanterne::app

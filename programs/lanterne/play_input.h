// The player's keys and mouse: what each key toggles, and the hands' moves the
// fly camera follows.
#pragma once

#include "fly_camera.h"

#include "frontend/frontend.h"

struct GLFWwindow;

namespace lanterne::app {

// The keys, as the help and the overlay list them.
extern const char* const keys_help;

// What the keys change, read by the loop.
struct Controls {
    RenderToggles toggles;
    FlyCamera fly;
    double time_scale = 1.0;
    // Flying speed in scene radii per second: half a radius, times the wheel's steps.
    double speed_radii = 0.5;
    bool paused = false, show_help = false, want_screenshot = false, want_reload = false;
    bool show_status = true;
    bool want_camera_printed = false;
    bool key_pressed = false;              // any key since the loop last looked: hides the warnings
    double cursor_x = 0.0, cursor_y = 0.0; // at the last frame
};

// Points the window's key and scroll callbacks at `controls`, which must outlive
// the window's use of them.
void attach_controls(GLFWwindow* window, Controls& controls);
// The keys and buttons held and the cursor's move since the last call.
FlyInput read_fly_input(GLFWwindow* window, Controls& controls);

} // namespace lanterne::app

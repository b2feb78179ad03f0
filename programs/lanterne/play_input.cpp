#include "play_input.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>

namespace lanterne::app {

const char* const keys_help =
    "keys: WASD move, Q/E down/up, shift faster, wheel speed,\n"
    "      left drag look, right drag (or Alt + left) orbit the target,\n"
    "      C scene camera, V print the camera as JSON, P pause, +/- time scale,\n"
    "      1 specular, 2 parallax, 3 attenuation, 4 emissive, 5 normal maps, 6 shadows,\n"
    "      L light markers, K light scissors, N normals/tangents/bitangents view,\n"
    "      O status overlay, H help, F12 screenshot, R reload, Esc quit";

namespace {

void on_key(GLFWwindow* window, int key, int, int action, int) {
    if (action != GLFW_PRESS)
        return;
    auto* c = static_cast<Controls*>(glfwGetWindowUserPointer(window));
    c->key_pressed = true;
    RenderToggles& t = c->toggles;
    switch (key) {
    case GLFW_KEY_ESCAPE:
        glfwSetWindowShouldClose(window, GLFW_TRUE);
        break;
    case GLFW_KEY_P:
        c->paused = !c->paused;
        break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
        c->time_scale = std::min(c->time_scale * 2.0, 64.0);
        break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
        c->time_scale = std::max(c->time_scale / 2.0, 1.0 / 64.0);
        break;
    case GLFW_KEY_1:
        t.specular = !t.specular;
        break;
    case GLFW_KEY_2:
        t.parallax = !t.parallax;
        break;
    case GLFW_KEY_3:
        t.attenuation = !t.attenuation;
        break;
    case GLFW_KEY_4:
        t.emissive = !t.emissive;
        break;
    case GLFW_KEY_5:
        t.normal_maps = !t.normal_maps;
        break;
    case GLFW_KEY_6:
        t.shadows = !t.shadows;
        break;
    case GLFW_KEY_L:
        t.light_markers = !t.light_markers;
        break;
    case GLFW_KEY_K:
        t.light_scissors = !t.light_scissors;
        break;
    case GLFW_KEY_N:
        t.surface_view = t.surface_view == SurfaceView::Lit        ? SurfaceView::Normals
                         : t.surface_view == SurfaceView::Normals  ? SurfaceView::Tangents
                         : t.surface_view == SurfaceView::Tangents ? SurfaceView::Bitangents
                                                                   : SurfaceView::Lit;
        break;
    case GLFW_KEY_O:
        c->show_status = !c->show_status;
        break;
    case GLFW_KEY_H:
        c->show_help = !c->show_help;
        break;
    case GLFW_KEY_C:
        c->fly.active = false;
        break;
    case GLFW_KEY_V:
        c->want_camera_printed = true;
        break;
    case GLFW_KEY_F12:
        c->want_screenshot = true;
        break;
    case GLFW_KEY_R:
        c->want_reload = true;
        break;
    default:
        break;
    }
}

// Each wheel notch multiplies the speed by this (or divides by it).
constexpr double speed_step = 1.25;

void on_scroll(GLFWwindow* window, double, double notches) {
    auto* c = static_cast<Controls*>(glfwGetWindowUserPointer(window));
    c->speed_radii = std::clamp(c->speed_radii * std::pow(speed_step, notches), 1e-4, 1e4);
}

} // namespace

void attach_controls(GLFWwindow* window, Controls& controls) {
    glfwGetCursorPos(window, &controls.cursor_x, &controls.cursor_y);
    glfwSetWindowUserPointer(window, &controls);
    glfwSetKeyCallback(window, on_key);
    glfwSetScrollCallback(window, on_scroll);
}

FlyInput read_fly_input(GLFWwindow* w, Controls& c) {
    double x = 0.0, y = 0.0;
    glfwGetCursorPos(w, &x, &y);
    auto down = [&](int key) { return glfwGetKey(w, key) == GLFW_PRESS; };
    const bool left = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const bool alt = down(GLFW_KEY_LEFT_ALT) || down(GLFW_KEY_RIGHT_ALT);
    FlyInput input;
    input.cursor_dx = x - c.cursor_x;
    input.cursor_dy = y - c.cursor_y;
    // Alt + left for a touchpad without a right button.
    input.orbiting = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS || (left && alt);
    input.looking = left && !input.orbiting;
    input.move = {double(down(GLFW_KEY_D)) - double(down(GLFW_KEY_A)),
                  double(down(GLFW_KEY_E)) - double(down(GLFW_KEY_Q)),
                  double(down(GLFW_KEY_W)) - double(down(GLFW_KEY_S))};
    input.fast = down(GLFW_KEY_LEFT_SHIFT) || down(GLFW_KEY_RIGHT_SHIFT);
    c.cursor_x = x;
    c.cursor_y = y;
    return input;
}

} // namespace lanterne::app

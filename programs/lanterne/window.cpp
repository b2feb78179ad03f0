#include "app.h"

#include "gl/gl.h"

#include <GLFW/glfw3.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace lanterne::app {

static int open_windows = 0;

Window::~Window() {
    if (window_) {
        glfwDestroyWindow(window_);
        if (--open_windows == 0)
            glfwTerminate();
    }
}

bool Window::open(int width, int height, const std::string& title, bool visible,
                  std::string* error) {
    // GLFW's last complaint goes into our error message, once, not once per try.
    static std::string last_glfw_error;
    glfwSetErrorCallback([](int, const char* message) { last_glfw_error = message; });
    // A display that is named but refuses a connection now and then (a busy Xvfb
    // under a parallel test run) gets a few more tries before we give up.
    bool initialized = open_windows > 0 || glfwInit();
    for (int attempt = 0; !initialized && std::getenv("DISPLAY") && attempt < 10; ++attempt) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        initialized = glfwInit();
    }
    if (!initialized) {
        *error = "cannot initialize GLFW: " + last_glfw_error +
                 " (is there a display? headless: run under xvfb-run)";
        return false;
    }
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
    // The ARB programs and fixed-function state need the compatibility profile.
    glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
    glfwWindowHint(GLFW_DEPTH_BITS, 24);
    glfwWindowHint(GLFW_STENCIL_BITS, 8); // the light passes shade each pixel once
    // A scene with sRGB output then blends in linear in play as in capture; the
    // renderer checks what it got and encodes in a resolve pass where it is not.
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) {
        if (open_windows == 0)
            glfwTerminate();
        *error = "cannot create an OpenGL window: " + last_glfw_error;
        return false;
    }
    ++open_windows;
    glfwMakeContextCurrent(window_);
    return gl::init_glew(error);
}

int open_offscreen_context(Window& window) {
    std::string error;
    if (!window.open(64, 64, "lanterne", false, &error)) {
        std::fprintf(stderr, "lanterne: %s\n", error.c_str());
        return exit_failure;
    }
    std::vector<std::string> missing = missing_gl_capabilities();
    if (!missing.empty()) {
        std::fprintf(stderr,
                     "lanterne: the OpenGL driver (%s, %s) lacks what the pipeline needs:\n",
                     gl::renderer_string().c_str(), gl::version_string().c_str());
        for (const std::string& name : missing)
            std::fprintf(stderr, "  %s\n", name.c_str());
        return exit_missing_gl;
    }
    return exit_ok;
}

} // namespace lanterne::app

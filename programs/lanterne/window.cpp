#include "app.h"

#include "backend/backend.h"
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

const char* offscreen_context_help() {
    return "Renders with EGL and no display server where the driver offers it (Mesa's\n"
           "surfaceless platform), else in a hidden window under X. LANTERNE_GL=egl or\n"
           "LANTERNE_GL=glx forces one; the report's \"gl_context\" says which ran.";
}

int open_offscreen_context(OffscreenContext& context) {
    const char* forced = std::getenv("LANTERNE_GL");
    const std::string wanted = forced ? forced : "";
    if (!wanted.empty() && wanted != "egl" && wanted != "glx") {
        std::fprintf(stderr,
                     "lanterne: LANTERNE_GL=%s: expected egl (no display server) or glx (a "
                     "hidden window under X), or leave it unset to try egl then glx\n",
                     wanted.c_str());
        return exit_bad_input;
    }
    std::string egl_error, glx_error;
    bool egl_lacks_extensions = false;
    if (wanted != "glx" && context.headless.create(&egl_error)) {
        std::vector<std::string> missing = missing_gl_capabilities();
        if (missing.empty() || wanted == "egl") {
            context.kind = "EGL surfaceless";
        } else {
            // Another driver may sit behind X (a GPU's GLX where EGL is Mesa's).
            egl_error = "its driver (" + gl::renderer_string() + ") lacks";
            for (const std::string& name : missing)
                egl_error += " " + name;
            context.headless.release();
            egl_lacks_extensions = true;
        }
    }
    if (context.kind.empty() && wanted != "egl") {
        if (context.window.open(64, 64, "lanterne", false, &glx_error))
            context.kind = "GLX hidden window";
        else if (egl_lacks_extensions && context.headless.create(&egl_error))
            context.kind = "EGL surfaceless"; // its missing extensions are the news
    }
    if (context.kind.empty()) {
        // Both reasons where both were tried: the fix is either one's.
        if (wanted != "glx")
            std::fprintf(stderr, "lanterne: no headless (EGL) OpenGL context: %s\n",
                         egl_error.c_str());
        if (wanted != "egl")
            std::fprintf(stderr, "lanterne: %s\n", glx_error.c_str());
        return exit_failure;
    }
    std::vector<std::string> missing = missing_gl_capabilities();
    if (!missing.empty()) {
        std::fprintf(
            stderr, "lanterne: the OpenGL driver (%s, %s, %s) lacks what the pipeline needs:\n",
            gl::renderer_string().c_str(), gl::version_string().c_str(), context.kind.c_str());
        for (const std::string& name : missing)
            std::fprintf(stderr, "  %s\n", name.c_str());
        return exit_missing_gl;
    }
    return exit_ok;
}

} // namespace lanterne::app

#include "gl/context.h"

#include "gl/gl.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLFW/glfw3.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace lanterne::gl {

namespace {

bool has_extension(const char* list, const char* name) {
    if (!list)
        return false;
    const std::size_t length = std::strlen(name);
    for (const char* at = std::strstr(list, name); at; at = std::strstr(at + length, name))
        if ((at == list || at[-1] == ' ') && (at[length] == ' ' || at[length] == '\0'))
            return true;
    return false;
}

std::string egl_error_name(EGLint code) {
    switch (code) {
    case EGL_NOT_INITIALIZED:
        return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ALLOC:
        return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
        return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
        return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
        return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
        return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
        return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
        return "EGL_BAD_PARAMETER";
    default:
        return "EGL error " + std::to_string(code);
    }
}

} // namespace

HeadlessContext::~HeadlessContext() {
    release();
}

void HeadlessContext::release() {
    if (display_) {
        EGLDisplay display = static_cast<EGLDisplay>(display_);
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (context_)
            eglDestroyContext(display, static_cast<EGLContext>(context_));
        eglTerminate(display);
    }
    display_ = nullptr;
    context_ = nullptr;
}

bool HeadlessContext::create(std::string* error) {
    release();
    // Client extensions: what this libEGL offers before any display exists.
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_extension(client, "EGL_EXT_platform_base") ||
        !has_extension(client, "EGL_MESA_platform_surfaceless")) {
        *error = "EGL offers no surfaceless platform (EGL_MESA_platform_surfaceless: Mesa's "
                 "libegl-mesa0)";
        return false;
    }
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) {
        *error = "EGL lists EGL_EXT_platform_base but has no eglGetPlatformDisplayEXT";
        return false;
    }
    EGLDisplay display =
        get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, nullptr, nullptr)) {
        *error = "cannot open EGL's surfaceless display: " + egl_error_name(eglGetError());
        return false;
    }
    display_ = display;
    auto fail = [&](const std::string& what) {
        *error = what;
        release();
        return false;
    };
    const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
    // Current with no surface at all: there is no window to draw on.
    if (!has_extension(extensions, "EGL_KHR_surfaceless_context"))
        return fail("the EGL driver cannot make a context current without a surface "
                    "(no EGL_KHR_surfaceless_context)");
    // Desktop OpenGL, not OpenGL ES: the pipeline is ARB assembly programs.
    if (!eglBindAPI(EGL_OPENGL_API))
        return fail("the EGL driver offers no desktop OpenGL: " + egl_error_name(eglGetError()));
    EGLConfig config = nullptr;
    if (!has_extension(extensions, "EGL_KHR_no_config_context")) {
        const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
        EGLint count = 0;
        if (!eglChooseConfig(display, wanted, &config, 1, &count) || count == 0)
            return fail("the EGL driver has no configuration for desktop OpenGL");
    }
    // No version or profile asked for: Mesa then gives the highest compatibility
    // profile, and the capability check names any ARB extension it lacks.
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT)
        return fail("cannot create an EGL OpenGL context: " + egl_error_name(eglGetError()));
    context_ = context;
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
        return fail("cannot make the EGL context current without a surface: " +
                    egl_error_name(eglGetError()));
    std::string glew_error;
    if (!init_glew(&glew_error, GlewWindowSystem::None))
        return fail(glew_error);
    return true;
}

namespace {

int open_windows = 0;

} // namespace

WindowContext::~WindowContext() {
    if (window_) {
        glfwDestroyWindow(window_);
        if (--open_windows == 0)
            glfwTerminate();
    }
}

bool WindowContext::open(int width, int height, const std::string& title, bool visible,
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
    return init_glew(error);
}

bool open_offscreen(OffscreenContext& context, OffscreenKind wanted, MissingCapabilities missing) {
    bool egl_lacks_extensions = false;
    if (wanted != OffscreenKind::Glx && context.headless.create(&context.egl_error)) {
        std::vector<std::string> lacking = missing();
        if (lacking.empty() || wanted == OffscreenKind::Egl) {
            context.kind = "EGL surfaceless";
        } else {
            context.egl_error = "its driver (" + renderer_string() + ") lacks";
            for (const std::string& name : lacking)
                context.egl_error += " " + name;
            context.headless.release();
            egl_lacks_extensions = true;
        }
    }
    if (context.kind.empty() && wanted != OffscreenKind::Egl) {
        if (context.window.open(64, 64, "lanterne", false, &context.glx_error))
            context.kind = "GLX hidden window";
        else if (egl_lacks_extensions && context.headless.create(&context.egl_error))
            context.kind = "EGL surfaceless";
    }
    return !context.kind.empty();
}

} // namespace lanterne::gl

// The two ways a GL context starts, shared by the lanterne command and the GL
// tests: EGL on Mesa's surfaceless platform, which needs no display server
// (render nodes of a farm have no X server, and off-screen work draws into
// framebuffer objects only), and a GLFW window (GLX under X), visible for the
// player or hidden. Both make their context current and load GLEW on it.
#pragma once

#include <string>
#include <vector>

struct GLFWwindow;

namespace lanterne::gl {

class HeadlessContext {
  public:
    HeadlessContext() = default;
    ~HeadlessContext();
    HeadlessContext(const HeadlessContext&) = delete;
    HeadlessContext& operator=(const HeadlessContext&) = delete;

    // Makes a desktop OpenGL context (the compatibility profile the ARB programs
    // need) current with no surface and loads GLEW's entry points on it. False,
    // with what the driver lacks, where EGL or its surfaceless platform is missing;
    // the object is then empty and another kind of context can be tried.
    bool create(std::string* error);
    explicit operator bool() const { return context_ != nullptr; }
    // Destroys the context (current or not) and closes the display.
    void release();

  private:
    // EGLDisplay and EGLContext, kept opaque so that EGL's headers (which pull
    // in X11's on some builds) stay out of every file that includes this one.
    void* display_ = nullptr;
    void* context_ = nullptr;
};

// A GL context in a GLFW window: the compatibility profile, a depth buffer and
// the stencil through which the light passes shade each pixel once.
class WindowContext {
  public:
    WindowContext() = default;
    ~WindowContext();
    WindowContext(const WindowContext&) = delete;
    WindowContext& operator=(const WindowContext&) = delete;
    // Opens the window, makes its context current and initializes GLEW. False,
    // with GLFW's complaint, where there is no display or no such context.
    bool open(int width, int height, const std::string& title, bool visible, std::string* error);
    GLFWwindow* handle() const { return window_; }

  private:
    GLFWwindow* window_ = nullptr;
};

// Which kind off-screen work may get: either (EGL first), or only one of them.
enum class OffscreenKind { Either, Egl, Glx };

// The context of off-screen work: EGL with no display server where the driver
// offers it, so that a render node without X renders too; else a hidden window.
struct OffscreenContext {
    HeadlessContext headless;
    WindowContext window;
    std::string kind;                 // "EGL surfaceless" or "GLX hidden window"; "" when none
    std::string egl_error, glx_error; // why each kind tried could not open
};

// What the pipeline needs that the current context lacks, by name.
using MissingCapabilities = std::vector<std::string> (*)();

// Opens `wanted`. With either, an EGL context whose driver lacks some of what
// `missing` names is given up for the window (another driver may sit behind X,
// a GPU's GLX where EGL is Mesa's), and taken after all when no window opens:
// its missing extensions are then the news. False when no context opened.
bool open_offscreen(OffscreenContext& context, OffscreenKind wanted, MissingCapabilities missing);

} // namespace lanterne::gl

// An OpenGL context that needs no display server: EGL on Mesa's surfaceless
// platform. Render nodes of a farm have no X server, and off-screen work draws
// into framebuffer objects only, so it has no use for a window's surface.
#pragma once

#include <string>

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

} // namespace lanterne::gl

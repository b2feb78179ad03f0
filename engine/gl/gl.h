// OpenGL plumbing: move-only owners of GL names, the capability check, the ARB
// program loader and an off-screen render target. Include this instead of GL/gl.h.
#pragma once

#include "gl/program_error.h"

#include <GL/glew.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace lanterne::gl {

// Owns one GL name. The empty state (0) needs no context, so owners can be
// declared, moved and destroyed anywhere; only a non-zero name is deleted.
template <void (*Delete)(GLuint)> class Handle {
  public:
    Handle() = default;
    explicit Handle(GLuint id) : id_(id) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
    Handle& operator=(Handle&& other) noexcept {
        if (this != &other) {
            reset();
            id_ = std::exchange(other.id_, 0);
        }
        return *this;
    }
    ~Handle() { reset(); }

    GLuint id() const { return id_; }
    explicit operator bool() const { return id_ != 0; }
    void reset() {
        if (id_ != 0)
            Delete(id_);
        id_ = 0;
    }

  private:
    GLuint id_ = 0;
};

void delete_buffer(GLuint id);
void delete_texture(GLuint id);
void delete_framebuffer(GLuint id);
void delete_renderbuffer(GLuint id);
void delete_query(GLuint id);
void delete_arb_program(GLuint id);

using Buffer = Handle<delete_buffer>;
using Texture = Handle<delete_texture>;
using Framebuffer = Handle<delete_framebuffer>;
using Renderbuffer = Handle<delete_renderbuffer>;
using Query = Handle<delete_query>;
using ArbProgram = Handle<delete_arb_program>;

Buffer make_buffer(GLenum target, const void* data, std::size_t bytes);
Query make_query();

// Which window system's extensions GLEW loads beside OpenGL's: GLX for a GLFW
// window under X, none for a headless (EGL) context, where Debian's GLX-built
// GLEW finds no GLX display and says so only after loading every GL entry point.
enum class GlewWindowSystem { Glx, None };
// Initializes GLEW on the current context. False (with a message) when it fails.
bool init_glew(std::string* error, GlewWindowSystem system = GlewWindowSystem::Glx);
// The extensions the pipeline cannot run without.
const std::vector<std::string>& required_extensions();
// Those of them the current context lacks (all of them, not just the first).
std::vector<std::string> missing_extensions();
// The same against any test of support (for tests, and drivers that lie).
std::vector<std::string> missing_extensions(bool (*supported)(const std::string& name));
std::string renderer_string();
std::string version_string();

// Compiles `source` for GL_VERTEX_PROGRAM_ARB or GL_FRAGMENT_PROGRAM_ARB. On
// failure returns an empty program and fills `error` (`file` names the source
// in messages). Also rejects programs the driver accepts but would run in
// software or beyond native limits (GL_PROGRAM_UNDER_NATIVE_LIMITS_ARB).
ArbProgram compile_arb_program(GLenum target, const std::string& source, const std::string& file,
                               ProgramError* error);
// The driver's native instruction count of a loaded program.
int native_instruction_count(GLenum target, const ArbProgram& program);

// A framebuffer object with one color attachment and a depth buffer: the
// off-screen target of captures and tests. Formats: GL_RGBA8, GL_SRGB8_ALPHA8 (an
// sRGB output: with GL_FRAMEBUFFER_SRGB writes are encoded and blending decodes
// first; reading back gives the stored, encoded bytes), GL_RGBA16F, GL_RGBA32F.
// The 8-bit format of a scene's output: GL_SRGB8_ALPHA8 when `srgb_output`.
inline GLenum output_color_format(bool srgb_output) {
    return srgb_output ? GL_SRGB8_ALPHA8 : GL_RGBA8;
}

class RenderTarget {
  public:
    RenderTarget() = default;
    // False (with a message) when the driver cannot make it complete; the target
    // is then empty, as a default-constructed one (no half-made object). Depth:
    // GL_DEPTH24_STENCIL8, or GL_DEPTH32F_STENCIL8 for reversed depth.
    bool create(int width, int height, GLenum color_format, std::string* error,
                GLenum depth_format = GL_DEPTH24_STENCIL8);
    void bind() const;
    static void bind_default();
    int width() const { return width_; }
    int height() const { return height_; }
    GLenum color_format() const { return color_format_; }
    GLenum depth_format() const { return depth_format_; }
    GLuint color_texture() const { return color_.id(); }
    GLuint framebuffer() const { return framebuffer_.id(); }
    // Bottom-up GL rows turned top-down, as image files store them.
    std::vector<std::uint8_t> read_rgba8() const;
    std::vector<float> read_rgba32f() const;

  private:
    int width_ = 0, height_ = 0;
    GLenum color_format_ = GL_NONE, depth_format_ = GL_NONE;
    Framebuffer framebuffer_;
    Texture color_;
    Renderbuffer depth_;
};

// A framebuffer object whose color and depth-stencil are multisampled renderbuffers
// of one sample count: where every pass draws when a scene asks for antialiasing.
// Drawn into as a RenderTarget is; resolved (averaged per pixel) by a blit into a
// single-sampled framebuffer of the same size. The stencil is per sample too, so the
// shadow volumes' counts and the light volumes' marks are kept for each sample.
class MultisampleTarget {
  public:
    // `samples` is what is asked; the driver may give more (samples() says what it
    // gave). False (with a message) when it cannot make it complete; then empty.
    bool create(int width, int height, int samples, GLenum color_format, std::string* error,
                GLenum depth_format = GL_DEPTH24_STENCIL8);
    void bind() const;
    explicit operator bool() const { return bool(framebuffer_); }
    int width() const { return width_; }
    int height() const { return height_; }
    int samples() const { return samples_; }
    int requested_samples() const { return requested_; }
    GLenum color_format() const { return color_format_; }
    GLenum depth_format() const { return depth_format_; }
    GLuint framebuffer() const { return framebuffer_.id(); }
    // Each sample's position in its pixel as the GL reports it (GL_SAMPLE_POSITION):
    // x then y, 0 to 1 from the pixel's lower-left corner, samples() pairs.
    const std::vector<float>& sample_positions() const { return positions_; }

  private:
    int width_ = 0, height_ = 0, samples_ = 0, requested_ = 0;
    GLenum color_format_ = GL_NONE, depth_format_ = GL_NONE;
    Framebuffer framebuffer_;
    Renderbuffer color_, depth_;
    std::vector<float> positions_;
};
// GL_MAX_SAMPLES of the current context (1 when it cannot multisample).
int max_samples();
// The largest of 1, 2, 4, 8 not above both `samples` and max_samples().
int supported_samples(int samples);

// Drains the GL error queue; returns the first error or GL_NO_ERROR.
GLenum take_error();
// A GL enum as four hex digits ("0505" for GL_OUT_OF_MEMORY), for messages.
std::string hex(GLenum value);

} // namespace lanterne::gl

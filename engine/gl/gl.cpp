#include "gl/gl.h"

#include <algorithm>

namespace lanterne::gl {

void delete_buffer(GLuint id) {
    glDeleteBuffers(1, &id);
}
void delete_texture(GLuint id) {
    glDeleteTextures(1, &id);
}
void delete_framebuffer(GLuint id) {
    glDeleteFramebuffers(1, &id);
}
void delete_renderbuffer(GLuint id) {
    glDeleteRenderbuffers(1, &id);
}
void delete_query(GLuint id) {
    glDeleteQueries(1, &id);
}
void delete_arb_program(GLuint id) {
    glDeleteProgramsARB(1, &id);
}

Buffer make_buffer(GLenum target, const void* data, std::size_t bytes) {
    GLuint id = 0;
    glGenBuffers(1, &id);
    glBindBuffer(target, id);
    glBufferData(target, static_cast<GLsizeiptr>(bytes), data, GL_STATIC_DRAW);
    glBindBuffer(target, 0);
    return Buffer(id);
}

Query make_query() {
    GLuint id = 0;
    glGenQueries(1, &id);
    return Query(id);
}

bool init_glew(std::string* error, GlewWindowSystem system) {
    glewExperimental = GL_TRUE;
    GLenum status = glewInit();
    // GLEW may raise a harmless GL error while probing; do not leave it queued.
    take_error();
    // glewContextInit, which stops before GLX, is not exported by Debian's GLEW.
    if (system == GlewWindowSystem::None && status == GLEW_ERROR_NO_GLX_DISPLAY)
        status = GLEW_OK;
    if (status != GLEW_OK) {
        *error = std::string("cannot initialize GLEW: ") +
                 reinterpret_cast<const char*>(glewGetErrorString(status));
        return false;
    }
    return true;
}

const std::vector<std::string>& required_extensions() {
    static const std::vector<std::string> names = {
        "GL_ARB_vertex_program",       "GL_ARB_fragment_program", "GL_ARB_multitexture",
        "GL_ARB_vertex_buffer_object", "GL_EXT_texture3D",        "GL_ARB_framebuffer_object",
        "GL_ARB_occlusion_query",      "GL_ARB_timer_query",
    };
    return names;
}

std::vector<std::string> missing_extensions(bool (*supported)(const std::string& name)) {
    std::vector<std::string> missing;
    for (const std::string& name : required_extensions())
        if (!supported(name))
            missing.push_back(name);
    return missing;
}

std::vector<std::string> missing_extensions() {
    return missing_extensions(
        [](const std::string& name) { return glewIsSupported(name.c_str()) == GL_TRUE; });
}

static std::string gl_string(GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? reinterpret_cast<const char*>(s) : "";
}
std::string renderer_string() {
    return gl_string(GL_RENDERER);
}
std::string version_string() {
    return gl_string(GL_VERSION);
}

std::string hex(GLenum value) {
    char text[16];
    std::snprintf(text, sizeof text, "%04X", static_cast<unsigned>(value));
    return text;
}

GLenum take_error() {
    GLenum first = glGetError();
    for (GLenum e = first; e != GL_NO_ERROR; e = glGetError()) {
    }
    return first;
}

ArbProgram compile_arb_program(GLenum target, const std::string& source, const std::string& file,
                               ProgramError* error) {
    GLuint id = 0;
    glGenProgramsARB(1, &id);
    ArbProgram program(id);
    take_error();
    glBindProgramARB(target, id);
    glProgramStringARB(target, GL_PROGRAM_FORMAT_ASCII_ARB, static_cast<GLsizei>(source.size()),
                       source.data());
    GLenum status = take_error();
    GLint position = -1;
    glGetIntegerv(GL_PROGRAM_ERROR_POSITION_ARB, &position);
    if (status != GL_NO_ERROR || position != -1) {
        error->file = file;
        const GLubyte* message = glGetString(GL_PROGRAM_ERROR_STRING_ARB);
        error->driver_message = message ? reinterpret_cast<const char*>(message) : "";
        locate_program_error(source, position, error);
        glBindProgramARB(target, 0);
        return {};
    }
    GLint native = 1;
    glGetProgramivARB(target, GL_PROGRAM_UNDER_NATIVE_LIMITS_ARB, &native);
    glBindProgramARB(target, 0);
    if (!native) {
        error->file = file;
        error->line = 1;
        error->column = 1;
        error->driver_message = "the program exceeds the hardware's native limits";
        error->source_line.clear();
        return {};
    }
    return program;
}

int native_instruction_count(GLenum target, const ArbProgram& program) {
    if (!program)
        return 0;
    glBindProgramARB(target, program.id());
    GLint count = 0;
    glGetProgramivARB(target, GL_PROGRAM_NATIVE_INSTRUCTIONS_ARB, &count);
    glBindProgramARB(target, 0);
    return count;
}

bool RenderTarget::create(int width, int height, GLenum color_format, std::string* error,
                          GLenum depth_format) {
    // A failed creation leaves the empty target, never a half-made one.
    *this = RenderTarget();
    auto fail = [&](const std::string& why) {
        *this = RenderTarget();
        take_error();
        if (error)
            *error = "cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
                     " off-screen framebuffer (" + why + ")";
        return false;
    };
    if (width <= 0 || height <= 0)
        return fail("the size must be positive");
    width_ = width;
    height_ = height;
    color_format_ = color_format;
    depth_format_ = depth_format;
    GLuint id = 0;
    glGenTextures(1, &id);
    color_ = Texture(id);
    glBindTexture(GL_TEXTURE_2D, id);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    GLenum type =
        color_format == GL_RGBA8 || color_format == GL_SRGB8_ALPHA8 ? GL_UNSIGNED_BYTE : GL_FLOAT;
    glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(color_format), width, height, 0, GL_RGBA,
                 type, nullptr);
    glBindTexture(GL_TEXTURE_2D, 0);

    glGenRenderbuffers(1, &id);
    depth_ = Renderbuffer(id);
    glBindRenderbuffer(GL_RENDERBUFFER, id);
    // Stencil: the light passes shade each pixel once even where coplanar
    // surfaces share its depth, shadow volumes count, light volumes mark.
    glRenderbufferStorage(GL_RENDERBUFFER, depth_format, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);

    glGenFramebuffers(1, &id);
    framebuffer_ = Framebuffer(id);
    glBindFramebuffer(GL_FRAMEBUFFER, id);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_.id(), 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              depth_.id());
    GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (GLenum e = take_error(); e != GL_NO_ERROR)
        return fail("GL error 0x" + hex(e));
    if (status != GL_FRAMEBUFFER_COMPLETE)
        return fail("status 0x" + hex(status));
    return true;
}

int max_samples() {
    GLint n = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &n);
    take_error();
    return std::max(int(n), 1);
}

int supported_samples(int samples) {
    const int limit = std::min(samples, max_samples());
    int s = 1;
    while (s * 2 <= limit && s < 8)
        s *= 2;
    return s;
}

static GLuint multisampled_renderbuffer(int samples, GLenum format, int width, int height) {
    GLuint id = 0;
    glGenRenderbuffers(1, &id);
    glBindRenderbuffer(GL_RENDERBUFFER, id);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    return id;
}

bool MultisampleTarget::create(int width, int height, int samples, GLenum color_format,
                               std::string* error, GLenum depth_format) {
    *this = MultisampleTarget();
    auto fail = [&](const std::string& why) {
        *this = MultisampleTarget();
        take_error();
        if (error)
            *error = "cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
                     " framebuffer of " + std::to_string(samples) + " samples (" + why + ")";
        return false;
    };
    if (width <= 0 || height <= 0 || samples < 2)
        return fail("the size must be positive and the samples at least 2");
    width_ = width;
    height_ = height;
    requested_ = samples;
    color_format_ = color_format;
    depth_format_ = depth_format;
    color_ = Renderbuffer(multisampled_renderbuffer(samples, color_format, width, height));
    // The stencil counts shadow volumes and marks light volumes per sample: the
    // depth-stencil must have the color's sample count (else incomplete).
    depth_ = Renderbuffer(multisampled_renderbuffer(samples, depth_format, width, height));
    GLuint id = 0;
    glGenFramebuffers(1, &id);
    framebuffer_ = Framebuffer(id);
    glBindFramebuffer(GL_FRAMEBUFFER, id);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              depth_.id());
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    GLint given = 0;
    glGetIntegerv(GL_SAMPLES, &given);
    samples_ = int(given);
    for (int i = 0; status == GL_FRAMEBUFFER_COMPLETE && i < samples_; ++i) {
        GLfloat p[2] = {0.5f, 0.5f};
        glGetMultisamplefv(GL_SAMPLE_POSITION, GLuint(i), p);
        positions_.push_back(p[0]);
        positions_.push_back(p[1]);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (GLenum e = take_error(); e != GL_NO_ERROR)
        return fail("GL error 0x" + hex(e));
    if (status != GL_FRAMEBUFFER_COMPLETE)
        return fail("status 0x" + hex(status));
    if (samples_ < 2)
        return fail("the driver gave " + std::to_string(samples_) + " samples");
    return true;
}

void MultisampleTarget::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
    glViewport(0, 0, width_, height_);
}

void RenderTarget::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
    glViewport(0, 0, width_, height_);
}

void RenderTarget::bind_default() {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

template <typename T>
static std::vector<T> read_flipped(GLuint framebuffer, int width, int height, GLenum type) {
    std::vector<T> pixels(static_cast<std::size_t>(width) * height * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, type, pixels.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    std::size_t row = static_cast<std::size_t>(width) * 4;
    for (int y = 0; y < height / 2; ++y)
        std::swap_ranges(pixels.begin() + y * row, pixels.begin() + (y + 1) * row,
                         pixels.begin() + (height - 1 - y) * row);
    return pixels;
}

std::vector<std::uint8_t> RenderTarget::read_rgba8() const {
    return read_flipped<std::uint8_t>(framebuffer_.id(), width_, height_, GL_UNSIGNED_BYTE);
}

std::vector<float> RenderTarget::read_rgba32f() const {
    return read_flipped<float>(framebuffer_.id(), width_, height_, GL_FLOAT);
}

} // namespace lanterne::gl

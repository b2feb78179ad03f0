#include "backend/back_end.h"

#include "backend/backend.h"
#include "base/text.h"
#include "scene/color.h"
#include "scene/image.h"
#include "scene/state.h"
#include "shaders/bindings.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <stdexcept>

namespace lanterne {

namespace {

// The layout the light passes read: texcoord sets as in bindings.h.
struct GpuVertex {
    float position[3];
    float uv[2];
    float tangent[3];
    float bitangent[3];
    float normal[3];
};

std::uint32_t swatch_key(glm::vec3 color) {
    auto byte = [](float v) {
        return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
    };
    return byte(color.r) | byte(color.g) << 8 | byte(color.b) << 16;
}

GLint integer(GLenum name) {
    GLint v = 0;
    glGetIntegerv(name, &v);
    return v;
}

// A property of the bound draw framebuffer's color attachment; false when the
// driver cannot answer.
bool draw_attachment_parameter(GLenum parameter, GLint* value) {
    GLint buffer = integer(GL_DRAW_BUFFER);
    // The default framebuffer's attachments are named by side.
    if (buffer == GL_BACK)
        buffer = GL_BACK_LEFT;
    else if (buffer == GL_FRONT)
        buffer = GL_FRONT_LEFT;
    glGetFramebufferAttachmentParameteriv(GL_DRAW_FRAMEBUFFER, static_cast<GLenum>(buffer),
                                          parameter, value);
    return gl::take_error() == GL_NO_ERROR;
}

std::string rounded(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", value);
    return text;
}

// A camera whose far / near 24-bit depth cannot separate, on a GL (or with settings)
// that will not lay reversed depth: what to set instead.
void warn_of_depth_range(const Scene& scene, const RenderSettings& settings, Diagnostics& diag) {
    const CameraState camera = camera_at(scene.camera, 0.0);
    if (settings.reversed_depth != RenderSettings::ReversedDepth::Off ||
        !needs_reversed_depth(camera))
        return;
    const double ratio = camera.far / camera.near;
    diag.warning(scene.file, "/camera/near",
                 "far / near is " + rounded(ratio) +
                     ", more than a 24-bit depth buffer separates (" +
                     format_number(reversed_depth_min_ratio) +
                     "): shadows and light volumes will miss surfaces, and " +
                     (has_reversed_depth() ? std::string("reversed depth is off")
                                           : std::string("this GL lacks GL_ARB_clip_control for "
                                                         "a floating-point depth buffer")) +
                     "; set near to at least " + rounded(camera.far / reversed_depth_min_ratio) +
                     ", or far to at most " + rounded(camera.near * reversed_depth_min_ratio));
}

} // namespace

std::vector<std::string> missing_gl_capabilities() {
    std::vector<std::string> missing = gl::missing_extensions();
    if (!missing.empty())
        return missing; // the limits below cannot be queried without them
    using namespace binding;
    struct Limit {
        const char* name;
        GLint value;
        int needed;
    };
    auto program_limit = [](GLenum target, GLenum name) {
        GLint v = 0;
        glGetProgramivARB(target, name, &v);
        return v;
    };
    auto integer = [](GLenum name) {
        GLint v = 0;
        glGetIntegerv(name, &v);
        return v;
    };
    const Limit limits[] = {
        {"vertex program GL_MAX_PROGRAM_ENV_PARAMETERS_ARB",
         program_limit(GL_VERTEX_PROGRAM_ARB, GL_MAX_PROGRAM_ENV_PARAMETERS_ARB),
         std::max({vp_model_row + 2, vp_normal_row + 2, vp_direction_row + 2, vp_shadow_light,
                   vp_spot_row + 3}) +
             1},
        {"fragment program GL_MAX_PROGRAM_ENV_PARAMETERS_ARB",
         program_limit(GL_FRAGMENT_PROGRAM_ARB, GL_MAX_PROGRAM_ENV_PARAMETERS_ARB),
         std::max({fp_light_color, fp_ambient, fp_exposure}) + 1},
        {"fragment program GL_MAX_PROGRAM_LOCAL_PARAMETERS_ARB",
         program_limit(GL_FRAGMENT_PROGRAM_ARB, GL_MAX_PROGRAM_LOCAL_PARAMETERS_ARB),
         fp_height + 1},
        {"GL_MAX_TEXTURE_IMAGE_UNITS_ARB", integer(GL_MAX_TEXTURE_IMAGE_UNITS_ARB),
         unit_scratch + 1},
        {"GL_MAX_TEXTURE_COORDS_ARB", integer(GL_MAX_TEXTURE_COORDS_ARB),
         std::max({texcoord_normal, texcoord_color, interpolant_normal, interpolant_spot,
                   interpolant_color}) +
             1},
    };
    for (const Limit& l : limits)
        if (l.value < l.needed)
            missing.push_back(std::string(l.name) + " is " + std::to_string(l.value) + ", needs " +
                              std::to_string(l.needed));
    gl::take_error();
    return missing;
}

Target Target::bound() {
    Target target;
    target.framebuffer = GLuint(integer(GL_DRAW_FRAMEBUFFER_BINDING));
    GLint viewport[4] = {0, 0, 0, 0};
    glGetIntegerv(GL_VIEWPORT, viewport);
    target.viewport = {viewport[0], viewport[1], viewport[2], viewport[3]};
    // Whether it stores sRGB (GL_SRGB8_ALPHA8 attachment, or a default framebuffer
    // made sRGB-capable), so GL_FRAMEBUFFER_SRGB encodes writes and decodes the
    // destination of blending. A driver that cannot answer gets the path that
    // encodes in the resolve program.
    GLint encoding = GL_LINEAR;
    target.format.srgb =
        draw_attachment_parameter(GL_FRAMEBUFFER_ATTACHMENT_COLOR_ENCODING, &encoding) &&
        encoding == GL_SRGB;
    // Whether it stores floats (a render that counts NaN and Inf).
    GLint type = GL_UNSIGNED_NORMALIZED;
    target.format.floats =
        draw_attachment_parameter(GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE, &type) &&
        type == GL_FLOAT;
    return target;
}

bool has_reversed_depth() {
    // GL_DEPTH32F_STENCIL8 is core since 3.0 (ARB_depth_buffer_float).
    return gl::has_clip_control() &&
           (GLEW_VERSION_3_0 || glewIsSupported("GL_ARB_depth_buffer_float") == GL_TRUE);
}

RenderSettings supported_settings(const RenderSettings& settings) {
    RenderSettings supported = settings;
    if (!has_reversed_depth())
        supported.reversed_depth = RenderSettings::ReversedDepth::Off;
    if (supported.antialias > 1)
        supported.antialias = gl::supported_samples(supported.antialias);
    return supported;
}

std::unique_ptr<BackEnd> BackEnd::create(const Scene& scene, const RenderSettings& settings,
                                         const ProgramSet& programs,
                                         const std::vector<MaterialParams>& materials,
                                         Diagnostics& diag) {
    std::unique_ptr<BackEnd> made(new BackEnd());
    BackEnd& back = *made;
    back.scene_ = &scene;
    back.settings_ = settings;
    // What only shadows need, asked of the GL only by a scene that uses them:
    // two-sided wrapping counts.
    std::string lacking;
    for (const char* name : {"GL_EXT_stencil_wrap", "GL_VERSION_2_0"})
        if (glewIsSupported(name) != GL_TRUE)
            lacking += (lacking.empty() ? "" : ", ") + std::string(name);
    for (std::size_t l = 0; l < scene.lights.size() && !lacking.empty(); ++l)
        if (scene.lights[l].shadows) {
            diag.error(scene.file, "/lights/" + std::to_string(l) + "/shadows",
                       "shadow volumes need " + lacking + ", which this GL lacks");
            break;
        }
    warn_of_depth_range(scene, settings, diag);
    back.upload_meshes(diag);
    back.upload_textures(diag);
    if (back.needs_attenuation_texture())
        back.make_attenuation_texture(diag);
    back.make_swatches(materials);
    if (!back.compile_programs(programs, diag))
        return nullptr;
    GLuint id = 0;
    for (gl::Buffer* buffer : {&back.shadow_buffer_, &back.marker_buffer_}) {
        glGenBuffers(1, &id);
        *buffer = gl::Buffer(id);
    }
    const std::vector<glm::vec3>& triangles = light_volume_triangles();
    back.light_volume_buffer_ =
        gl::make_buffer(GL_ARRAY_BUFFER, triangles.data(), triangles.size() * sizeof(glm::vec3));
    back.stencil_query_ = gl::make_query();
    return made;
}

// The custom programs first: one that fails is the user's to fix, reported with its
// place, and the engine's are not worth compiling then. The engine's own programs
// are generated; one that fails is a bug, not bad input.
bool BackEnd::compile_programs(const ProgramSet& programs, Diagnostics& diag) {
    const std::vector<ProgramVariant>& variants = programs.variants();
    programs_.resize(variants.size());
    for (bool custom : {true, false}) {
        for (std::size_t i = 0; i < variants.size(); ++i) {
            const ProgramVariant& v = variants[i];
            if (v.file.empty() == custom)
                continue;
            const GLenum target = v.stage == ProgramVariant::Stage::Vertex
                                      ? GL_VERTEX_PROGRAM_ARB
                                      : GL_FRAGMENT_PROGRAM_ARB;
            gl::ProgramError error;
            const std::string file =
                custom ? v.file : "<engine " + v.name + " " + v.features + " program>";
            programs_[i] = {v, gl::compile_arb_program(target, v.source, file, &error)};
            if (programs_[i].program)
                continue;
            if (!custom)
                throw std::logic_error(error.to_string() + "\n" + v.source);
            diag.error(FileLocation{error.file, error.line, error.column}, error.driver_message,
                       error.listing());
        }
        if (!diag.empty())
            return false;
    }
    return true;
}

std::vector<ProgramReport> BackEnd::programs() const {
    std::vector<ProgramReport> out;
    for (const CompiledProgram& p : programs_) {
        if (!p.variant.reported)
            continue;
        const bool vertex = p.variant.stage == ProgramVariant::Stage::Vertex;
        out.push_back({p.variant.name, p.variant.features, vertex ? "vertex" : "fragment",
                       gl::native_instruction_count(
                           vertex ? GL_VERTEX_PROGRAM_ARB : GL_FRAGMENT_PROGRAM_ARB, p.program)});
    }
    return out;
}

void BackEnd::upload_meshes(Diagnostics& diag) {
    meshes_.clear();
    for (std::size_t m = 0; m < scene_->meshes.size(); ++m) {
        const Mesh& mesh = scene_->meshes[m];
        std::vector<GpuVertex> vertices;
        vertices.reserve(mesh.vertices.size());
        for (const Vertex& v : mesh.vertices) {
            glm::vec3 bitangent = v.tangent.w * glm::cross(v.normal, glm::vec3(v.tangent));
            vertices.push_back({{v.position.x, v.position.y, v.position.z},
                                {v.uv.x, v.uv.y},
                                {v.tangent.x, v.tangent.y, v.tangent.z},
                                {bitangent.x, bitangent.y, bitangent.z},
                                {v.normal.x, v.normal.y, v.normal.z}});
        }
        GpuMesh gpu;
        gpu.vertices =
            gl::make_buffer(GL_ARRAY_BUFFER, vertices.data(), vertices.size() * sizeof(GpuVertex));
        gpu.indices = gl::make_buffer(GL_ELEMENT_ARRAY_BUFFER, mesh.indices.data(),
                                      mesh.indices.size() * sizeof(std::uint32_t));
        if (mesh.has_colors())
            gpu.colors = gl::make_buffer(GL_ARRAY_BUFFER, mesh.colors.data(),
                                         mesh.colors.size() * sizeof(glm::vec3));
        if (GLenum e = gl::take_error(); e != GL_NO_ERROR)
            report_at(diag, mesh_source(*scene_, m),
                      "the GPU refused this mesh's buffers (GL error 0x" + gl::hex(e) + ")");
        meshes_.push_back(std::move(gpu));
    }
}

void BackEnd::bind_mesh(int mesh) {
    const GpuMesh& gpu = meshes_[static_cast<std::size_t>(mesh)];
    glBindBuffer(GL_ARRAY_BUFFER, gpu.vertices.id());
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.indices.id());
    const GLsizei stride = sizeof(GpuVertex);
    auto at = [](std::size_t offset) { return reinterpret_cast<const void*>(offset); };
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(3, GL_FLOAT, stride, at(offsetof(GpuVertex, position)));
    struct Array {
        int set, size;
        std::size_t offset;
    };
    const Array arrays[] = {{binding::texcoord_uv, 2, offsetof(GpuVertex, uv)},
                            {binding::texcoord_tangent, 3, offsetof(GpuVertex, tangent)},
                            {binding::texcoord_bitangent, 3, offsetof(GpuVertex, bitangent)},
                            {binding::texcoord_normal, 3, offsetof(GpuVertex, normal)}};
    for (const Array& a : arrays) {
        glClientActiveTexture(GL_TEXTURE0 + a.set);
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoordPointer(a.size, GL_FLOAT, stride, at(a.offset));
    }
    // Read only by the vertex-colors programs, which only such a mesh's draws bind.
    glClientActiveTexture(GL_TEXTURE0 + binding::texcoord_color);
    if (gpu.colors.id() != 0) {
        glBindBuffer(GL_ARRAY_BUFFER, gpu.colors.id());
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoordPointer(3, GL_FLOAT, sizeof(glm::vec3), at(0));
        glBindBuffer(GL_ARRAY_BUFFER, gpu.vertices.id());
    } else {
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    }
    glClientActiveTexture(GL_TEXTURE0);
}

int texture_side_limit(int max_texture_size) {
    GLint device_max = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &device_max);
    return max_texture_size > 0 ? std::min<int>(max_texture_size, device_max) : int(device_max);
}

namespace {

// 8-bit texels as 16-bit ones, the same values; sRGB color decoded to linear here
// (as GL_SRGB8_ALPHA8 decodes before filtering), its alpha kept linear.
std::vector<std::uint16_t> widened_texels(const std::vector<std::uint8_t>& rgba, bool srgb) {
    std::uint16_t decoded[256];
    for (int v = 0; v < 256; ++v)
        decoded[v] = static_cast<std::uint16_t>(
            std::lround((srgb ? srgb_to_linear(v / 255.0) : v / 255.0) * 65535.0));
    std::vector<std::uint16_t> wide(rgba.size());
    for (std::size_t i = 0; i < rgba.size(); ++i)
        wide[i] = i % 4 == 3 ? static_cast<std::uint16_t>(rgba[i] * 257) : decoded[rgba[i]];
    return wide;
}

} // namespace

void BackEnd::upload_textures(Diagnostics& diag) {
    textures_.clear();
    // Limits of the device: a texture beyond GL_MAX_TEXTURE_SIZE is not stored at
    // all (it samples black); downscaled, it still shows, and the user is told.
    const int max_side = texture_side_limit(settings_.max_texture_size);
    for (const Texture& t : scene_->textures) {
        GLuint id = 0;
        glGenTextures(1, &id);
        gl::Texture texture(id);
        glBindTexture(GL_TEXTURE_2D, id);
        Image fitted;
        if (t.image.width > max_side || t.image.height > max_side) {
            fitted = downscaled_to_fit(t.image, max_side);
            diag.warning(t.path, "",
                         std::to_string(t.image.width) + "x" + std::to_string(t.image.height) +
                             " is larger than this GPU's largest texture (" +
                             std::to_string(max_side) + "); downscaled to " +
                             std::to_string(fitted.width) + "x" + std::to_string(fitted.height));
        }
        const Image& image = fitted.empty() ? t.image : fitted;
        if (image.empty()) {
            const std::uint8_t white[4] = {255, 255, 255, 255};
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, white);
        } else {
            // Image rows run top-down; GL's t = 0 is the bottom row, where OBJ's v = 0 is.
            std::vector<std::uint8_t> flipped(image.rgba.size());
            std::size_t row = static_cast<std::size_t>(image.width) * 4;
            for (int y = 0; y < image.height; ++y)
                std::copy_n(image.rgba.begin() + y * row, row,
                            flipped.begin() + (image.height - 1 - y) * row);
            glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
            if (settings_.quality == Quality::Precise) {
                // 16 bits a channel: llvmpipe filters 8-bit texels in 8-bit fixed
                // point (weights and result rounded to 1/256), which cost the
                // precise tier 3.7 dB on the tutorial scene (docs/quality.md).
                const std::vector<std::uint16_t> wide = widened_texels(flipped, t.srgb);
                glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16, image.width, image.height, 0, GL_RGBA,
                             GL_UNSIGNED_SHORT, wide.data());
            } else {
                // sRGB color data is decoded by the texture unit, before filtering,
                // so texels are blended (and mipmaps averaged) in linear.
                const GLint format = t.srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
                glTexImage2D(GL_TEXTURE_2D, 0, format, image.width, image.height, 0, GL_RGBA,
                             GL_UNSIGNED_BYTE, flipped.data());
            }
            if (samples_mipmaps(settings_))
                glGenerateMipmap(GL_TEXTURE_2D);
        }
        const GLint min_filter = image.empty()                ? GL_NEAREST
                                 : samples_mipmaps(settings_) ? GL_LINEAR_MIPMAP_LINEAR
                                                              : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, min_filter);
        min_filters_.push_back(min_filter);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        const GLint wrap = t.clamp ? GL_CLAMP_TO_EDGE : GL_REPEAT;
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
        if (GLenum e = gl::take_error(); e != GL_NO_ERROR)
            report_at(diag, texture_source(t),
                      "the GPU refused this texture (GL error 0x" + gl::hex(e) + ")");
        textures_.push_back(std::move(texture));
    }
    glBindTexture(GL_TEXTURE_2D, 0);
}

// Texel centers hold clamp(1 - (d/r)^2, 0, 1) exactly, except the outermost
// shell, which is zero: lookups beyond the radius clamp to the edge and so
// give exactly no light there.
void BackEnd::make_attenuation_texture(Diagnostics& diag) {
    int n = attenuation_texture_size(settings_);
    // Limits of the device: GL requires 3D textures of 256 per side, but check.
    GLint device_max = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &device_max);
    if (n > device_max) {
        diag.warning(scene_->file, "/attenuation_size",
                     std::to_string(n) + " is larger than this GPU's largest 3D texture (" +
                         std::to_string(device_max) + "); using " + std::to_string(device_max));
        n = int(device_max);
    }
    std::vector<std::uint8_t> texels(static_cast<std::size_t>(n) * n * n);
    auto axis = [n](int i) { return 2.0 * (i + 0.5) / n - 1.0; };
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                bool border = x == 0 || y == 0 || z == 0 || x == n - 1 || y == n - 1 || z == n - 1;
                double d = std::sqrt(axis(x) * axis(x) + axis(y) * axis(y) + axis(z) * axis(z));
                double a = border ? 0.0 : lanterne::attenuation(d, 1.0);
                texels[(static_cast<std::size_t>(z) * n + y) * n + x] =
                    static_cast<std::uint8_t>(std::lround(a * 255.0));
            }
    GLuint id = 0;
    glGenTextures(1, &id);
    attenuation_ = gl::Texture(id);
    glBindTexture(GL_TEXTURE_3D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage3D(GL_TEXTURE_3D, 0, GL_LUMINANCE8, n, n, n, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE,
                 texels.data());
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_3D, 0);
    if (GLenum e = gl::take_error(); e != GL_NO_ERROR)
        diag.error(scene_->file, "/attenuation_size",
                   "the GPU refused the " + std::to_string(n) +
                       "^3 attenuation texture (GL error 0x" + gl::hex(e) + ")");
}

void BackEnd::make_swatches(const std::vector<MaterialParams>& materials) {
    make_swatch(glm::vec3(1.0f)); // a spot without an image
    for (const MaterialParams& m : materials)
        for (const UnitBinding& unit : m.units)
            if (unit.texture < 0)
                make_swatch(unit.swatch);
}

void BackEnd::make_swatch(glm::vec3 color) {
    const std::uint32_t key = swatch_key(color);
    if (swatches_.count(key))
        return;
    const std::uint8_t texel[4] = {std::uint8_t(key), std::uint8_t(key >> 8),
                                   std::uint8_t(key >> 16), 255};
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, texel);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
    swatches_.emplace(key, gl::Texture(id));
}

GLuint BackEnd::swatch(glm::vec3 color) const {
    return swatches_.at(swatch_key(color)).id();
}

bool BackEnd::needs_attenuation_texture() const {
    // Custom programs and the naive path sample it whatever the tier; the
    // fast and precise tiers' own programs compute attenuation instead.
    if (!computes_attenuation(settings_.quality) || !settings_.economy)
        return true;
    return std::any_of(scene_->materials.begin(), scene_->materials.end(),
                       [](const Material& m) { return m.has_program; });
}

} // namespace lanterne

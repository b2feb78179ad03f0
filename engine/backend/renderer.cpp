#include "frontend/frontend.h"

#include "backend/backend.h"
#include "frontend/plan.h"
#include "frontend/texture_filtering.h"
#include "gl/gl.h"
#include "scene/color.h"
#include "scene/state.h"
#include "shaders/bindings.h"
#include "shaders/programs.h"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <set>
#include <stdexcept>
#include <variant>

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

struct GpuMesh {
    gl::Buffer vertices;
    gl::Buffer indices;
};

glm::vec4 constant_of(const Slot& slot, glm::vec3 fallback) {
    return glm::vec4(slot.kind == Slot::Kind::Constant ? slot.constant : fallback, 1.0f);
}

void set_rows(GLenum target, int first_slot, const glm::dmat4& m, int rows) {
    for (int r = 0; r < rows; ++r)
        glProgramEnvParameter4fARB(target, static_cast<GLuint>(first_slot + r), float(m[0][r]),
                                   float(m[1][r]), float(m[2][r]), float(m[3][r]));
}

// llvmpipe (Mesa 22.3) over-counts a GL_SAMPLES_PASSED query begun while earlier
// draws are still binned (seen: 7806 samples in a 48x45 scissor). Finishing the
// queued work first makes the count exact; it is only paid when counting.
void begin_sample_count(const gl::Query& query) {
    glFinish();
    glBeginQuery(GL_SAMPLES_PASSED, query.id());
}

void load_matrix(GLenum mode, const glm::dmat4& m) {
    glm::mat4 f(m);
    glMatrixMode(mode);
    glLoadMatrixf(glm::value_ptr(f));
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
         std::max({texcoord_normal, interpolant_halfway, interpolant_spot}) + 1},
    };
    for (const Limit& l : limits)
        if (l.value < l.needed)
            missing.push_back(std::string(l.name) + " is " + std::to_string(l.value) + ", needs " +
                              std::to_string(l.needed));
    gl::take_error();
    return missing;
}

struct Renderer::Impl {
    const Scene* scene = nullptr;
    RenderSettings settings;
    gl::RenderTarget accumulation; // precise tier
    std::vector<GpuMesh> meshes;
    std::vector<gl::Texture> textures;             // parallel to scene->textures
    std::vector<GLint> min_filters;                // each texture's, as last set
    TexelDensity texel_density;                    // which draws need mipmaps
    std::map<std::uint32_t, gl::Texture> swatches; // 1x1 textures for custom programs
    gl::Texture attenuation;
    CullData cull;
    // Fragment counting: one query per light for the shaded fragments, one for the useful.
    std::vector<gl::Query> shaded_queries, useful_queries;
    gl::Query stencil_query; // shadow volumes' fragments, when counting

    gl::ArbProgram light_vertex, ambient_vertex, marker_vertex, marker_fragment;
    std::map<LightType, gl::ArbProgram> useful_fragments; // built when first counted
    gl::ArbProgram resolve_vertex, resolve_fragment;
    gl::ArbProgram resolve_fragment_keeping_non_finite;     // into a float destination
    std::map<SurfaceView, gl::ArbProgram> surface_vertices; // built when first shown
    std::map<LightFeatures, gl::ArbProgram> light_fragments;
    std::map<AmbientFeatures, gl::ArbProgram> ambient_fragments;
    struct Custom {
        gl::ArbProgram vertex, fragment;
    };
    std::map<int, Custom> custom; // by material
    gl::Buffer marker_buffer;
    gl::ArbProgram shadow_vertex, directional_shadow_vertex;
    // The light vertex programs of spots and directional lights, built on first use
    // (light_vertex is the point lights').
    gl::ArbProgram spot_vertex, directional_vertex;
    gl::Buffer shadow_buffer;       // the frame's shadow volumes, streamed once a frame
    gl::Buffer light_volume_buffer; // light_volume_triangles(), made on first use

    void upload_meshes(Diagnostics& diag);
    void upload_textures(Diagnostics& diag);
    void make_attenuation_texture(Diagnostics& diag);
    GLuint swatch(glm::vec3 color);
    GLuint texture_or_swatch(const Slot& slot, glm::vec3 fallback);
    const gl::ArbProgram& engine_program(GLenum target, const std::string& name,
                                         const std::string& source, gl::ArbProgram& slot);
    const gl::ArbProgram& light_fragment(const LightFeatures& f);
    const gl::ArbProgram& light_vertex_for(LightType type);
    // The shadow volumes' vertex program for a light of `type`.
    const gl::ArbProgram& shadow_vertex_for(LightType type);
    const gl::ArbProgram& ambient_fragment(const AmbientFeatures& f);
    bool needs_attenuation_texture() const;

    // `surface`: Lit for the lighting; otherwise the debug view in place of the
    // ambient pass, and no light pass.
    FrameStats draw(const FramePlan& plan, SurfaceView surface = SurfaceView::Lit);
    void count_useful_fragments(const FramePlan& plan, FrameStats& stats);
    // The useful fragments of the light whose parameters are set: every visible surface
    // it lights (see count_useful_fragments), counted into `query`, through the
    // stencil and scissor tests as they are set.
    void draw_useful(const FramePlan& plan, const gl::Query& query, LightType type);
    // A spot's projected image on its unit (white when it has none); nothing for others.
    void bind_spot_image(const LightState& light);
    // The pass's shadow volumes into the stencil's count bits, inside the bound scissor,
    // cleared before: afterwards a count of 0 marks the pixels the light reaches.
    void draw_shadow_volumes(const FramePlan& plan, const LightPass& pass, LightStats& stats);
    // Sets the stencil's inside bit where the visible surface lies within the pass's
    // light volume, inside the bound scissor (cleared before).
    void draw_light_volume(const FramePlan& plan, const LightPass& pass);
    void bind_mesh(int mesh);
    void bind_material_textures(const Material& m, TextureBinding policy);
    // Trilinear for a draw whose textures may be minified, else bilinear.
    void set_min_filters(const Material& m, bool minified);
    void set_object_params(const FramePlan& plan, int object);
    // Over the finished frame, in the bound framebuffer: only with the toggles on.
    void draw_debug(const FramePlan& plan, const FrameView& view, const RenderToggles& toggles);
    void draw_markers(const FramePlan& plan, const FrameView& view);
    void draw_scissors(const FramePlan& plan, const FrameView& view);
    // `float_destination`: NaN and Inf come through (see resolve_fragment_program).
    void resolve(const gl::RenderTarget& sum, bool float_destination);
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;
const Scene& Renderer::scene() const {
    return *impl_->scene;
}
const RenderSettings& Renderer::settings() const {
    return impl_->settings;
}

std::unique_ptr<Renderer> Renderer::create(const Scene& scene, Diagnostics& diag) {
    return create(scene, settings_of(scene), diag);
}

std::unique_ptr<Renderer> Renderer::create(const Scene& scene, const RenderSettings& settings,
                                           Diagnostics& diag) {
    std::unique_ptr<Renderer> renderer(new Renderer());
    Impl& r = *renderer->impl_;
    r.scene = &scene;
    r.settings = settings;
    // What only shadows and light volumes need, asked of the GL only by a scene that
    // uses them: caps at infinity kept by depth clamping, two-sided wrapping counts.
    const bool depth_clamp = glewIsSupported("GL_ARB_depth_clamp") == GL_TRUE;
    std::string lacking = depth_clamp ? "" : "GL_ARB_depth_clamp";
    for (const char* name : {"GL_EXT_stencil_wrap", "GL_VERSION_2_0"})
        if (glewIsSupported(name) != GL_TRUE)
            lacking += (lacking.empty() ? "" : ", ") + std::string(name);
    for (std::size_t l = 0; l < scene.lights.size() && !lacking.empty(); ++l)
        if (scene.lights[l].shadows) {
            diag.error(scene.file, "/lights/" + std::to_string(l) + "/shadows",
                       "shadow volumes need " + lacking + ", which this GL lacks");
            break;
        }
    if (!depth_clamp)
        r.settings.light_volumes = RenderSettings::LightVolumes::Off; // the scissor alone
    r.upload_meshes(diag);
    r.upload_textures(diag);
    if (r.needs_attenuation_texture())
        r.make_attenuation_texture(diag);
    r.cull = build_cull_data(scene);
    r.texel_density = texel_density(scene, r.cull);

    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        if (!m.has_program)
            continue;
        Impl::Custom c;
        gl::ProgramError error;
        c.vertex = gl::compile_arb_program(GL_VERTEX_PROGRAM_ARB, m.program.vertex_source,
                                           m.program.vertex_path, &error);
        if (!c.vertex)
            diag.error(FileLocation{error.file, error.line, error.column}, error.detail());
        c.fragment = gl::compile_arb_program(GL_FRAGMENT_PROGRAM_ARB, m.program.fragment_source,
                                             m.program.fragment_path, &error);
        if (!c.fragment)
            diag.error(FileLocation{error.file, error.line, error.column}, error.detail());
        r.custom[static_cast<int>(i)] = std::move(c);
    }
    if (!diag.empty())
        return nullptr;

    // Build the variants the scene needs with every part on, so the report lists
    // them and the first frame does not pay for compiling.
    RenderToggles all;
    std::set<LightType> types = {LightType::Point};
    for (const Light& light : scene.lights)
        types.insert(light.type);
    for (const Material& m : scene.materials) {
        for (LightType type : types)
            if (!m.has_program) {
                LightFeatures f = light_features(m, all, settings);
                f.light = type;
                f.attenuation = type != LightType::Directional;
                r.light_fragment(f);
            }
        r.ambient_fragment(ambient_features(m, all, settings));
    }
    for (LightType type : types)
        r.light_vertex_for(type);
    for (const Light& light : scene.lights)
        if (light.shadows)
            r.shadow_vertex_for(light.type);
    r.engine_program(GL_VERTEX_PROGRAM_ARB, "light vertex",
                     light_vertex_program(r.settings.quality), r.light_vertex);
    r.engine_program(GL_VERTEX_PROGRAM_ARB, "ambient vertex", ambient_vertex_program(),
                     r.ambient_vertex);
    return renderer;
}

void Renderer::Impl::upload_meshes(Diagnostics& diag) {
    meshes.clear();
    for (std::size_t m = 0; m < scene->meshes.size(); ++m) {
        const Mesh& mesh = scene->meshes[m];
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
        if (GLenum e = gl::take_error(); e != GL_NO_ERROR)
            report_at(diag, mesh_source(*scene, m),
                      "the GPU refused this mesh's buffers (GL error 0x" + gl::hex(e) + ")");
        meshes.push_back(std::move(gpu));
    }
}

void Renderer::Impl::upload_textures(Diagnostics& diag) {
    textures.clear();
    // Limits of the device: a texture beyond GL_MAX_TEXTURE_SIZE is not stored at
    // all (it samples black); downscaled, it still shows, and the user is told.
    GLint device_max = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &device_max);
    const int max_side = settings.max_texture_size > 0
                             ? std::min<int>(settings.max_texture_size, device_max)
                             : int(device_max);
    for (const Texture& t : scene->textures) {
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
            // sRGB color data is decoded by the texture unit, before filtering,
            // so texels are blended (and mipmaps averaged) in linear.
            const GLint format = t.srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
            glTexImage2D(GL_TEXTURE_2D, 0, format, image.width, image.height, 0, GL_RGBA,
                         GL_UNSIGNED_BYTE, flipped.data());
            if (settings.mipmaps)
                glGenerateMipmap(GL_TEXTURE_2D);
        }
        const GLint min_filter = image.empty()      ? GL_NEAREST
                                 : settings.mipmaps ? GL_LINEAR_MIPMAP_LINEAR
                                                    : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, min_filter);
        min_filters.push_back(min_filter);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        const GLint wrap = t.clamp ? GL_CLAMP_TO_EDGE : GL_REPEAT;
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
        if (GLenum e = gl::take_error(); e != GL_NO_ERROR)
            report_at(diag, texture_source(t),
                      "the GPU refused this texture (GL error 0x" + gl::hex(e) + ")");
        textures.push_back(std::move(texture));
    }
    glBindTexture(GL_TEXTURE_2D, 0);
}

// Texel centers hold clamp(1 - (d/r)^2, 0, 1) exactly, except the outermost
// shell, which is zero: lookups beyond the radius clamp to the edge and so
// give exactly no light there.
void Renderer::Impl::make_attenuation_texture(Diagnostics& diag) {
    int n = attenuation_texture_size(settings);
    // Limits of the device: GL requires 3D textures of 256 per side, but check.
    GLint device_max = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &device_max);
    if (n > device_max) {
        diag.warning(scene->file, "/attenuation_size",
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
    attenuation = gl::Texture(id);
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
        diag.error(scene->file, "/attenuation_size",
                   "the GPU refused the " + std::to_string(n) +
                       "^3 attenuation texture (GL error 0x" + gl::hex(e) + ")");
}

GLuint Renderer::Impl::swatch(glm::vec3 color) {
    auto byte = [](float v) {
        return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
    };
    std::uint32_t key = byte(color.r) | byte(color.g) << 8 | byte(color.b) << 16;
    auto found = swatches.find(key);
    if (found != swatches.end())
        return found->second.id();
    const std::uint8_t texel[4] = {std::uint8_t(key), std::uint8_t(key >> 8),
                                   std::uint8_t(key >> 16), 255};
    // Made on first use, mid-way through binding a material: on a unit of its own,
    // so it leaves the units already bound alone.
    GLint active = GL_TEXTURE0;
    glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
    glActiveTexture(GL_TEXTURE0 + binding::unit_scratch);
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, texel);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
    glActiveTexture(static_cast<GLenum>(active));
    swatches.emplace(key, gl::Texture(id));
    return id;
}

GLuint Renderer::Impl::texture_or_swatch(const Slot& slot, glm::vec3 fallback) {
    if (slot.is_texture())
        return textures[static_cast<std::size_t>(slot.texture)].id();
    return swatch(slot.kind == Slot::Kind::Constant ? slot.constant : fallback);
}

const gl::ArbProgram& Renderer::Impl::engine_program(GLenum target, const std::string& name,
                                                     const std::string& source,
                                                     gl::ArbProgram& slot) {
    if (!slot) {
        gl::ProgramError error;
        slot = gl::compile_arb_program(target, source, "<engine " + name + " program>", &error);
        // The engine's own programs are generated; one that fails is a bug, not bad input.
        if (!slot)
            throw std::logic_error(error.to_string() + "\n" + source);
    }
    return slot;
}

const gl::ArbProgram& Renderer::Impl::light_fragment(const LightFeatures& f) {
    return engine_program(GL_FRAGMENT_PROGRAM_ARB, f.describe(), light_fragment_program(f),
                          light_fragments[f]);
}

const gl::ArbProgram& Renderer::Impl::light_vertex_for(LightType type) {
    switch (type) {
    case LightType::Spot:
        return engine_program(GL_VERTEX_PROGRAM_ARB, "spot light vertex",
                              light_vertex_program(settings.quality, type), spot_vertex);
    case LightType::Directional:
        return engine_program(GL_VERTEX_PROGRAM_ARB, "directional light vertex",
                              light_vertex_program(settings.quality, type), directional_vertex);
    case LightType::Point:
        break;
    }
    return light_vertex;
}

const gl::ArbProgram& Renderer::Impl::shadow_vertex_for(LightType type) {
    if (type == LightType::Directional)
        return engine_program(GL_VERTEX_PROGRAM_ARB, "directional shadow volume vertex",
                              shadow_volume_vertex_program(true), directional_shadow_vertex);
    return engine_program(GL_VERTEX_PROGRAM_ARB, "shadow volume vertex",
                          shadow_volume_vertex_program(), shadow_vertex);
}

const gl::ArbProgram& Renderer::Impl::ambient_fragment(const AmbientFeatures& f) {
    return engine_program(GL_FRAGMENT_PROGRAM_ARB, f.describe(), ambient_fragment_program(f),
                          ambient_fragments[f]);
}

bool Renderer::Impl::needs_attenuation_texture() const {
    // Custom programs and the naive path sample it whatever the tier; the
    // precise tier's own programs compute attenuation instead.
    if (settings.quality != Quality::Precise || !settings.economy)
        return true;
    return std::any_of(scene->materials.begin(), scene->materials.end(),
                       [](const Material& m) { return m.has_program; });
}

// ---- back end: bind and draw ----

void Renderer::Impl::bind_mesh(int mesh) {
    const GpuMesh& gpu = meshes[static_cast<std::size_t>(mesh)];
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
    glClientActiveTexture(GL_TEXTURE0);
}

void Renderer::Impl::bind_material_textures(const Material& m, TextureBinding policy) {
    auto bind = [](int unit, GLenum target, GLuint id) {
        glActiveTexture(GL_TEXTURE0 + unit);
        glBindTexture(target, id);
    };
    if (policy == TextureBinding::EveryUnit) {
        // Absent slots: the neutral swatches of TextureBinding (plan.h).
        float neutral_height = m.parallax_scale != 0.0f
                                   ? std::clamp(-m.parallax_bias / m.parallax_scale, 0.0f, 1.0f)
                                   : 0.0f;
        bind(binding::unit_normal, GL_TEXTURE_2D, texture_or_swatch(m.normal, {0.5f, 0.5f, 1.0f}));
        bind(binding::unit_diffuse, GL_TEXTURE_2D, texture_or_swatch(m.diffuse, glm::vec3(1.0f)));
        bind(binding::unit_height, GL_TEXTURE_2D,
             texture_or_swatch(m.height, glm::vec3(neutral_height)));
        bind(binding::unit_gloss, GL_TEXTURE_2D, texture_or_swatch(m.gloss, glm::vec3(0.0f)));
        bind(binding::unit_emissive, GL_TEXTURE_2D, texture_or_swatch(m.emissive, glm::vec3(0.0f)));
    } else {
        auto bind_slot = [&](int unit, const Slot& slot) {
            if (slot.is_texture())
                bind(unit, GL_TEXTURE_2D, textures[static_cast<std::size_t>(slot.texture)].id());
        };
        bind_slot(binding::unit_normal, m.normal);
        bind_slot(binding::unit_diffuse, m.diffuse);
        bind_slot(binding::unit_height, m.height);
        bind_slot(binding::unit_gloss, m.gloss);
        bind_slot(binding::unit_emissive, m.emissive);
    }
    bind(binding::unit_attenuation, GL_TEXTURE_3D, attenuation.id());
    glActiveTexture(GL_TEXTURE0);
}

void Renderer::Impl::set_min_filters(const Material& m, bool minified) {
    if (!settings.mipmaps)
        return;
    const GLint wanted = minified ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR;
    bool changed = false;
    for (const Slot* slot : {&m.diffuse, &m.normal, &m.height, &m.gloss, &m.emissive}) {
        if (!slot->is_texture())
            continue;
        GLint& filter = min_filters[static_cast<std::size_t>(slot->texture)];
        if (filter == GL_NEAREST || filter == wanted)
            continue; // a 1x1 stand-in, or already so
        // On the scratch unit, so the units the draw binds are left alone.
        glActiveTexture(GL_TEXTURE0 + binding::unit_scratch);
        glBindTexture(GL_TEXTURE_2D, textures[static_cast<std::size_t>(slot->texture)].id());
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, wanted);
        filter = wanted;
        changed = true;
    }
    if (changed) {
        glBindTexture(GL_TEXTURE_2D, 0);
        glActiveTexture(GL_TEXTURE0);
    }
}

namespace {

// `m` divided by its largest absolute element: only directions are read from
// it, and a scale of 1e-30 would otherwise square to nothing in float (and its
// inverse transpose overflow).
glm::dmat4 unit_scaled(const glm::dmat4& m) {
    double largest = 0.0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            largest = std::max(largest, std::abs(m[c][r]));
    return largest > 0.0 && std::isfinite(largest) ? m / largest : m;
}

float sign_of(float v) {
    return v < 0.0f ? -1.0f : 1.0f;
}

// The stencil of a light pass that marks (shadows, a light volume): shadow volumes
// count in the low bits, modulo 128 (a write mask keeps them off the top bit), and the
// light volume sets the top bit where the surface is inside the light's sphere.
constexpr GLuint kShadowCountBits = 0x7F;
constexpr GLuint kInsideLightBit = 0x80;

} // namespace

void Renderer::Impl::set_object_params(const FramePlan& plan, int object_index) {
    const Object& object = scene->objects[static_cast<std::size_t>(object_index)];
    const glm::dmat4& model = plan.models[static_cast<std::size_t>(object_index)];
    // Far from the origin: the object's translation relative to the eye,
    // subtracted in double, so float keeps its precision where the camera is.
    glm::dmat4 relative = model;
    relative[3] = glm::dvec4(glm::dvec3(model[3]) - plan.eye, 1.0);
    set_rows(GL_VERTEX_PROGRAM_ARB, binding::vp_model_row, relative, 3);
    set_rows(GL_VERTEX_PROGRAM_ARB, binding::vp_direction_row, unit_scaled(model), 3);
    set_rows(GL_VERTEX_PROGRAM_ARB, binding::vp_normal_row,
             unit_scaled(glm::dmat4(glm::inverseTranspose(glm::dmat3(model)))), 3);
    glProgramEnvParameter4fARB(GL_VERTEX_PROGRAM_ARB, binding::vp_uv_scale, object.uv_scale.x,
                               object.uv_scale.y, sign_of(object.uv_scale.x),
                               sign_of(object.uv_scale.y));
    load_matrix(GL_MODELVIEW, plan.view * model);
}

// The light's camera-relative position (a directional light's direction toward it)
// and 0.5 / radius, and a spot's projection, as the light vertex programs read them.
static void set_light_params(const FramePlan& plan, const LightState& light) {
    const glm::dvec3 p =
        light.type == LightType::Directional ? -light.direction : light.position - plan.eye;
    glProgramEnvParameter4fARB(GL_VERTEX_PROGRAM_ARB, binding::vp_light, float(p.x), float(p.y),
                               float(p.z), float(0.5 / light.radius));
    if (light.type != LightType::Spot)
        return;
    // View coordinates (x, y, z) to (s, t, r, q): q the depth -z, s and t the image's
    // [0, 1] times q, r = depth / radius; composed in double from camera-relative.
    glm::dmat4 to_image(0.0);
    to_image[0][0] = 0.5 / light.tan_half_x;
    to_image[1][1] = 0.5 / light.tan_half_y;
    to_image[2] = glm::dvec4(-0.5, -0.5, -1.0 / light.radius, -1.0);
    const glm::dmat4 m = to_image * spot_view(light) * glm::translate(glm::dmat4(1.0), plan.eye);
    set_rows(GL_VERTEX_PROGRAM_ARB, binding::vp_spot_row, m, 4);
}

// `exposure`: 2^exposure_ev, applied to the constant emissive color here (the
// light colors and the ambient color are exposed where they are set).
static void set_material_params(const Material& m, float exposure) {
    auto local = [](int slot, glm::vec4 v) {
        glProgramLocalParameter4fARB(GL_FRAGMENT_PROGRAM_ARB, static_cast<GLuint>(slot), v.x, v.y,
                                     v.z, v.w);
    };
    local(binding::fp_material, {m.specular_power, m.parallax_scale, m.parallax_bias, 0.0f});
    local(binding::fp_diffuse, constant_of(m.diffuse, glm::vec3(1.0f)));
    local(binding::fp_gloss, constant_of(m.gloss, glm::vec3(0.0f)));
    local(binding::fp_emissive,
          constant_of(m.emissive, glm::vec3(0.0f)) * glm::vec4(glm::vec3(exposure), 1.0f));
    glm::vec3 normal =
        m.normal.kind == Slot::Kind::Constant && glm::length(m.normal.constant) > 0.0f
            ? glm::normalize(m.normal.constant)
            : glm::vec3(0.0f, 0.0f, 1.0f);
    local(binding::fp_normal, glm::vec4(normal, 0.0f));
    local(binding::fp_height, constant_of(m.height, glm::vec3(0.0f)));
}

FrameStats Renderer::Impl::draw(const FramePlan& plan, SurfaceView surface) {
    FrameStats stats;
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    // LEQUAL: of coplanar surfaces at equal depth the last drawn shows (a decal
    // listed after the floor it lies on), and the light passes light that one.
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_BLEND);
    glDisable(GL_STENCIL_TEST);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClearDepth(1.0);
    glClearStencil(0);
    glStencilMask(0xFF);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    load_matrix(GL_PROJECTION, plan.projection);

    glEnable(GL_VERTEX_PROGRAM_ARB);
    glEnable(GL_FRAGMENT_PROGRAM_ARB);
    // Exposure: everything is linear and the equation is a sum of products with
    // the light colors, the ambient color or the emissive color, so scaling those
    // by 2^ev scales the result exactly, with no instruction in the programs.
    const float exposure = float(exposure_scale(scene->color.exposure_ev));
    const glm::vec3 ambient = scene->ambient * exposure;
    glProgramEnvParameter4fARB(GL_FRAGMENT_PROGRAM_ARB, binding::fp_ambient, ambient.r, ambient.g,
                               ambient.b, 1.0f);
    glProgramEnvParameter4fARB(GL_FRAGMENT_PROGRAM_ARB, binding::fp_exposure, exposure, exposure,
                               exposure, 1.0f);

    // One draw call for a list of index ranges of the bound mesh.
    std::vector<GLsizei> counts;
    std::vector<const void*> offsets;
    auto submit = [&](const std::vector<IndexRange>& ranges) {
        counts.clear();
        offsets.clear();
        std::uint64_t indices = 0;
        for (const IndexRange& r : ranges) {
            counts.push_back(static_cast<GLsizei>(r.count));
            offsets.push_back(
                reinterpret_cast<const void*>(std::size_t(r.first) * sizeof(std::uint32_t)));
            indices += r.count;
        }
        glMultiDrawElements(GL_TRIANGLES, counts.data(), GL_UNSIGNED_INT, offsets.data(),
                            static_cast<GLsizei>(ranges.size()));
        stats.draws += 1;
        stats.triangles += indices / 3;
        return indices / 3;
    };

    // Ambient pass: lays depth for every light pass.
    const bool lit = surface == SurfaceView::Lit;
    if (lit) {
        glBindProgramARB(GL_VERTEX_PROGRAM_ARB, ambient_vertex.id());
    } else {
        engine_program(GL_VERTEX_PROGRAM_ARB, std::string(surface_view_name(surface)) + " view",
                       surface_view_vertex_program(surface), surface_vertices[surface]);
        engine_program(GL_FRAGMENT_PROGRAM_ARB, "marker fragment", marker_fragment_program(),
                       marker_fragment);
        glBindProgramARB(GL_VERTEX_PROGRAM_ARB, surface_vertices[surface].id());
        glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB, marker_fragment.id());
    }
    std::vector<IndexRange> whole(1);
    for (const AmbientDraw& d : plan.ambient) {
        const Object& object = scene->objects[static_cast<std::size_t>(d.object)];
        const Material& m = scene->materials[static_cast<std::size_t>(d.material)];
        if (lit) {
            glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB, ambient_fragment(d.features).id());
            set_material_params(m, exposure);
            set_min_filters(m, d.minified);
            bind_material_textures(m, d.textures);
        }
        set_object_params(plan, d.object);
        glFrontFace(d.mirrored ? GL_CW : GL_CCW);
        bind_mesh(object.mesh);
        whole[0] = d.range;
        submit(whole);
    }
    stats.passes = 1;
    const bool counting = plan.count_fragments;
    if (counting && shaded_queries.size() < plan.lights.size()) {
        shaded_queries.resize(plan.lights.size());
        useful_queries.resize(plan.lights.size());
        for (std::size_t i = 0; i < plan.lights.size(); ++i) {
            shaded_queries[i] = gl::make_query();
            useful_queries[i] = gl::make_query();
        }
    }

    // Light passes: additive, testing against the depth laid above.
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
    glDepthMask(GL_FALSE);
    glDepthFunc(GL_LEQUAL);
    glEnable(GL_SCISSOR_TEST);
    // Coplanar duplicates (a duplicated object, faces repeated in a mesh, a
    // decal) all pass LEQUAL at the depth laid above, and each would add the
    // light again. The stencil lets the first fragment per pixel through: pass
    // k marks what it shades with k, so a clear is needed only every 255 passes.
    glEnable(GL_STENCIL_TEST);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    int stencil_pass = 0;
    if (lit && !plan.shadow_vertices.empty()) {
        if (!shadow_buffer) {
            GLuint id = 0;
            glGenBuffers(1, &id);
            shadow_buffer = gl::Buffer(id);
        }
        glBindBuffer(GL_ARRAY_BUFFER, shadow_buffer.id());
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(plan.shadow_vertices.size() * sizeof(glm::vec4)),
                     plan.shadow_vertices.data(), GL_STREAM_DRAW);
    }
    for (std::size_t l = 0; lit && l < plan.lights.size(); ++l) {
        const LightPass& pass = plan.lights[l];
        LightStats light_stats;
        light_stats.name = scene->lights[static_cast<std::size_t>(pass.light)].name;
        light_stats.skip = pass.skip;
        light_stats.skipped = skip_reason_text(pass.skip);
        light_stats.scissor[0] = pass.scissor.x;
        light_stats.scissor[1] = pass.scissor.y;
        light_stats.scissor[2] = pass.scissor.width;
        light_stats.scissor[3] = pass.scissor.height;
        if (pass.skip != SkipReason::None) {
            stats.lights.push_back(light_stats);
            continue;
        }
        glScissor(pass.scissor.x, pass.scissor.y, pass.scissor.width, pass.scissor.height);
        const LightState& light = pass.state;
        glm::dvec3 color = light.color * light.intensity * double(exposure);
        set_light_params(plan, light);
        const gl::ArbProgram& vertex_program = light_vertex_for(light.type);
        bind_spot_image(light);
        glProgramEnvParameter4fARB(GL_FRAGMENT_PROGRAM_ARB, binding::fp_light_color, float(color.r),
                                   float(color.g), float(color.b), 1.0f);
        glColor4f(float(color.r), float(color.g), float(color.b), 1.0f);
        if (pass.shadows || pass.light_volume) {
            glStencilMask(0xFF);
            // Counting: the useful fragments of a shadowed light are counted over the
            // whole screen, as every other light's are, so its shadow is counted there
            // too; a scissor too tight then shows as useful fragments left unshaded.
            const bool whole_screen = counting && pass.shadows;
            if (whole_screen)
                glDisable(GL_SCISSOR_TEST);
            glClear(GL_STENCIL_BUFFER_BIT); // inside the scissor
            if (pass.shadows)
                draw_shadow_volumes(plan, pass, light_stats);
            if (whole_screen) {
                // Useful: lit and unshadowed, whatever the light volume says.
                glStencilFunc(GL_EQUAL, 0, kShadowCountBits);
                glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
                draw_useful(plan, useful_queries[l], light.type);
                glEnable(GL_SCISSOR_TEST);
            }
            if (pass.light_volume)
                draw_light_volume(plan, pass);
            light_stats.light_volume = pass.light_volume;
            // No shadow counted and, with a light volume, inside it; the first fragment
            // per pixel only (see the duplicate guard below): it adds 1, which fails.
            glStencilFunc(GL_EQUAL, pass.light_volume ? GLint(kInsideLightBit) : 0, 0xFF);
            glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
            // The marks left are counts, not pass numbers: the next pass that
            // guards by pass number starts from a cleared stencil.
            stencil_pass = 0;
        } else {
            stencil_pass = stencil_pass % 255 + 1;
            if (stencil_pass == 1 && l > 0) {
                // The whole screen: later passes reuse every mark value, anywhere.
                glDisable(GL_SCISSOR_TEST);
                glClear(GL_STENCIL_BUFFER_BIT);
                glEnable(GL_SCISSOR_TEST);
            }
            glStencilFunc(GL_NOTEQUAL, stencil_pass, 0xFF);
            glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
        }
        if (counting)
            begin_sample_count(shaded_queries[l]);
        const int draws_before = stats.draws;
        const std::uint64_t triangles_before = stats.triangles;
        for (const Interaction& in : pass.interactions) {
            const Object& object = scene->objects[static_cast<std::size_t>(in.object)];
            const Material& m = scene->materials[static_cast<std::size_t>(in.material)];
            if (const auto* own = std::get_if<CustomLightProgram>(&in.program)) {
                const Custom& programs = custom.at(own->material);
                glBindProgramARB(GL_VERTEX_PROGRAM_ARB, programs.vertex.id());
                glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB, programs.fragment.id());
                const glm::dvec4& p = in.object_light;
                glMultiTexCoord4f(GL_TEXTURE0 + binding::texcoord_light, float(p.x), float(p.y),
                                  float(p.z), float(p.w));
            } else {
                glBindProgramARB(GL_VERTEX_PROGRAM_ARB, vertex_program.id());
                glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB,
                                 light_fragment(std::get<LightFeatures>(in.program)).id());
                set_material_params(m, exposure);
            }
            set_min_filters(m, in.minified);
            bind_material_textures(m, in.textures);
            set_object_params(plan, in.object);
            glFrontFace(in.mirrored ? GL_CW : GL_CCW);
            bind_mesh(object.mesh);
            submit(in.ranges);
        }
        if (counting)
            glEndQuery(GL_SAMPLES_PASSED);
        light_stats.draws = stats.draws - draws_before;
        light_stats.triangles = stats.triangles - triangles_before;
        stats.shadow_triangles += light_stats.shadow_triangles;
        stats.stencil_fragments += light_stats.stencil_fragments;
        stats.lights.push_back(light_stats);
        stats.passes += 1;
    }
    glDisable(GL_STENCIL_TEST);
    if (counting)
        count_useful_fragments(plan, stats);

    glDisable(GL_SCISSOR_TEST);
    glFrontFace(GL_CCW);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);

    glDisable(GL_VERTEX_PROGRAM_ARB);
    glDisable(GL_FRAGMENT_PROGRAM_ARB);
    glDisableClientState(GL_VERTEX_ARRAY);
    for (int set : {binding::texcoord_uv, binding::texcoord_tangent, binding::texcoord_bitangent,
                    binding::texcoord_normal}) {
        glClientActiveTexture(GL_TEXTURE0 + set);
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    }
    glClientActiveTexture(GL_TEXTURE0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    return stats;
}

// Fragments where a light's contribution is not zero, whatever the economy:
// every visible surface (depth equal to what the ambient pass laid) inside the
// light's radius and facing it, over the whole screen, colour writes off.
void Renderer::Impl::count_useful_fragments(const FramePlan& plan, FrameStats& stats) {
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_BLEND);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDepthFunc(GL_LEQUAL);
    for (std::size_t l = 0; l < plan.lights.size(); ++l) {
        const LightPass& pass = plan.lights[l];
        // A shadowed pass counted its own, through the stencil its volumes left.
        if (pass.dark || (pass.shadows && pass.skip == SkipReason::None))
            continue;
        set_light_params(plan, pass.state);
        bind_spot_image(pass.state);
        draw_useful(plan, useful_queries[l], pass.state.type);
    }
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    for (std::size_t l = 0; l < plan.lights.size(); ++l) {
        LightStats& light = stats.lights[l];
        GLuint64 samples = 0;
        if (plan.lights[l].skip == SkipReason::None) {
            glGetQueryObjectui64v(shaded_queries[l].id(), GL_QUERY_RESULT, &samples);
            light.fragments_shaded = samples;
        }
        if (!plan.lights[l].dark) {
            glGetQueryObjectui64v(useful_queries[l].id(), GL_QUERY_RESULT, &samples);
            light.fragments_useful = samples;
        }
        stats.fragments_shaded += light.fragments_shaded;
        stats.fragments_useful += light.fragments_useful;
    }
}

void Renderer::Impl::bind_spot_image(const LightState& light) {
    if (light.type != LightType::Spot)
        return;
    glActiveTexture(GL_TEXTURE0 + binding::unit_spot);
    glBindTexture(GL_TEXTURE_2D, light.texture >= 0 ? textures[std::size_t(light.texture)].id()
                                                    : swatch(glm::vec3(1.0f)));
    glActiveTexture(GL_TEXTURE0);
}

void Renderer::Impl::draw_useful(const FramePlan& plan, const gl::Query& query, LightType type) {
    const gl::ArbProgram& useful =
        engine_program(GL_FRAGMENT_PROGRAM_ARB, "useful-fragment count",
                       useful_fragment_program(type), useful_fragments[type]);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glBindProgramARB(GL_VERTEX_PROGRAM_ARB, light_vertex_for(type).id());
    glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB, useful.id());
    begin_sample_count(query);
    for (const AmbientDraw& d : plan.ambient) {
        const Object& object = scene->objects[static_cast<std::size_t>(d.object)];
        set_object_params(plan, d.object);
        glFrontFace(d.mirrored ? GL_CW : GL_CCW);
        bind_mesh(object.mesh);
        glDrawElements(
            GL_TRIANGLES, static_cast<GLsizei>(d.range.count), GL_UNSIGNED_INT,
            reinterpret_cast<const void*>(std::size_t(d.range.first) * sizeof(std::uint32_t)));
    }
    glEndQuery(GL_SAMPLES_PASSED);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

namespace {

// A vertex array of `components` floats per position from `buffer`, and no other
// array: the meshes' would be read past this one's vertex count.
void bind_positions_only(const gl::Buffer& buffer, int components) {
    for (int set : {binding::texcoord_uv, binding::texcoord_tangent, binding::texcoord_bitangent,
                    binding::texcoord_normal}) {
        glClientActiveTexture(GL_TEXTURE0 + set);
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    }
    glClientActiveTexture(GL_TEXTURE0);
    glBindBuffer(GL_ARRAY_BUFFER, buffer.id());
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(components, GL_FLOAT, 0, nullptr);
}

} // namespace

void Renderer::Impl::draw_shadow_volumes(const FramePlan& plan, const LightPass& pass,
                                         LightStats& stats) {
    if (pass.shadow_volumes.empty())
        return;
    glBindProgramARB(GL_VERTEX_PROGRAM_ARB, shadow_vertex_for(pass.state.type).id());
    // Only the stencil is written: fixed-function fragments, no color.
    glDisable(GL_FRAGMENT_PROGRAM_ARB);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    // LESS, and the caps pushed a little deeper: where a cap lies on the surface it
    // was made from (a face turned from the light, or a sheet), it counts as behind
    // it, never as a coin toss of rounding between the two passes. Not the sides: seen
    // edge-on, the slope would push them far behind the lit faces beside their edge,
    // and the count there would not cancel.
    glDepthFunc(GL_LESS);
    glPolygonOffset(1.0f, 2.0f);
    glDisable(GL_CULL_FACE);
    glStencilFunc(GL_ALWAYS, 0, 0xFF);
    glStencilMask(kShadowCountBits);
    bind_positions_only(shadow_buffer, 4);
    auto draw_volumes = [&](bool update_stencil) {
        for (const ShadowVolumeDraw& v : pass.shadow_volumes) {
            const glm::dvec4& p = v.object_light;
            glProgramEnvParameter4fARB(GL_VERTEX_PROGRAM_ARB, binding::vp_shadow_light, float(p.x),
                                       float(p.y), float(p.z), 0.0f);
            set_object_params(plan, v.object);
            glFrontFace(v.mirrored ? GL_CW : GL_CCW);
            // Depth-fail: the far cap and the sides' far ends lie at infinity (w = 0),
            // beyond the far plane, clamped to the far depth instead of clipped away so
            // that the volume stays closed. Depth-pass clips: clamping would also keep
            // what lies between the eye and the near plane, and count it, where the
            // proof that the near plane is clear of the volume says nothing of the eye.
            if (v.depth_fail)
                glEnable(GL_DEPTH_CLAMP);
            else
                glDisable(GL_DEPTH_CLAMP);
            if (update_stencil && v.depth_fail) {
                // Behind the surface: leaving a volume counts up, entering counts down.
                glStencilOpSeparate(GL_BACK, GL_KEEP, GL_INCR_WRAP, GL_KEEP);
                glStencilOpSeparate(GL_FRONT, GL_KEEP, GL_DECR_WRAP, GL_KEEP);
            } else if (update_stencil) {
                // In front of it: entering counts up, leaving counts down.
                glStencilOpSeparate(GL_FRONT, GL_KEEP, GL_KEEP, GL_INCR_WRAP);
                glStencilOpSeparate(GL_BACK, GL_KEEP, GL_KEEP, GL_DECR_WRAP);
            }
            if (v.cap_vertices > 0) {
                glEnable(GL_POLYGON_OFFSET_FILL);
                glDrawArrays(GL_TRIANGLES, GLint(v.first), GLsizei(v.cap_vertices));
                glDisable(GL_POLYGON_OFFSET_FILL);
            }
            glDrawArrays(GL_TRIANGLES, GLint(v.first + v.cap_vertices),
                         GLsizei(v.count - v.cap_vertices));
        }
    };
    draw_volumes(true);
    for (const ShadowVolumeDraw& v : pass.shadow_volumes) {
        stats.shadow_volumes += 1;
        stats.depth_fail_volumes += v.depth_fail;
        stats.shadow_triangles += v.count / 3;
    }
    if (plan.count_fragments) {
        // Every fragment the volumes rasterize is stencil work, whatever its depth.
        if (!stencil_query)
            stencil_query = gl::make_query();
        // Inside the light's scissor, as a frame that does not count draws them.
        const GLboolean scissored = glIsEnabled(GL_SCISSOR_TEST);
        glEnable(GL_SCISSOR_TEST);
        glStencilMask(0x00);
        glDisable(GL_DEPTH_TEST);
        begin_sample_count(stencil_query);
        draw_volumes(false);
        glEndQuery(GL_SAMPLES_PASSED);
        if (!scissored)
            glDisable(GL_SCISSOR_TEST);
        GLuint64 samples = 0;
        glGetQueryObjectui64v(stencil_query.id(), GL_QUERY_RESULT, &samples);
        stats.stencil_fragments = samples;
        glEnable(GL_DEPTH_TEST);
    }
    glStencilMask(0xFF);
    glStencilOpSeparate(GL_FRONT_AND_BACK, GL_KEEP, GL_KEEP, GL_KEEP);
    glDisable(GL_DEPTH_CLAMP);
    glEnable(GL_CULL_FACE);
    glFrontFace(GL_CCW);
    glDepthFunc(GL_LEQUAL);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glEnable(GL_FRAGMENT_PROGRAM_ARB);
}

void Renderer::Impl::draw_light_volume(const FramePlan& plan, const LightPass& pass) {
    const std::vector<glm::vec3>& triangles = light_volume_triangles();
    if (!light_volume_buffer)
        light_volume_buffer = gl::make_buffer(GL_ARRAY_BUFFER, triangles.data(),
                                              triangles.size() * sizeof(glm::vec3));
    // Fixed function: a position, no color written.
    glDisable(GL_VERTEX_PROGRAM_ARB);
    glDisable(GL_FRAGMENT_PROGRAM_ARB);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    // Not clipped by the near or far plane: the camera may be inside the light's sphere,
    // and the sphere may reach past the far plane.
    glEnable(GL_DEPTH_CLAMP);
    bind_positions_only(light_volume_buffer, 3);
    load_matrix(GL_MODELVIEW, glm::scale(glm::translate(plan.view, pass.state.position),
                                         glm::dvec3(pass.light_volume_radius)));
    glFrontFace(GL_CCW);
    glStencilMask(kInsideLightBit);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    // The volume is convex: a surface is inside where the back face behind it is, and
    // the front face before it is not. GREATER passes where the volume's face is
    // behind the surface: the back faces set the bit, the front faces clear it again.
    glDepthFunc(GL_GREATER);
    glCullFace(GL_FRONT);
    glStencilFunc(GL_ALWAYS, GLint(kInsideLightBit), kInsideLightBit);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(triangles.size()));
    glCullFace(GL_BACK);
    glStencilFunc(GL_ALWAYS, 0, kInsideLightBit);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(triangles.size()));
    glStencilMask(0xFF);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_DEPTH_CLAMP);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glEnable(GL_VERTEX_PROGRAM_ARB);
    glEnable(GL_FRAGMENT_PROGRAM_ARB);
}

namespace {

struct ColoredPoint {
    float position[3];
    float color[4];
};

glm::vec4 marker_color(const LightState& light) {
    const glm::dvec3 c = glm::clamp(light.color, 0.0, 1.0);
    return {float(c.r), float(c.g), float(c.b), 1.0f};
}

} // namespace

void Renderer::Impl::draw_debug(const FramePlan& plan, const FrameView& view,
                                const RenderToggles& toggles) {
    if (!toggles.light_markers && !toggles.light_scissors)
        return;
    engine_program(GL_VERTEX_PROGRAM_ARB, "marker vertex", marker_vertex_program(), marker_vertex);
    engine_program(GL_FRAGMENT_PROGRAM_ARB, "marker fragment", marker_fragment_program(),
                   marker_fragment);
    if (!marker_buffer) {
        GLuint id = 0;
        glGenBuffers(1, &id);
        marker_buffer = gl::Buffer(id);
    }
    glDisable(GL_FRAMEBUFFER_SRGB);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_SCISSOR_TEST);
    glEnable(GL_VERTEX_PROGRAM_ARB);
    glEnable(GL_FRAGMENT_PROGRAM_ARB);
    glBindProgramARB(GL_VERTEX_PROGRAM_ARB, marker_vertex.id());
    glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB, marker_fragment.id());
    if (toggles.light_scissors)
        draw_scissors(plan, view);
    if (toggles.light_markers)
        draw_markers(plan, view);
    glDisable(GL_VERTEX_PROGRAM_ARB);
    glDisable(GL_FRAGMENT_PROGRAM_ARB);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glEnable(GL_DEPTH_TEST);
}

namespace {

void draw_colored(const std::vector<ColoredPoint>& points, GLenum mode) {
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(points.size() * sizeof(ColoredPoint)), points.data(),
                 GL_STREAM_DRAW);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, sizeof(ColoredPoint),
                    reinterpret_cast<const void*>(offsetof(ColoredPoint, position)));
    glColorPointer(4, GL_FLOAT, sizeof(ColoredPoint),
                   reinterpret_cast<const void*>(offsetof(ColoredPoint, color)));
    glDrawArrays(mode, 0, GLsizei(points.size()));
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
}

} // namespace

// Each light: a point, its radius sphere as three great circles, and its name.
void Renderer::Impl::draw_markers(const FramePlan& plan, const FrameView& view) {
    std::vector<ColoredPoint> points, circles;
    constexpr int segments = 64;
    for (const LightPass& pass : plan.lights) {
        const glm::vec4 c = marker_color(pass.state);
        const glm::dvec3 p = pass.state.position - plan.eye; // far from the origin
        points.push_back({{float(p.x), float(p.y), float(p.z)}, {c.r, c.g, c.b, c.a}});
        for (int axis = 0; axis < 3; ++axis)
            for (int i = 0; i < segments; ++i)
                for (int end = 0; end < 2; ++end) {
                    const double a = 2.0 * 3.14159265358979323846 * (i + end) / segments;
                    glm::dvec3 offset(0.0);
                    offset[(axis + 1) % 3] = std::cos(a) * pass.state.radius;
                    offset[(axis + 2) % 3] = std::sin(a) * pass.state.radius;
                    const glm::dvec3 q = p + offset;
                    circles.push_back({{float(q.x), float(q.y), float(q.z)}, {c.r, c.g, c.b, c.a}});
                }
    }
    if (points.empty())
        return;
    load_matrix(GL_PROJECTION, plan.projection);
    load_matrix(GL_MODELVIEW, glm::translate(plan.view, plan.eye));
    glBindBuffer(GL_ARRAY_BUFFER, marker_buffer.id());
    draw_colored(circles, GL_LINES);
    glPointSize(9.0f);
    draw_colored(points, GL_POINTS);
    // The names beside the points in front of the eye.
    const glm::dmat4 to_clip = plan.projection * glm::translate(plan.view, plan.eye);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    for (const LightPass& pass : plan.lights) {
        const glm::dvec4 clip = to_clip * glm::dvec4(pass.state.position - plan.eye, 1.0);
        if (clip.w <= 0.0)
            continue;
        const double x = (clip.x / clip.w * 0.5 + 0.5) * view.width;
        const double y = (0.5 - clip.y / clip.w * 0.5) * view.height;
        if (!(std::abs(x) < 1e6 && std::abs(y) < 1e6))
            continue;
        const glm::vec4 c = marker_color(pass.state);
        draw_text_at({scene->lights[static_cast<std::size_t>(pass.light)].name}, float(x) + 8.0f,
                     float(y) - 6.0f, view.width, view.height, glm::vec3(c));
    }
}

// The scissor rectangle of each light pass drawn, outlined in the light's color.
void Renderer::Impl::draw_scissors(const FramePlan& plan, const FrameView& view) {
    std::vector<ColoredPoint> lines;
    for (const LightPass& pass : plan.lights) {
        if (pass.skip != SkipReason::None)
            continue;
        const glm::vec4 c = marker_color(pass.state);
        // Through the centers of the rectangle's edge pixels.
        const float x0 = float(pass.scissor.x) + 0.5f, y0 = float(pass.scissor.y) + 0.5f;
        const float x1 = float(pass.scissor.x + pass.scissor.width) - 0.5f;
        const float y1 = float(pass.scissor.y + pass.scissor.height) - 0.5f;
        const float corners[5][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
        for (int i = 0; i < 4; ++i)
            for (int end = 0; end < 2; ++end)
                lines.push_back(
                    {{corners[i + end][0], corners[i + end][1], 0.0f}, {c.r, c.g, c.b, c.a}});
    }
    if (lines.empty())
        return;
    load_matrix(GL_PROJECTION, glm::ortho(0.0, double(view.width), 0.0, double(view.height)));
    load_matrix(GL_MODELVIEW, glm::dmat4(1.0));
    glBindBuffer(GL_ARRAY_BUFFER, marker_buffer.id());
    draw_colored(lines, GL_LINES);
}

namespace {

// A property of the bound draw framebuffer's color attachment; false when the
// driver cannot answer.
bool draw_attachment_parameter(GLenum parameter, GLint* value) {
    GLint buffer = GL_NONE;
    glGetIntegerv(GL_DRAW_BUFFER, &buffer);
    // The default framebuffer's attachments are named by side.
    if (buffer == GL_BACK)
        buffer = GL_BACK_LEFT;
    else if (buffer == GL_FRONT)
        buffer = GL_FRONT_LEFT;
    glGetFramebufferAttachmentParameteriv(GL_DRAW_FRAMEBUFFER, static_cast<GLenum>(buffer),
                                          parameter, value);
    return gl::take_error() == GL_NO_ERROR;
}

// Whether the bound draw framebuffer stores sRGB (GL_SRGB8_ALPHA8 attachment, or a
// default framebuffer made sRGB-capable), so GL_FRAMEBUFFER_SRGB encodes writes
// and decodes the destination of blending. A driver that cannot answer gets the
// path that encodes in the resolve program.
bool draw_framebuffer_is_srgb() {
    GLint encoding = GL_LINEAR;
    return draw_attachment_parameter(GL_FRAMEBUFFER_ATTACHMENT_COLOR_ENCODING, &encoding) &&
           encoding == GL_SRGB;
}

// Whether it stores floats (a render that counts NaN and Inf).
bool draw_framebuffer_is_float() {
    GLint type = GL_UNSIGNED_NORMALIZED;
    return draw_attachment_parameter(GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE, &type) &&
           type == GL_FLOAT;
}

} // namespace

FrameStats Renderer::render(const FrameView& view, const RenderToggles& toggles) {
    Impl& r = *impl_;
    FramePlan plan = plan_frame(*r.scene, r.cull, r.settings, view, toggles);
    if (r.settings.mipmaps && r.settings.mipmaps_where_minified)
        mark_magnified_draws(plan, r.cull, r.texel_density);
    if (toggles.surface_view != SurfaceView::Lit) {
        // Colors that are data: straight into the framebuffer, no tone curve.
        FrameStats stats = r.draw(plan, toggles.surface_view);
        r.draw_debug(plan, view, toggles);
        return stats;
    }
    const ColorPipeline& color = r.scene->color;
    const bool srgb_output = color.output == ColorEncoding::Srgb;
    const bool srgb_destination = srgb_output && draw_framebuffer_is_srgb();
    // A tone curve needs the whole linear sum, which 8 bits clamp at 1: such a
    // scene accumulates in the float target in every tier. So does sRGB output
    // into a destination that cannot encode (the resolve program encodes).
    const bool float_sum = r.settings.quality == Quality::Precise ||
                           color.tone != ToneCurve::Clamp || (srgb_output && !srgb_destination);
    if (!float_sum) {
        // 8-bit tiers: the framebuffer encodes each write and decodes the
        // destination before blending, so the lights add in linear.
        if (srgb_destination)
            glEnable(GL_FRAMEBUFFER_SRGB);
        FrameStats stats = r.draw(plan);
        glDisable(GL_FRAMEBUFFER_SRGB);
        r.draw_debug(plan, view, toggles);
        return stats;
    }

    GLint target = 0, viewport[4] = {0, 0, 0, 0};
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
    glGetIntegerv(GL_VIEWPORT, viewport);
    gl::RenderTarget& accumulation = r.accumulation;
    if (accumulation.width() != view.width || accumulation.height() != view.height) {
        std::string error;
        // Half floats stall: with hundreds of dim lights on one spot the sum's
        // 11-bit mantissa stops taking each light's share. 32-bit floats keep
        // adding (stability: many lights in the precise tier).
        if (!accumulation.create(view.width, view.height, GL_RGBA32F, &error))
            throw std::runtime_error(error);
    }
    accumulation.bind();
    FrameStats stats = r.draw(plan);
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(target));
    glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
    if (!srgb_output && color.tone == ToneCurve::Clamp) {
        // The one conversion to the output's 8 bits: the default pipeline's.
        glBindFramebuffer(GL_READ_FRAMEBUFFER, accumulation.framebuffer());
        glBlitFramebuffer(0, 0, view.width, view.height, viewport[0], viewport[1],
                          viewport[0] + viewport[2], viewport[1] + viewport[3], GL_COLOR_BUFFER_BIT,
                          GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(target));
    } else {
        r.resolve(accumulation, draw_framebuffer_is_float());
    }
    r.draw_debug(plan, view, toggles);
    return stats;
}

// The float sum through the tone curve and the output encoding, into the bound
// framebuffer: a full-screen quad. The encoding is the program's whatever the
// destination, so GL_FRAMEBUFFER_SRGB stays off.
void Renderer::Impl::resolve(const gl::RenderTarget& sum, bool float_destination) {
    const ColorPipeline& color = scene->color;
    engine_program(GL_VERTEX_PROGRAM_ARB, "resolve vertex", resolve_vertex_program(),
                   resolve_vertex);
    gl::ArbProgram& fragment =
        float_destination ? resolve_fragment_keeping_non_finite : resolve_fragment;
    engine_program(GL_FRAGMENT_PROGRAM_ARB, "resolve fragment",
                   resolve_fragment_program(color.tone, color.output, float_destination), fragment);
    glDisable(GL_FRAMEBUFFER_SRGB);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glEnable(GL_VERTEX_PROGRAM_ARB);
    glEnable(GL_FRAGMENT_PROGRAM_ARB);
    glBindProgramARB(GL_VERTEX_PROGRAM_ARB, resolve_vertex.id());
    glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB, fragment.id());
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, sum.color_texture());
    glBegin(GL_TRIANGLE_STRIP);
    const float corners[4][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    for (const auto& uv : corners) {
        glTexCoord2f(uv[0], uv[1]);
        glVertex2f(2.0f * uv[0] - 1.0f, 2.0f * uv[1] - 1.0f);
    }
    glEnd();
    glBindTexture(GL_TEXTURE_2D, 0);
    glDisable(GL_VERTEX_PROGRAM_ARB);
    glDisable(GL_FRAGMENT_PROGRAM_ARB);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_CULL_FACE);
}

std::vector<ProgramReport> Renderer::programs() const {
    std::vector<ProgramReport> out;
    auto add = [&](const std::string& name, const std::string& features, GLenum target,
                   const gl::ArbProgram& p) {
        if (p)
            out.push_back({name, features, target == GL_VERTEX_PROGRAM_ARB ? "vertex" : "fragment",
                           gl::native_instruction_count(target, p)});
    };
    const char* tier = quality_name(impl_->settings.quality);
    add("light vertex", tier, GL_VERTEX_PROGRAM_ARB, impl_->light_vertex);
    add("spot light vertex", tier, GL_VERTEX_PROGRAM_ARB, impl_->spot_vertex);
    add("directional light vertex", tier, GL_VERTEX_PROGRAM_ARB, impl_->directional_vertex);
    add("shadow volume vertex", "", GL_VERTEX_PROGRAM_ARB, impl_->shadow_vertex);
    add("directional shadow volume vertex", "", GL_VERTEX_PROGRAM_ARB,
        impl_->directional_shadow_vertex);
    for (const auto& [features, program] : impl_->light_fragments)
        add("light fragment", features.describe(), GL_FRAGMENT_PROGRAM_ARB, program);
    add("ambient vertex", "", GL_VERTEX_PROGRAM_ARB, impl_->ambient_vertex);
    for (const auto& [features, program] : impl_->ambient_fragments)
        add("ambient fragment", features.describe(), GL_FRAGMENT_PROGRAM_ARB, program);
    for (const auto& [type, program] : impl_->useful_fragments)
        add("useful-fragment count", light_type_names()[std::size_t(type)], GL_FRAGMENT_PROGRAM_ARB,
            program);
    add("resolve vertex", "", GL_VERTEX_PROGRAM_ARB, impl_->resolve_vertex);
    add("resolve fragment", describe(impl_->scene->color), GL_FRAGMENT_PROGRAM_ARB,
        impl_->resolve_fragment);
    for (const auto& [material, programs] : impl_->custom) {
        const Material& m = impl_->scene->materials[static_cast<std::size_t>(material)];
        add("custom " + m.program.vertex_path, "", GL_VERTEX_PROGRAM_ARB, programs.vertex);
        add("custom " + m.program.fragment_path, "", GL_FRAGMENT_PROGRAM_ARB, programs.fragment);
    }
    return out;
}

} // namespace lanterne

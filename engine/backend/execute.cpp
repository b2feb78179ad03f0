// The back end's one entry, execute(), and its stages. Each stage asks the state
// cache for the whole state it draws with; none restores what it changed.
#include "backend/back_end.h"

#include "backend/backend.h"
#include "shaders/bindings.h"

#include <glm/gtc/type_ptr.hpp>

#include <cstddef>
#include <stdexcept>

namespace lanterne {

using gl::DrawState;

namespace {

// The stencil of a light pass that marks: plan.h's stencil_bits. Write masks keep
// each count to its bits.
constexpr std::uint8_t kShadowCountBits = stencil_bits::count; // with the fold's mark
constexpr std::uint8_t kInsideLightBit = stencil_bits::inside_light;

void set_rows(GLenum target, int first_slot, const glm::dmat4& m, int rows) {
    for (int row = 0; row < rows; ++row)
        glProgramEnvParameter4fARB(target, static_cast<GLuint>(first_slot + row), float(m[0][row]),
                                   float(m[1][row]), float(m[2][row]), float(m[3][row]));
}

void set_env(GLenum target, int slot, const glm::vec4& v) {
    glProgramEnvParameter4fARB(target, static_cast<GLuint>(slot), v.x, v.y, v.z, v.w);
}

void set_local(int slot, const glm::vec4& v) {
    glProgramLocalParameter4fARB(GL_FRAGMENT_PROGRAM_ARB, static_cast<GLuint>(slot), v.x, v.y, v.z,
                                 v.w);
}

void load_matrix(GLenum mode, const glm::dmat4& m) {
    glm::mat4 f(m);
    glMatrixMode(mode);
    glLoadMatrixf(glm::value_ptr(f));
}

// llvmpipe (Mesa 22.3) over-counts a GL_SAMPLES_PASSED query begun while earlier
// draws are still binned (seen: 7806 samples in a 48x45 scissor). Finishing the
// queued work first makes the count exact; it is only paid when counting.
void begin_sample_count(const gl::Query& query) {
    glFinish();
    glBeginQuery(GL_SAMPLES_PASSED, query.id());
}

GLuint64 query_result(const gl::Query& query) {
    GLuint64 samples = 0;
    glGetQueryObjectui64v(query.id(), GL_QUERY_RESULT, &samples);
    return samples;
}

gl::ScissorRect rect_of(const Scissor& s) {
    return {s.x, s.y, s.width, s.height};
}

// The meshes' texture coordinate arrays (bind_mesh) off.
void disable_mesh_texcoord_arrays() {
    for (int set : {binding::texcoord_uv, binding::texcoord_tangent, binding::texcoord_bitangent,
                    binding::texcoord_normal, binding::texcoord_color}) {
        glClientActiveTexture(GL_TEXTURE0 + set);
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    }
    glClientActiveTexture(GL_TEXTURE0);
}

// A vertex array of `components` floats per position from `buffer`, and no other
// array: the meshes' would be read past this one's vertex count.
void bind_positions_only(const gl::Buffer& buffer, int components) {
    disable_mesh_texcoord_arrays();
    glBindBuffer(GL_ARRAY_BUFFER, buffer.id());
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(components, GL_FLOAT, 0, nullptr);
}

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

// The ambient pass: lays depth for every light pass. LEQUAL: of coplanar surfaces at
// equal depth the last drawn shows (a decal listed after the floor it lies on), and
// the light passes light that one.
DrawState ambient_state(const FramePlan& plan) {
    DrawState s;
    s.flags = DrawState::DepthWrite | DrawState::ColorWrite | DrawState::VertexProgram |
              DrawState::FragmentProgram;
    if (plan.accumulation == Accumulation::DirectSrgb)
        s.flags |= DrawState::FramebufferSrgb;
    if (plan.depth.range == DepthRange::Reversed)
        s.flags |= DrawState::ReversedDepth;
    return s;
}

// Light passes: additive, testing against the depth laid, inside the scissor, and
// through the stencil (StencilMode).
DrawState light_state(const FramePlan& plan) {
    return ambient_state(plan)
        .without(DrawState::DepthWrite)
        .with(DrawState::AddBlend | DrawState::ScissorTest | DrawState::StencilTest);
}

DrawState stencil_test(DrawState s, GLenum func, std::uint8_t ref, std::uint8_t read_mask,
                       gl::StencilOps ops, std::uint8_t write_mask = 0xFF) {
    s.stencil_func = func;
    s.stencil_ref = ref;
    s.stencil_read_mask = read_mask;
    s.stencil_ops = ops;
    s.stencil_write_mask = write_mask;
    return s;
}

// Makes `target` at the size and formats asked, unless it has them already.
void fit(gl::RenderTarget& target, int width, int height, GLenum color, GLenum depth) {
    if (target.width() == width && target.height() == height && target.color_format() == color &&
        target.depth_format() == depth)
        return;
    std::string error;
    if (!target.create(width, height, color, &error, depth))
        throw std::runtime_error(error);
}

// Makes `target` multisampled at the size, samples and formats asked, unless it has
// them already: once at the first frame, again only when the size changes.
void fit(gl::MultisampleTarget& target, int width, int height, int samples, GLenum color,
         GLenum depth) {
    if (target && target.width() == width && target.height() == height &&
        target.requested_samples() == samples && target.color_format() == color &&
        target.depth_format() == depth)
        return;
    std::string error;
    if (!target.create(width, height, samples, color, &error, depth))
        throw std::runtime_error(error);
}

GLenum color_format_of(const TargetFormat& format) {
    return format.floats ? GL_RGBA32F : gl::output_color_format(format.srgb);
}

// What the frame leaves behind: the state the renderer has always left.
DrawState resting_state() {
    return DrawState{};
}

} // namespace

FrameStats BackEnd::execute(const FramePlan& plan, const Target& target) {
    check_plan(plan);
    begin_frame(plan, target);
    FrameStats stats = draw_passes(plan);
    resolve_samples(plan, target);
    resolve(plan, target);
    debug_overlay(plan);
    end_frame();
    return stats;
}

void BackEnd::check_plan(const FramePlan& plan) const {
    auto need = [&](ProgramId id) {
        if (id < 0 || std::size_t(id) >= programs_.size() || !programs_[std::size_t(id)].program)
            throw std::logic_error("the plan names program variant " + std::to_string(id) +
                                   ", which the scene's load-time list lacks");
    };
    for (const AmbientDraw& d : plan.ambient) {
        need(d.vertex_program);
        need(d.fragment_program);
    }
    for (const LightPass& pass : plan.lights) {
        if (plan.count_fragments && !pass.dark)
            need(pass.useful_fragment_program);
        if (plan.count_fragments || pass.skip == SkipReason::None)
            need(pass.vertex_program);
        if (!pass.shadow_volumes.empty())
            need(pass.shadow_vertex_program);
        for (std::size_t f = 0; f < pass.shadow_folds.size(); ++f)
            if (pass.shadow_folds[f] == 0 || pass.shadow_folds[f] >= pass.shadow_volumes.size() ||
                (f > 0 && pass.shadow_folds[f] <= pass.shadow_folds[f - 1]))
                throw std::logic_error("the plan folds a light's shadow count at volume " +
                                       std::to_string(pass.shadow_folds[f]) +
                                       ", not between two of its volumes in order");
        for (const Interaction& interaction : pass.interactions) {
            need(interaction.vertex_program);
            need(interaction.fragment_program);
        }
    }
    if (plan.accumulation == Accumulation::Float && plan.resolve == Resolve::Program) {
        need(plan.resolve_vertex);
        need(plan.resolve_fragment);
    }
    if (plan.debug.shown) {
        need(plan.debug.vertex_program);
        need(plan.debug.fragment_program);
    }
}

void BackEnd::begin_frame(const FramePlan& plan, const Target& target) {
    const int width = plan.viewport.width, height = plan.viewport.height;
    // Reversed depth keeps float's relative precision only in a float depth buffer,
    // which only a target of the back end's own has (a window's cannot).
    const bool reversed = plan.depth.range == DepthRange::Reversed;
    const GLenum depth_format = reversed ? GL_DEPTH32F_STENCIL8 : GL_DEPTH24_STENCIL8;
    const bool floats = plan.accumulation == Accumulation::Float;
    if (plan.samples > 1) {
        // Every pass into the multisampled target, of the format it resolves into:
        // the float sum's, or the target's own (so DirectSrgb's writes encode and its
        // blending decodes per sample as it would in the target). Its own float depth
        // serves reversed depth: no copy of the target is needed.
        const GLenum color = floats ? GL_RGBA32F : color_format_of(target.format);
        multisample_used_ = color == GL_RGBA32F;
        gl::MultisampleTarget& samples = multisample_[multisample_used_];
        fit(samples, width, height, plan.samples, color, depth_format);
        if (floats)
            fit(accumulation_, width, height, GL_RGBA32F, depth_format);
        samples.bind();
    } else if (floats) {
        // Half floats stall: with hundreds of dim lights on one spot the sum's 11-bit
        // mantissa stops taking each light's share. 32-bit floats keep adding
        // (stability: many lights in the precise tier).
        fit(accumulation_, width, height, GL_RGBA32F, depth_format);
        accumulation_.bind();
    } else if (reversed) {
        // The target's own format, so the passes add as they would there; copied into
        // it by the resolve.
        fit(depth_copy_, width, height, color_format_of(target.format), depth_format);
        depth_copy_.bind();
    } else {
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.framebuffer);
        glViewport(target.viewport.x, target.viewport.y, target.viewport.width,
                   target.viewport.height);
    }
    // Whatever the GL holds: code outside the back end changes it between frames.
    state_.force(ambient_state(plan));
    // Custom programs get the light's color times its intensity as vertex.color
    // (the tutorial's binding), which may exceed 1: a compatibility context clamps
    // vertex colors to [0, 1] by default, and a light of intensity 1.56 lit as 1.
    glClampColor(GL_CLAMP_VERTEX_COLOR, GL_FALSE);
    const glm::vec3& background = plan.exposed_background;
    glClearColor(background.r, background.g, background.b, 1.0f);
    // The far plane: the ambient pass's depth test drops what lies beyond it (the
    // projection's own far plane is at infinity, for the shadow volumes).
    glClearDepth(plan.depth.clear);
    glClearStencil(0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    load_matrix(GL_PROJECTION, plan.depth.projection);
    const glm::vec3& ambient = plan.exposed_ambient;
    set_env(GL_FRAGMENT_PROGRAM_ARB, binding::fp_ambient, glm::vec4(ambient, 1.0f));
    set_env(GL_FRAGMENT_PROGRAM_ARB, binding::fp_exposure,
            glm::vec4(glm::vec3(plan.exposure), 1.0f));
}

FrameStats BackEnd::draw_passes(const FramePlan& plan) {
    FrameStats stats;
    ambient_pass(plan, stats);
    stats.passes = 1;
    if (plan.surface != SurfaceView::Lit)
        return stats; // the debug view alone
    if (plan.count_fragments && shaded_queries_.size() < plan.lights.size()) {
        shaded_queries_.resize(plan.lights.size());
        useful_queries_.resize(plan.lights.size());
        for (std::size_t i = 0; i < plan.lights.size(); ++i) {
            shaded_queries_[i] = gl::make_query();
            useful_queries_[i] = gl::make_query();
        }
    }
    if (!plan.shadow_vertices.empty()) {
        glBindBuffer(GL_ARRAY_BUFFER, shadow_buffer_.id());
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(plan.shadow_vertices.size() * sizeof(glm::vec4)),
                     plan.shadow_vertices.data(), GL_STREAM_DRAW);
    }
    for (std::size_t l = 0; l < plan.lights.size(); ++l)
        light_pass(plan, l, stats);
    if (plan.count_fragments)
        count_useful_fragments(plan, stats);
    return stats;
}

void BackEnd::ambient_pass(const FramePlan& plan, FrameStats& stats) {
    const DrawState state = ambient_state(plan);
    const bool lit = plan.surface == SurfaceView::Lit;
    std::vector<IndexRange> whole(1);
    for (const AmbientDraw& d : plan.ambient) {
        bind_draw(plan,
                  {d.object, lit ? d.material : -1, d.textures, d.minified, d.mirrored,
                   d.toward_eye, d.vertex_program, d.fragment_program, lit},
                  state);
        whole[0] = d.range;
        stats.triangles += submit(whole);
        stats.draws += 1;
    }
}

void BackEnd::light_pass(const FramePlan& plan, std::size_t index, FrameStats& stats) {
    const LightPass& pass = plan.lights[index];
    LightStats light_stats;
    light_stats.name = scene_->lights[static_cast<std::size_t>(pass.light)].name;
    light_stats.skip = pass.skip;
    light_stats.skipped = skip_reason_text(pass.skip);
    light_stats.scissor[0] = pass.scissor.x;
    light_stats.scissor[1] = pass.scissor.y;
    light_stats.scissor[2] = pass.scissor.width;
    light_stats.scissor[3] = pass.scissor.height;
    if (pass.skip != SkipReason::None) {
        stats.lights.push_back(light_stats);
        return;
    }
    state_.scissor(rect_of(pass.scissor));
    bind_light(pass);
    const DrawState shading = stencil_setup(plan, pass, index, light_stats);
    if (plan.count_fragments)
        begin_sample_count(shaded_queries_[index]);
    const int draws_before = stats.draws;
    const std::uint64_t triangles_before = stats.triangles;
    interactions(plan, pass, shading, stats);
    if (plan.count_fragments)
        glEndQuery(GL_SAMPLES_PASSED);
    light_stats.draws = stats.draws - draws_before;
    light_stats.triangles = stats.triangles - triangles_before;
    stats.shadow_triangles += light_stats.shadow_triangles;
    stats.stencil_fragments += light_stats.stencil_fragments;
    stats.shadow_folds += light_stats.shadow_folds;
    stats.shadow_overflows += int(light_stats.shadow_overflows.size());
    stats.lights.push_back(light_stats);
    stats.passes += 1;
}

// Marks the stencil as the pass's mode needs and returns the state its interactions
// shade with.
DrawState BackEnd::stencil_setup(const FramePlan& plan, const LightPass& pass, std::size_t index,
                                 LightStats& stats) {
    const DrawState light = light_state(plan);
    using gl::StencilOps;
    if (pass.stencil == StencilMode::Guard) {
        if (pass.clear_guard) {
            // The whole screen: later passes reuse every mark value, anywhere.
            state_.apply(light.without(DrawState::ScissorTest));
            glClear(GL_STENCIL_BUFFER_BIT);
        }
        return stencil_test(light, GL_NOTEQUAL, std::uint8_t(pass.guard_mark), 0xFF,
                            StencilOps::ReplaceOnPass);
    }
    // Counting: the useful fragments of a shadowed light are counted over the whole
    // screen, as every other light's are, so its shadow is counted there too; a
    // scissor too tight then shows as useful fragments left unshaded.
    const bool whole_screen = pass.count_useful_through_shadows;
    const DrawState marking = whole_screen ? light.without(DrawState::ScissorTest) : light;
    state_.apply(marking);
    glClear(GL_STENCIL_BUFFER_BIT); // inside the scissor, unless whole_screen
    if (pass.stencil == StencilMode::Shadows || pass.stencil == StencilMode::ShadowsInLightVolume)
        shadow_volumes(plan, pass, marking, stats);
    if (whole_screen) {
        // Useful: lit and unshadowed, whatever the light volume says.
        draw_useful(plan, pass, useful_queries_[index],
                    stencil_test(marking.without(DrawState::ColorWrite), GL_EQUAL, 0,
                                 kShadowCountBits, StencilOps::Keep));
    }
    const bool in_volume = pass.stencil == StencilMode::LightVolume ||
                           pass.stencil == StencilMode::ShadowsInLightVolume;
    if (in_volume)
        light_volume(pass, light);
    stats.light_volume = in_volume;
    // No shadow counted and, with a light volume, inside it; the first fragment per
    // pixel only (the guard's purpose): it adds 1, which fails.
    return stencil_test(light, GL_EQUAL, in_volume ? kInsideLightBit : 0, 0xFF,
                        StencilOps::IncrementOnPass);
}

// The pass's shadow volumes into the stencil's count bits: afterwards a count of 0
// marks the pixels the light reaches.
void BackEnd::shadow_volumes(const FramePlan& plan, const LightPass& pass, const DrawState& base,
                             LightStats& stats) {
    if (pass.shadow_volumes.empty())
        return;
    // Only the stencil is written: fixed-function fragments, no color. LESS, and the
    // caps pushed a few depth steps deeper (DrawState::PolygonOffset, no slope factor):
    // where a cap lies on the surface it was made from (a face turned from the light, or
    // a sheet), it counts as behind it, never as a coin toss of rounding between the two
    // passes. Not the sides: they lie on no surface, only their edge on the caster, and
    // pushed they would part from the faces beside it, where the count must cancel.
    DrawState volumes =
        stencil_test(base.without(DrawState::FragmentProgram | DrawState::ColorWrite), GL_ALWAYS, 0,
                     0xFF, gl::StencilOps::Keep, pass.shadow_count_bits);
    volumes.depth = gl::DepthTest::Less;
    volumes.cull = gl::Cull::Off;
    glBindProgramARB(GL_VERTEX_PROGRAM_ARB, program(pass.shadow_vertex_program));
    bind_positions_only(shadow_buffer_, 4);
    draw_volumes(plan, pass, volumes, true);
    for (const ShadowVolumeDraw& v : pass.shadow_volumes) {
        stats.shadow_volumes += 1;
        stats.depth_fail_volumes += v.depth_fail;
        stats.shadow_triangles += v.count / 3;
    }
    stats.shadow_folds = int(pass.shadow_folds.size());
    stats.shadow_overflows = pass.shadow_overflows;
    for (ShadowOverflow& o : stats.shadow_overflows)
        o.name = scene_->objects[std::size_t(o.object)].name;
    if (!plan.count_fragments)
        return;
    // Every fragment the volumes rasterize is stencil work, whatever its depth, inside
    // the light's scissor, as a frame that does not count draws them.
    volumes.stencil_write_mask = 0x00;
    volumes.depth = gl::DepthTest::Off;
    begin_sample_count(stencil_query_);
    draw_volumes(plan, pass, volumes.with(DrawState::ScissorTest), false);
    glEndQuery(GL_SAMPLES_PASSED);
    stats.stencil_fragments = query_result(stencil_query_);
}

void BackEnd::draw_volumes(const FramePlan& plan, const LightPass& pass, const DrawState& state,
                           bool update_stencil) {
    std::size_t next_fold = 0;
    for (std::size_t i = 0; i < pass.shadow_volumes.size(); ++i) {
        const ShadowVolumeDraw& v = pass.shadow_volumes[i];
        if (update_stencil && next_fold < pass.shadow_folds.size() &&
            pass.shadow_folds[next_fold] == i) {
            fold_shadow_count(plan, pass, state);
            ++next_fold;
        }
        set_env(GL_VERTEX_PROGRAM_ARB, binding::vp_shadow_light,
                glm::vec4(glm::vec3(v.object_light), 0.0f));
        bind_object(plan, v.object);
        // The far cap and the sides' far ends lie at infinity (w = 0), on the drawing
        // projection's far plane (DepthPlan), inside the clip volume: the volume stays
        // closed with no depth clamping. The near plane clips, and a vertex at the eye
        // (the camera on a caster's vertex) is clipped away instead of reaching the
        // rasterizer with w = 0; what it cuts lies in front of every surface, where
        // depth-fail counts nothing, and depth-pass needs it cut (the proof that the
        // near plane is clear of the volume says nothing of the eye).
        DrawState s = v.mirrored ? state.with(DrawState::Clockwise) : state;
        if (update_stencil)
            s.stencil_ops =
                v.depth_fail ? gl::StencilOps::DepthFailCount : gl::StencilOps::DepthPassCount;
        if (v.cap_vertices > 0) {
            state_.apply(s.with(DrawState::PolygonOffset));
            glDrawArrays(GL_TRIANGLES, GLint(v.first), GLsizei(v.cap_vertices));
        }
        state_.apply(s);
        glDrawArrays(GL_TRIANGLES, GLint(v.first + v.cap_vertices),
                     GLsizei(v.count - v.cap_vertices));
    }
}

// Between two batches of a pass's volumes (LightPass::shadow_folds): the shadowed mark
// where the batch left a count, and the count cleared, over what `volumes` marks (the
// scissor, or the whole screen when counting). Fixed function, stencil only: a quad
// over the viewport, at any depth.
void BackEnd::fold_shadow_count(const FramePlan& plan, const LightPass& pass,
                                const DrawState& volumes) {
    DrawState s =
        volumes.without(DrawState::VertexProgram | DrawState::PolygonOffset | DrawState::Clockwise);
    s.depth = gl::DepthTest::Off;
    s.cull = gl::Cull::Off;
    // Passes where the count is not 0 and writes the mark with a count of 0 there.
    state_.apply(stencil_test(s, GL_NOTEQUAL, stencil_bits::shadowed, pass.shadow_count_bits,
                              gl::StencilOps::ReplaceOnPass,
                              std::uint8_t(pass.shadow_count_bits | stencil_bits::shadowed)));
    load_matrix(GL_PROJECTION, glm::dmat4(1.0));
    load_matrix(GL_MODELVIEW, glm::dmat4(1.0));
    glBegin(GL_TRIANGLE_STRIP);
    glVertex2f(-1.0f, -1.0f);
    glVertex2f(1.0f, -1.0f);
    glVertex2f(-1.0f, 1.0f);
    glVertex2f(1.0f, 1.0f);
    glEnd();
    load_matrix(GL_PROJECTION, plan.depth.projection); // the volumes' (bind_object sets the view)
}

// Sets the stencil's inside bit where the visible surface lies within the pass's
// light volume, inside the scissor (cleared before).
void BackEnd::light_volume(const LightPass& pass, const DrawState& light) {
    // Fixed function: a position, no color written. The drawing projection has no far
    // plane, and what the near plane clips (the camera may be inside the sphere) is in
    // front of every surface, where neither face marks anything.
    DrawState s = light.without(DrawState::VertexProgram | DrawState::FragmentProgram |
                                DrawState::ColorWrite);
    // The volume is convex: a surface is inside where the back face behind it is, and
    // the front face before it is not. GREATER passes where the volume's face is
    // behind the surface: the back faces set the bit, the front faces clear it again.
    s.depth = gl::DepthTest::Greater;
    bind_positions_only(light_volume_buffer_, 3);
    load_matrix(GL_MODELVIEW, pass.light_volume_modelview);
    const GLsizei vertices = GLsizei(light_volume_triangles().size());
    s.cull = gl::Cull::Front;
    state_.apply(stencil_test(s, GL_ALWAYS, kInsideLightBit, kInsideLightBit,
                              gl::StencilOps::ReplaceOnPass, kInsideLightBit));
    glDrawArrays(GL_TRIANGLES, 0, vertices);
    s.cull = gl::Cull::Back;
    state_.apply(stencil_test(s, GL_ALWAYS, 0, kInsideLightBit, gl::StencilOps::ReplaceOnPass,
                              kInsideLightBit));
    glDrawArrays(GL_TRIANGLES, 0, vertices);
}

void BackEnd::interactions(const FramePlan& plan, const LightPass& pass, const DrawState& state,
                           FrameStats& stats) {
    for (const Interaction& interaction : pass.interactions) {
        const bool custom = std::holds_alternative<CustomLightProgram>(interaction.program);
        bind_draw(plan,
                  {interaction.object, interaction.material, interaction.textures,
                   interaction.minified, interaction.mirrored, interaction.toward_eye,
                   interaction.vertex_program, interaction.fragment_program, !custom},
                  state);
        if (custom) {
            const glm::dvec4& p = interaction.object_light;
            glMultiTexCoord4f(GL_TEXTURE0 + binding::texcoord_light, float(p.x), float(p.y),
                              float(p.z), float(p.w));
        }
        stats.triangles += submit(interaction.ranges);
        stats.draws += 1;
    }
}

// Fragments where a light's contribution is not zero, whatever the economy: every
// visible surface (depth equal to what the ambient pass laid) inside the light's
// radius and facing it, over the whole screen, colour writes off.
void BackEnd::count_useful_fragments(const FramePlan& plan, FrameStats& stats) {
    const DrawState counting =
        light_state(plan).without(DrawState::AddBlend | DrawState::ScissorTest |
                                  DrawState::StencilTest | DrawState::ColorWrite);
    for (std::size_t l = 0; l < plan.lights.size(); ++l) {
        const LightPass& pass = plan.lights[l];
        // A shadowed pass counted its own, through the stencil its volumes left.
        if (pass.dark || pass.count_useful_through_shadows)
            continue;
        bind_light(pass);
        draw_useful(plan, pass, useful_queries_[l], counting);
    }
    for (std::size_t l = 0; l < plan.lights.size(); ++l) {
        LightStats& light = stats.lights[l];
        if (plan.lights[l].skip == SkipReason::None)
            light.fragments_shaded = query_result(shaded_queries_[l]);
        if (!plan.lights[l].dark)
            light.fragments_useful = query_result(useful_queries_[l]);
        stats.fragments_shaded += light.fragments_shaded;
        stats.fragments_useful += light.fragments_useful;
    }
}

// The useful fragments of the light whose parameters are bound: every visible surface
// it lights, counted into `query`, through the tests `state` sets.
void BackEnd::draw_useful(const FramePlan& plan, const LightPass& pass, const gl::Query& query,
                          const DrawState& state) {
    begin_sample_count(query);
    std::vector<IndexRange> whole(1);
    for (const AmbientDraw& d : plan.ambient) {
        bind_draw(plan,
                  {d.object, -1, d.textures, d.minified, d.mirrored, d.toward_eye,
                   pass.vertex_program, pass.useful_fragment_program, false},
                  state);
        whole[0] = d.range;
        submit(whole);
    }
    glEndQuery(GL_SAMPLES_PASSED);
}

// The float sum into the target: a blit, or through the tone curve and the output
// encoding, a full-screen quad. The encoding is the program's whatever the
// destination, so GL_FRAMEBUFFER_SRGB stays off.
// The multisampled frame averaged into one sample per pixel: into the float target
// (then resolved as without samples) or into the target. GL_FRAMEBUFFER_SRGB on for
// an sRGB target, so the driver averages decoded, linear values (GL 4.4's blit
// rules; Mesa does) as the float sum is averaged and as the reference averages.
void BackEnd::resolve_samples(const FramePlan& plan, const Target& target) {
    if (plan.samples <= 1)
        return;
    DrawState s;
    s.flags = DrawState::ColorWrite | DrawState::VertexProgram | DrawState::FragmentProgram;
    if (plan.accumulation == Accumulation::DirectSrgb)
        s.flags |= DrawState::FramebufferSrgb;
    s.depth = gl::DepthTest::Off;
    s.cull = gl::Cull::Off;
    state_.apply(s); // no scissor: it would clip the blit
    const gl::MultisampleTarget& samples = multisample_[multisample_used_];
    const int width = samples.width(), height = samples.height();
    glBindFramebuffer(GL_READ_FRAMEBUFFER, samples.framebuffer());
    if (plan.accumulation == Accumulation::Float) {
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, accumulation_.framebuffer());
        glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                          GL_NEAREST);
    } else {
        const Scissor& v = target.viewport;
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.framebuffer);
        glViewport(v.x, v.y, v.width, v.height);
        glBlitFramebuffer(0, 0, width, height, v.x, v.y, v.x + width, v.y + height,
                          GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
}

void BackEnd::resolve(const FramePlan& plan, const Target& target) {
    // A multisampled Direct frame is in the target already (resolve_samples).
    if (plan.resolve == Resolve::None ||
        (plan.samples > 1 && plan.accumulation != Accumulation::Float))
        return;
    const gl::RenderTarget& source =
        plan.accumulation == Accumulation::Float ? accumulation_ : depth_copy_;
    // No scissor or stencil of a light pass: the blit, too, is clipped by the scissor.
    DrawState s;
    s.flags = DrawState::ColorWrite | DrawState::VertexProgram | DrawState::FragmentProgram;
    s.depth = gl::DepthTest::Off;
    s.cull = gl::Cull::Off;
    state_.apply(s);
    const Scissor& v = target.viewport;
    glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
    glViewport(v.x, v.y, v.width, v.height);
    if (plan.resolve == Resolve::Blit) {
        // GL_FRAMEBUFFER_SRGB is off: an sRGB copy's bytes are copied as they are.
        glBindFramebuffer(GL_READ_FRAMEBUFFER, source.framebuffer());
        glBlitFramebuffer(0, 0, source.width(), source.height(), v.x, v.y, v.x + v.width,
                          v.y + v.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
        return;
    }
    glBindProgramARB(GL_VERTEX_PROGRAM_ARB, program(plan.resolve_vertex));
    glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB, program(plan.resolve_fragment));
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, source.color_texture());
    glBegin(GL_TRIANGLE_STRIP);
    const float corners[4][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    for (const auto& uv : corners) {
        glTexCoord2f(uv[0], uv[1]);
        glVertex2f(2.0f * uv[0] - 1.0f, 2.0f * uv[1] - 1.0f);
    }
    glEnd();
    glBindTexture(GL_TEXTURE_2D, 0);
}

// Over the finished frame, in the target: the scissor outlines, then the markers and
// their names.
void BackEnd::debug_overlay(const FramePlan& plan) {
    const DebugOverlay& debug = plan.debug;
    if (!debug.shown)
        return;
    DrawState s;
    s.flags = DrawState::DepthWrite | DrawState::ColorWrite | DrawState::VertexProgram |
              DrawState::FragmentProgram;
    s.depth = gl::DepthTest::Off;
    state_.apply(s);
    glBindProgramARB(GL_VERTEX_PROGRAM_ARB, program(debug.vertex_program));
    glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB, program(debug.fragment_program));
    glBindBuffer(GL_ARRAY_BUFFER, marker_buffer_.id());
    if (!debug.scissor_lines.empty()) {
        load_matrix(GL_PROJECTION, debug.pixels_to_clip);
        load_matrix(GL_MODELVIEW, glm::dmat4(1.0));
        draw_colored(debug.scissor_lines, GL_LINES);
    }
    if (!debug.marker_points.empty()) {
        load_matrix(GL_PROJECTION, plan.projection);
        load_matrix(GL_MODELVIEW, debug.marker_modelview);
        draw_colored(debug.marker_lines, GL_LINES);
        glPointSize(9.0f);
        draw_colored(debug.marker_points, GL_POINTS);
    }
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    s.cull = gl::Cull::Off;
    state_.apply(s.without(DrawState::VertexProgram | DrawState::FragmentProgram));
    for (const DebugLabel& label : debug.labels)
        draw_text_quads({label.text}, label.x, label.y, plan.viewport.width, plan.viewport.height,
                        label.color);
}

void BackEnd::end_frame() {
    state_.apply(resting_state());
    glDisableClientState(GL_VERTEX_ARRAY);
    disable_mesh_texcoord_arrays();
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
}

// ---- binding ----

// The one binding sequence of a surface's draw: programs, the material's parameters,
// filters and textures, the object's matrices, the state (its winding), the mesh.
void BackEnd::bind_draw(const FramePlan& plan, const DrawBinding& draw, const DrawState& state) {
    glBindProgramARB(GL_VERTEX_PROGRAM_ARB, program(draw.vertex_program));
    glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB, program(draw.fragment_program));
    if (draw.material >= 0) {
        const MaterialParams& m = plan.materials[std::size_t(draw.material)];
        if (draw.material_params) {
            set_local(binding::fp_material, m.material);
            set_local(binding::fp_diffuse, m.diffuse);
            set_local(binding::fp_gloss, m.gloss);
            set_local(binding::fp_emissive, m.emissive);
            set_local(binding::fp_normal, m.normal);
            set_local(binding::fp_height, m.height);
        }
        set_min_filters(m, draw.minified);
        bind_material_textures(m, draw.textures);
    }
    bind_object(plan, draw.object);
    DrawState s = draw.mirrored ? state.with(DrawState::Clockwise) : state;
    state_.apply(draw.toward_eye ? s.with(DrawState::TowardEye) : s);
    bind_mesh(scene_->objects[static_cast<std::size_t>(draw.object)].mesh);
}

void BackEnd::bind_object(const FramePlan& plan, int object) {
    const ObjectParams& p = plan.objects[static_cast<std::size_t>(object)];
    set_rows(GL_VERTEX_PROGRAM_ARB, binding::vp_model_row, p.eye_relative_model, 3);
    set_rows(GL_VERTEX_PROGRAM_ARB, binding::vp_direction_row, p.direction, 3);
    set_rows(GL_VERTEX_PROGRAM_ARB, binding::vp_normal_row, p.normal, 3);
    set_env(GL_VERTEX_PROGRAM_ARB, binding::vp_uv_scale, p.uv_scale);
    load_matrix(GL_MODELVIEW, p.modelview);
}

// The light's parameters as the light vertex programs read them, its exposed color,
// and a spot's projection and image (white when it has none).
void BackEnd::bind_light(const LightPass& pass) {
    set_env(GL_VERTEX_PROGRAM_ARB, binding::vp_light, pass.vertex_light);
    set_env(GL_VERTEX_PROGRAM_ARB, binding::vp_vector_scale, pass.vector_scale);
    if (pass.state.type == LightType::Spot) {
        set_rows(GL_VERTEX_PROGRAM_ARB, binding::vp_spot_row, pass.spot_projection, 4);
        glActiveTexture(GL_TEXTURE0 + binding::unit_spot);
        const int image = pass.state.texture;
        glBindTexture(GL_TEXTURE_2D,
                      image >= 0 ? textures_[std::size_t(image)].id() : swatch(glm::vec3(1.0f)));
        glActiveTexture(GL_TEXTURE0);
    }
    const glm::vec4 color(pass.exposed_color, 1.0f);
    set_env(GL_FRAGMENT_PROGRAM_ARB, binding::fp_light_color, color);
    glColor4f(color.r, color.g, color.b, color.a);
}

void BackEnd::bind_material_textures(const MaterialParams& m, TextureBinding policy) {
    auto bind = [](int unit, GLenum target, GLuint id) {
        glActiveTexture(GL_TEXTURE0 + unit);
        glBindTexture(target, id);
    };
    for (const UnitBinding& unit : m.units) {
        if (unit.texture >= 0)
            bind(unit.unit, GL_TEXTURE_2D, textures_[std::size_t(unit.texture)].id());
        else if (policy == TextureBinding::EveryUnit)
            bind(unit.unit, GL_TEXTURE_2D, swatch(unit.swatch));
    }
    bind(binding::unit_attenuation, GL_TEXTURE_3D, attenuation_.id());
    glActiveTexture(GL_TEXTURE0);
}

// Trilinear for a draw whose textures may be minified, else bilinear.
void BackEnd::set_min_filters(const MaterialParams& m, bool minified) {
    if (!samples_mipmaps(settings_))
        return;
    const GLint wanted = minified ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR;
    bool changed = false;
    for (const UnitBinding& unit : m.units) {
        if (unit.texture < 0)
            continue;
        GLint& filter = min_filters_[std::size_t(unit.texture)];
        if (filter == GL_NEAREST || filter == wanted)
            continue; // a 1x1 stand-in, or already so
        // On the scratch unit, so the units the draw binds are left alone.
        glActiveTexture(GL_TEXTURE0 + binding::unit_scratch);
        glBindTexture(GL_TEXTURE_2D, textures_[std::size_t(unit.texture)].id());
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, wanted);
        filter = wanted;
        changed = true;
    }
    if (changed) {
        glBindTexture(GL_TEXTURE_2D, 0);
        glActiveTexture(GL_TEXTURE0);
    }
}

// One draw call for a list of index ranges of the bound mesh; its triangles.
std::uint64_t BackEnd::submit(const std::vector<IndexRange>& ranges) {
    counts_.clear();
    offsets_.clear();
    std::uint64_t indices = 0;
    for (const IndexRange& range : ranges) {
        counts_.push_back(static_cast<GLsizei>(range.count));
        offsets_.push_back(
            reinterpret_cast<const void*>(std::size_t(range.first) * sizeof(std::uint32_t)));
        indices += range.count;
    }
    glMultiDrawElements(GL_TRIANGLES, counts_.data(), GL_UNSIGNED_INT, offsets_.data(),
                        static_cast<GLsizei>(ranges.size()));
    return indices / 3;
}

} // namespace lanterne

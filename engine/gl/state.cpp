#include "gl/state.h"

#include <initializer_list>

namespace lanterne::gl {

namespace {

void enable(GLenum cap, bool on) {
    if (on)
        glEnable(cap);
    else
        glDisable(cap);
}

GLenum depth_func_of(DepthTest depth, bool reversed) {
    switch (depth) {
    case DepthTest::Less:
        return reversed ? GL_GREATER : GL_LESS;
    case DepthTest::Greater:
        return reversed ? GL_LESS : GL_GREATER;
    case DepthTest::Off:
    case DepthTest::LessOrEqual:
        break;
    }
    return reversed ? GL_GEQUAL : GL_LEQUAL;
}

// glPolygonOffset(0, 4) away from the eye: toward 0 when depth is reversed. Units
// alone: 4 steps of the depth buffer cover two passes' rounding of one surface. No
// slope factor: a cap seen almost edge-on (the camera inside a caster, a millimetre
// from its faces) has a depth slope so steep that one pixel's worth of it pushed the
// cap behind the floor beyond it, lines of false shadow. A decal's (TowardEye) is
// Doom 3's, (-1, -2) toward the eye; reversed depth negates both.
void set_polygon_offset(bool reversed, bool toward_eye) {
    const float sign = reversed ? -1.0f : 1.0f;
    if (toward_eye)
        glPolygonOffset(-sign, sign * -2.0f);
    else
        glPolygonOffset(0.0f, sign * 4.0f);
}

struct FaceOps {
    GLenum stencil_fail, depth_fail, depth_pass;
    bool operator==(const FaceOps& o) const {
        return stencil_fail == o.stencil_fail && depth_fail == o.depth_fail &&
               depth_pass == o.depth_pass;
    }
};
struct Ops {
    FaceOps front, back;
};

Ops ops_of(StencilOps ops) {
    switch (ops) {
    case StencilOps::Keep:
        break;
    case StencilOps::ReplaceOnPass:
        return {{GL_KEEP, GL_KEEP, GL_REPLACE}, {GL_KEEP, GL_KEEP, GL_REPLACE}};
    case StencilOps::IncrementOnPass:
        return {{GL_KEEP, GL_KEEP, GL_INCR}, {GL_KEEP, GL_KEEP, GL_INCR}};
    case StencilOps::DepthFailCount:
        return {{GL_KEEP, GL_DECR_WRAP, GL_KEEP}, {GL_KEEP, GL_INCR_WRAP, GL_KEEP}};
    case StencilOps::DepthPassCount:
        return {{GL_KEEP, GL_KEEP, GL_INCR_WRAP}, {GL_KEEP, GL_KEEP, GL_DECR_WRAP}};
    }
    return {{GL_KEEP, GL_KEEP, GL_KEEP}, {GL_KEEP, GL_KEEP, GL_KEEP}};
}

GLint integer(GLenum name) {
    GLint v = 0;
    glGetIntegerv(name, &v);
    return v;
}

} // namespace

bool DrawState::operator==(const DrawState& o) const {
    return flags == o.flags && depth == o.depth && cull == o.cull &&
           stencil_func == o.stencil_func && stencil_ref == o.stencil_ref &&
           stencil_read_mask == o.stencil_read_mask && stencil_write_mask == o.stencil_write_mask &&
           stencil_ops == o.stencil_ops;
}

void StateCache::force(const DrawState& state) {
    set(state, true);
    scissor_known_ = false;
}

void StateCache::apply(const DrawState& state) {
    set(state, false);
}

void StateCache::set(const DrawState& s, bool all) {
    const DrawState& was = current_;
    const std::uint32_t changed = all ? ~0u : s.flags ^ was.flags;
    auto flag = [&](DrawState::Flag f, GLenum cap) {
        if (changed & f)
            enable(cap, s.has(f));
    };
    flag(DrawState::AddBlend, GL_BLEND);
    flag(DrawState::StencilTest, GL_STENCIL_TEST);
    flag(DrawState::ScissorTest, GL_SCISSOR_TEST);
    flag(DrawState::FramebufferSrgb, GL_FRAMEBUFFER_SRGB);
    const std::uint32_t offsets = DrawState::PolygonOffset | DrawState::TowardEye;
    if (changed & offsets)
        enable(GL_POLYGON_OFFSET_FILL, (s.flags & offsets) != 0);
    flag(DrawState::VertexProgram, GL_VERTEX_PROGRAM_ARB);
    flag(DrawState::FragmentProgram, GL_FRAGMENT_PROGRAM_ARB);
    const bool reversed = s.has(DrawState::ReversedDepth);
    if (all)
        glBlendFunc(GL_ONE, GL_ONE);
    if (changed & DrawState::ReversedDepth) {
        // A GL without clip control never reverses, and keeps its default.
        if (reversed || has_clip_control())
            glClipControl(GL_LOWER_LEFT, reversed ? GL_ZERO_TO_ONE : GL_NEGATIVE_ONE_TO_ONE);
    }
    if (changed & (offsets | DrawState::ReversedDepth))
        set_polygon_offset(reversed, s.has(DrawState::TowardEye));
    if (changed & DrawState::DepthWrite)
        glDepthMask(s.has(DrawState::DepthWrite) ? GL_TRUE : GL_FALSE);
    if (changed & DrawState::ColorWrite) {
        const GLboolean on = s.has(DrawState::ColorWrite) ? GL_TRUE : GL_FALSE;
        glColorMask(on, on, on, on);
    }
    if (changed & DrawState::Clockwise)
        glFrontFace(s.has(DrawState::Clockwise) ? GL_CW : GL_CCW);
    if (all || (s.depth == DepthTest::Off) != (was.depth == DepthTest::Off))
        enable(GL_DEPTH_TEST, s.depth != DepthTest::Off);
    if (all)
        gl_depth_func_ = gl_cull_face_ = GL_NONE; // unknown until set
    // A test left off keeps its function in the GL, to compare against when it is
    // turned on again.
    if (s.depth != DepthTest::Off && depth_func_of(s.depth, reversed) != gl_depth_func_) {
        gl_depth_func_ = depth_func_of(s.depth, reversed);
        glDepthFunc(gl_depth_func_);
    }
    if (all || (s.cull == Cull::Off) != (was.cull == Cull::Off))
        enable(GL_CULL_FACE, s.cull != Cull::Off);
    const GLenum face = s.cull == Cull::Front ? GL_FRONT : GL_BACK;
    if (s.cull != Cull::Off && face != gl_cull_face_) {
        gl_cull_face_ = face;
        glCullFace(face);
    }
    if (all || s.stencil_func != was.stencil_func || s.stencil_ref != was.stencil_ref ||
        s.stencil_read_mask != was.stencil_read_mask)
        glStencilFunc(s.stencil_func, s.stencil_ref, s.stencil_read_mask);
    if (all || s.stencil_write_mask != was.stencil_write_mask)
        glStencilMask(s.stencil_write_mask);
    if (all || s.stencil_ops != was.stencil_ops) {
        const Ops ops = ops_of(s.stencil_ops);
        glStencilOpSeparate(GL_FRONT, ops.front.stencil_fail, ops.front.depth_fail,
                            ops.front.depth_pass);
        glStencilOpSeparate(GL_BACK, ops.back.stencil_fail, ops.back.depth_fail,
                            ops.back.depth_pass);
    }
    current_ = s;
}

void StateCache::scissor(const ScissorRect& rect) {
    if (scissor_known_ && rect == scissor_)
        return;
    glScissor(rect.x, rect.y, rect.width, rect.height);
    scissor_ = rect;
    scissor_known_ = true;
}

bool has_clip_control() {
    return GLEW_VERSION_4_5 || GLEW_ARB_clip_control;
}

DrawState read_draw_state() {
    DrawState s;
    s.flags = 0;
    auto flag = [&](DrawState::Flag f, bool on) {
        if (on)
            s.flags |= f;
    };
    flag(DrawState::AddBlend, glIsEnabled(GL_BLEND) == GL_TRUE);
    flag(DrawState::StencilTest, glIsEnabled(GL_STENCIL_TEST) == GL_TRUE);
    flag(DrawState::ScissorTest, glIsEnabled(GL_SCISSOR_TEST) == GL_TRUE);
    flag(DrawState::FramebufferSrgb, glIsEnabled(GL_FRAMEBUFFER_SRGB) == GL_TRUE);
    if (glIsEnabled(GL_POLYGON_OFFSET_FILL) == GL_TRUE) {
        GLfloat factor = 0.0f;
        glGetFloatv(GL_POLYGON_OFFSET_FACTOR, &factor);
        flag(factor != 0.0f ? DrawState::TowardEye : DrawState::PolygonOffset, true);
    }
    flag(DrawState::VertexProgram, glIsEnabled(GL_VERTEX_PROGRAM_ARB) == GL_TRUE);
    flag(DrawState::FragmentProgram, glIsEnabled(GL_FRAGMENT_PROGRAM_ARB) == GL_TRUE);
    GLboolean mask[4] = {GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE};
    glGetBooleanv(GL_DEPTH_WRITEMASK, mask);
    flag(DrawState::DepthWrite, mask[0] == GL_TRUE);
    glGetBooleanv(GL_COLOR_WRITEMASK, mask);
    flag(DrawState::ColorWrite, mask[0] == GL_TRUE && mask[3] == GL_TRUE);
    flag(DrawState::Clockwise, integer(GL_FRONT_FACE) == GL_CW);
    const bool reversed = has_clip_control() && integer(GL_CLIP_DEPTH_MODE) == GL_ZERO_TO_ONE;
    flag(DrawState::ReversedDepth, reversed);
    // Any other function (GL_EQUAL, GL_ALWAYS) reads as none of the tests.
    s.depth = DepthTest(0xFF);
    if (glIsEnabled(GL_DEPTH_TEST) != GL_TRUE)
        s.depth = DepthTest::Off;
    else
        for (DepthTest test : {DepthTest::LessOrEqual, DepthTest::Less, DepthTest::Greater})
            if (GLenum(integer(GL_DEPTH_FUNC)) == depth_func_of(test, reversed))
                s.depth = test;
    if (glIsEnabled(GL_CULL_FACE) != GL_TRUE)
        s.cull = Cull::Off;
    else
        s.cull = integer(GL_CULL_FACE_MODE) == GL_FRONT ? Cull::Front : Cull::Back;
    s.stencil_func = GLenum(integer(GL_STENCIL_FUNC));
    s.stencil_ref = std::uint8_t(integer(GL_STENCIL_REF));
    s.stencil_read_mask = std::uint8_t(integer(GL_STENCIL_VALUE_MASK));
    s.stencil_write_mask = std::uint8_t(integer(GL_STENCIL_WRITEMASK));
    const FaceOps front{GLenum(integer(GL_STENCIL_FAIL)),
                        GLenum(integer(GL_STENCIL_PASS_DEPTH_FAIL)),
                        GLenum(integer(GL_STENCIL_PASS_DEPTH_PASS))};
    const FaceOps back{GLenum(integer(GL_STENCIL_BACK_FAIL)),
                       GLenum(integer(GL_STENCIL_BACK_PASS_DEPTH_FAIL)),
                       GLenum(integer(GL_STENCIL_BACK_PASS_DEPTH_PASS))};
    s.stencil_ops = StencilOps(0xFF); // none of them, unless one matches
    for (StencilOps ops : {StencilOps::Keep, StencilOps::ReplaceOnPass, StencilOps::IncrementOnPass,
                           StencilOps::DepthFailCount, StencilOps::DepthPassCount})
        if (ops_of(ops).front == front && ops_of(ops).back == back)
            s.stencil_ops = ops;
    return s;
}

ScissorRect read_scissor() {
    GLint box[4] = {0, 0, 0, 0};
    glGetIntegerv(GL_SCISSOR_BOX, box);
    return {box[0], box[1], box[2], box[3]};
}

} // namespace lanterne::gl

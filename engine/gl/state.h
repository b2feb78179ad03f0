// The fixed-function state the passes set, in one place (Doom 3's GL_State): a
// draw asks for the whole state it needs as a value, and the cache changes only
// what differs from the last one, so no stage restores what it changed by hand and
// none inherits what the previous stage forgot.
#pragma once

#include <GL/glew.h>

#include <cstdint>

namespace lanterne::gl {

// What a stencil test does on stencil fail, depth fail and depth pass, per face.
enum class StencilOps : std::uint8_t {
    Keep,
    ReplaceOnPass,
    IncrementOnPass,
    // Shadow volumes (Carmack's reverse): behind the surface, leaving a volume
    // counts up and entering counts down.
    DepthFailCount,
    // In front of it: entering counts up, leaving counts down.
    DepthPassCount,
};

// Named for standard depth, where nearer is less. With DrawState::ReversedDepth the
// GL function is the mirror (Less is GL_GREATER), so each test keeps its meaning.
enum class DepthTest : std::uint8_t { Off, LessOrEqual, Less, Greater };
enum class Cull : std::uint8_t { Off, Back, Front };

struct DrawState {
    // One bit each.
    enum Flag : std::uint32_t {
        AddBlend = 1u << 0, // GL_ONE, GL_ONE
        DepthWrite = 1u << 1,
        ColorWrite = 1u << 2,
        StencilTest = 1u << 3,
        ScissorTest = 1u << 4,
        // 1u << 5: depth clamping, which no pass needs since the far plane is at
        // infinity (README: Depth range).
        FramebufferSrgb = 1u << 6,
        PolygonOffset = 1u << 7, // glPolygonOffset(0, 4): 4 depth steps away from the eye
        Clockwise = 1u << 8,     // fronts wound clockwise (a mirrored transform)
        VertexProgram = 1u << 9,
        FragmentProgram = 1u << 10,
        // Clip depth 0 to 1 (glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE)), nearer is
        // greater: the depth functions mirrored and the polygon offset negated, so
        // that it still pushes away from the eye (README: Depth range).
        ReversedDepth = 1u << 11,
        // glPolygonOffset(-1, -2): toward the eye, a decal's (Material::polygon_offset).
        // Not with PolygonOffset.
        TowardEye = 1u << 12,
    };
    std::uint32_t flags = DepthWrite | ColorWrite;
    DepthTest depth = DepthTest::LessOrEqual;
    Cull cull = Cull::Back;
    GLenum stencil_func = GL_ALWAYS;
    std::uint8_t stencil_ref = 0;
    std::uint8_t stencil_read_mask = 0xFF;
    std::uint8_t stencil_write_mask = 0xFF;
    StencilOps stencil_ops = StencilOps::Keep;

    bool has(Flag f) const { return (flags & f) != 0; }
    DrawState with(std::uint32_t f) const {
        DrawState s = *this;
        s.flags |= f;
        return s;
    }
    DrawState without(std::uint32_t f) const {
        DrawState s = *this;
        s.flags &= ~f;
        return s;
    }
    bool operator==(const DrawState& o) const;
    bool operator!=(const DrawState& o) const { return !(*this == o); }
};

struct ScissorRect {
    int x = 0, y = 0, width = 0, height = 0;
    bool operator==(const ScissorRect& o) const {
        return x == o.x && y == o.y && width == o.width && height == o.height;
    }
};

class StateCache {
  public:
    // Sets every piece, whatever the GL holds: at the start of a frame, since code
    // outside the back end (the player's overlay) changes the state behind the cache.
    void force(const DrawState& state);
    // Changes only what differs from the state last applied.
    void apply(const DrawState& state);
    void scissor(const ScissorRect& rect);
    const DrawState& current() const { return current_; }
    const ScissorRect& current_scissor() const { return scissor_; }

  private:
    void set(const DrawState& state, bool all);
    DrawState current_;
    ScissorRect scissor_;
    bool scissor_known_ = false;
    GLenum gl_depth_func_ = GL_NONE, gl_cull_face_ = GL_NONE;
};

// Whether the GL can set clip depth 0 to 1 (ARB_clip_control, core in 4.5), which
// DrawState::ReversedDepth needs.
bool has_clip_control();

// The state as the GL holds it now (for tests: the cache's view must match it).
DrawState read_draw_state();
ScissorRect read_scissor();

} // namespace lanterne::gl

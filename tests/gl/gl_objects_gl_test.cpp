// Contracts of the GL owners, as Magnum tests its wrappers: an empty owner
// needs no context (it is made, moved and destroyed without a GL call), a move
// leaves the source empty and hands the name over, a move onto an owner frees
// the name it held, and a failed creation leaves no half-made object.
#include "support/gl_support.h"

#include "gl/gl.h"

#include <utility>

namespace lanterne::test {
namespace {

// A deleter that counts instead of calling GL: the contract of Handle itself.
int deletions = 0;
GLuint last_deleted = 0;
void counting_delete(GLuint id) {
    ++deletions;
    last_deleted = id;
}
using Counted = gl::Handle<counting_delete>;

TEST(GlOwners, AnEmptyOwnerDeletesNothing) {
    deletions = 0;
    {
        Counted empty;
        Counted moved(std::move(empty));
        Counted assigned;
        assigned = std::move(moved);
        EXPECT_FALSE(empty);
        EXPECT_FALSE(moved);
        EXPECT_FALSE(assigned);
        EXPECT_EQ(assigned.id(), 0u);
    }
    EXPECT_EQ(deletions, 0);
}

TEST(GlOwners, AMoveLeavesTheSourceEmptyAndDeletesOnce) {
    deletions = 0;
    {
        Counted a(7);
        Counted b(std::move(a));
        EXPECT_EQ(a.id(), 0u);
        EXPECT_EQ(b.id(), 7u);
        Counted c(9);
        c = std::move(b); // frees 9, takes 7
        EXPECT_EQ(deletions, 1);
        EXPECT_EQ(last_deleted, 9u);
        EXPECT_EQ(b.id(), 0u);
        EXPECT_EQ(c.id(), 7u);
        c = std::move(c); // self-move keeps the name
        EXPECT_EQ(c.id(), 7u);
        EXPECT_EQ(deletions, 1);
    }
    EXPECT_EQ(deletions, 2);
    EXPECT_EQ(last_deleted, 7u);
}

TEST(GlOwners, TheRealOwnersFreeTheirNames) {
    GLuint name = 0;
    {
        gl::Buffer buffer = gl::make_buffer(GL_ARRAY_BUFFER, "abcd", 4);
        ASSERT_TRUE(buffer);
        name = buffer.id();
        EXPECT_TRUE(glIsBuffer(name));
        gl::Buffer other(std::move(buffer));
        EXPECT_FALSE(buffer);
        EXPECT_EQ(other.id(), name);
    }
    EXPECT_FALSE(glIsBuffer(name));
    gl::Query query = gl::make_query();
    EXPECT_TRUE(query);
    EXPECT_EQ(gl::take_error(), GLenum(GL_NO_ERROR));
}

TEST(GlOwners, AFailedRenderTargetIsEmpty) {
    GLint largest = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &largest);
    for (const auto& [w, h] : {std::pair<int, int>{0, 16}, {16, -1}, {largest + 1, 4}}) {
        SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
        gl::RenderTarget target;
        ASSERT_TRUE(target.create(8, 8, GL_RGBA8, nullptr));
        std::string error;
        EXPECT_FALSE(target.create(w, h, GL_RGBA8, &error));
        EXPECT_NE(error.find("cannot create a"), std::string::npos) << error;
        EXPECT_EQ(target.width(), 0);
        EXPECT_EQ(target.height(), 0);
        EXPECT_EQ(target.framebuffer(), 0u);
        EXPECT_EQ(target.color_texture(), 0u);
        EXPECT_EQ(gl::take_error(), GLenum(GL_NO_ERROR)) << "the failure left a GL error queued";
    }
}

TEST(GlOwners, AFailedProgramIsEmptyAndLeavesNoError) {
    gl::ProgramError error;
    gl::ArbProgram program = gl::compile_arb_program(
        GL_FRAGMENT_PROGRAM_ARB, "!!ARBfp1.0\nMOVE x;\nEND\n", "bad.fp", &error);
    EXPECT_FALSE(program);
    EXPECT_EQ(error.line, 2);
    EXPECT_EQ(gl::take_error(), GLenum(GL_NO_ERROR));
}

} // namespace
} // namespace lanterne::test

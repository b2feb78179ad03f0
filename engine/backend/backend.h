// What the back end offers beside BackEnd (back_end.h): the capability check of the
// current context and text drawn over the frame.
#pragma once

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace lanterne {

// What the current context lacks for the pipeline, one line each, all of them:
// the required extensions, then every device limit the passes rely on (program
// parameter slots, texture units and coordinate sets from bindings.h) that it
// does not meet. Empty when the pipeline can run.
std::vector<std::string> missing_gl_capabilities();

// The largest texture side the back end uploads as it is (larger ones are downscaled
// to fit): RenderSettings::max_texture_size (0: none) within GL_MAX_TEXTURE_SIZE.
// Needs a current context. The reference takes it (ReferenceOptions::
// texture_side_limit) so that an error figure measures the pipeline, not the downscale.
int texture_side_limit(int max_texture_size);

// Text in the top-left corner of the bound framebuffer (the player's status and
// errors), drawn over whatever is there. `width`/`height`: the viewport in pixels.
void draw_text_overlay(const std::vector<std::string>& lines, int width, int height,
                       glm::vec3 color = glm::vec3(1.0f));
// The same at (`x`, `y`) pixels from the top-left corner (a light's name beside its
// marker); returns the height the lines took, in pixels.
float draw_text_at(const std::vector<std::string>& lines, float x, float y, int width, int height,
                   glm::vec3 color = glm::vec3(1.0f));
// Text laid out to fit a window, for the player's overlay: a block of lines in one colour.
struct TextBlock {
    std::vector<std::string> lines;
    glm::vec3 color{1.0f};
};
// `lines` word-wrapped to `columns` glyphs: a line breaks at its last space that
// fits, a word longer than a line is broken where the line ends, and a broken line
// goes on indented as it began plus two. Context-free (the tests call it).
std::vector<std::string> wrap_lines(const std::vector<std::string>& lines, std::size_t columns);
// The blocks wrapped to a `width` x `height` pixel window from the overlay's margin:
// at the overlay's scale (2) when they fit its height, else at 1; lines that fit
// neither are cut, the last one saying how many (the terminal has them all).
// `columns` and `rows`: the glyphs a line and the lines the window holds at `scale`.
struct TextLayout {
    std::vector<TextBlock> blocks;
    float scale = 2.0f;
    std::size_t columns = 0, rows = 0;
};
TextLayout layout_text(const std::vector<TextBlock>& blocks, int width, int height);
// The blocks as layout_text lays them out, top-left, on a dark translucent backdrop
// (one box around each block) so that they read over any frame.
void draw_text_panel(const std::vector<TextBlock>& blocks, int width, int height);

// The text's quads alone, in the state the caller set (fixed function, no depth
// test, no culling): the back end's debug overlay.
void draw_text_quads(const std::vector<std::string>& lines, float x, float y, int width, int height,
                     glm::vec3 color);

} // namespace lanterne

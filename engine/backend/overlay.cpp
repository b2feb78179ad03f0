#include "frontend/frontend.h"

#include "backend/backend.h"
#include "gl/gl.h"

#include <stb_easy_font.h>

#include <algorithm>

namespace lanterne {

namespace {

// The font is drawn at twice its pixel size, for a readable overlay on large screens.
constexpr float overlay_scale = 2.0f;
constexpr float line_height = 12.0f; // font units
// The widest advance of stb_easy_font's printable ASCII but '@' (9): 7 font units.
// A line of `columns` glyphs fits in `columns` * 7 units whatever its letters.
constexpr float glyph_advance = 7.0f;
// From the window's edges to the text, in pixels; the backdrop reaches half of it.
constexpr float margin = 12.0f, backdrop_pad = 6.0f;

std::size_t leading_spaces(const std::string& line) {
    std::size_t n = line.find_first_not_of(' ');
    return n == std::string::npos ? 0 : n;
}

// One line wrapped into `out`.
void wrap_line(const std::string& line, std::size_t columns, std::vector<std::string>& out) {
    if (line.size() <= columns) {
        out.push_back(line);
        return;
    }
    // Continued lines are indented as the line began plus two, within half a line.
    const std::string indent(std::min(leading_spaces(line) + 2, columns / 2), ' ');
    std::string rest = line;
    bool first = true;
    while (!rest.empty()) {
        const std::string prefix = first ? "" : indent;
        const std::size_t room = columns - prefix.size();
        if (rest.size() <= room) {
            out.push_back(prefix + rest);
            break;
        }
        // The last space that fits (not the indentation's), else a hard break.
        std::size_t cut = rest.rfind(' ', room);
        const std::size_t begin = first ? leading_spaces(rest) : 0;
        if (cut == std::string::npos || cut <= begin)
            cut = room;
        std::string head = rest.substr(0, cut);
        head.erase(head.find_last_not_of(' ') + 1);
        out.push_back(prefix + head);
        const std::size_t next = rest.find_first_not_of(' ', cut);
        rest = next == std::string::npos ? "" : rest.substr(next);
        first = false;
    }
}

// The layout at `scale`: every line wrapped, none cut.
TextLayout wrapped_at(const std::vector<TextBlock>& blocks, int width, int height, float scale) {
    TextLayout layout;
    layout.scale = scale;
    const double usable_x = std::max(0.0, double(width) - 2.0 * margin);
    const double usable_y = std::max(0.0, double(height) - 2.0 * margin);
    layout.columns = std::max<std::size_t>(1, std::size_t(usable_x / (glyph_advance * scale)));
    layout.rows = std::max<std::size_t>(1, std::size_t(usable_y / (line_height * scale)));
    for (const TextBlock& b : blocks)
        if (!b.lines.empty())
            layout.blocks.push_back({wrap_lines(b.lines, layout.columns), b.color});
    return layout;
}

std::size_t line_count(const TextLayout& layout) {
    std::size_t n = 0;
    for (const TextBlock& b : layout.blocks)
        n += b.lines.size();
    return n;
}

// The lines past `rows` cut, the last kept saying how many went.
void cut_to_rows(TextLayout& layout) {
    const std::size_t total = line_count(layout);
    if (total <= layout.rows)
        return;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < layout.blocks.size(); ++i) {
        std::vector<std::string>& lines = layout.blocks[i].lines;
        if (kept + lines.size() < layout.rows) {
            kept += lines.size();
            continue;
        }
        lines.resize(layout.rows - kept - 1);
        std::string more = "... " + std::to_string(total - layout.rows + 1) + " more lines";
        lines.push_back(more.substr(0, layout.columns));
        layout.blocks.resize(i + 1);
        return;
    }
}

} // namespace

std::vector<std::string> wrap_lines(const std::vector<std::string>& lines, std::size_t columns) {
    std::vector<std::string> out;
    columns = std::max<std::size_t>(columns, 1);
    for (const std::string& line : lines)
        wrap_line(line, columns, out);
    return out;
}

TextLayout layout_text(const std::vector<TextBlock>& blocks, int width, int height) {
    TextLayout layout = wrapped_at(blocks, width, height, overlay_scale);
    if (line_count(layout) > layout.rows)
        layout = wrapped_at(blocks, width, height, 1.0f);
    cut_to_rows(layout);
    return layout;
}

namespace {

// The projection of window pixels at `scale` font units, y down.
void pixel_projection(int width, int height, float scale) {
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0.0, width / scale, height / scale, 0.0, -1.0, 1.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
}

void draw_lines(const std::vector<std::string>& lines, float x, float y, int width, int height,
                glm::vec3 color, float font_scale);

// A dark translucent box behind `lines` drawn at (`x`, `y`) pixels and `scale`.
void draw_backdrop(const std::vector<std::string>& lines, float x, float y, int width, int height,
                   float scale) {
    float widest = 0.0f;
    for (const std::string& line : lines) {
        std::vector<char> text(line.begin(), line.end());
        text.push_back('\0');
        widest = std::max(widest, float(stb_easy_font_width(text.data())) * scale);
    }
    const float x0 = x - backdrop_pad, y0 = y - backdrop_pad;
    const float x1 = x + widest + backdrop_pad, y1 = y + float(lines.size()) * line_height * scale;
    pixel_projection(width, height, 1.0f);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glColor4f(0.0f, 0.0f, 0.0f, 0.65f);
    glBegin(GL_QUADS);
    glVertex2f(x0, y0);
    glVertex2f(x1, y0);
    glVertex2f(x1, y1);
    glVertex2f(x0, y1);
    glEnd();
    glDisable(GL_BLEND);
}

} // namespace

void draw_text_panel(const std::vector<TextBlock>& blocks, int width, int height) {
    if (width <= 0 || height <= 0)
        return;
    const TextLayout layout = layout_text(blocks, width, height);
    // The state of the frame's passes is theirs: put back as it was.
    glPushAttrib(GL_ENABLE_BIT | GL_COLOR_BUFFER_BIT | GL_CURRENT_BIT);
    glDisable(GL_VERTEX_PROGRAM_ARB);
    glDisable(GL_FRAGMENT_PROGRAM_ARB);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_TEXTURE_2D);
    float y = margin;
    for (const TextBlock& b : layout.blocks) {
        draw_backdrop(b.lines, margin, y, width, height, layout.scale);
        draw_lines(b.lines, margin, y, width, height, b.color, layout.scale);
        y += float(b.lines.size()) * line_height * layout.scale;
    }
    glPopAttrib();
}

void draw_text_quads(const std::vector<std::string>& lines, float x, float y, int width, int height,
                     glm::vec3 color) {
    draw_lines(lines, x, y, width, height, color, overlay_scale);
}

namespace {

void draw_lines(const std::vector<std::string>& lines, float x, float y, int width, int height,
                glm::vec3 color, float font_scale) {
    if (lines.empty() || width <= 0 || height <= 0)
        return;
    // stb_easy_font emits quads of 16-byte vertices: x, y, z floats and RGBA bytes.
    std::vector<char> quads;
    int quad_count = 0;
    unsigned char rgba[4] = {static_cast<unsigned char>(color.r * 255.0f),
                             static_cast<unsigned char>(color.g * 255.0f),
                             static_cast<unsigned char>(color.b * 255.0f), 255};
    float line_y = y / font_scale;
    for (const std::string& line : lines) {
        std::vector<char> text(line.begin(), line.end());
        text.push_back('\0');
        std::size_t offset = quads.size();
        quads.resize(offset + 16 * 4 * 4 * (line.size() + 1) * 4);
        int n = stb_easy_font_print(x / font_scale, line_y, text.data(), rgba,
                                    quads.data() + offset, static_cast<int>(quads.size() - offset));
        quads.resize(offset + std::size_t(n) * 4 * 16);
        quad_count += n;
        line_y += line_height;
    }
    pixel_projection(width, height, font_scale);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, 16, quads.data());
    glColorPointer(4, GL_UNSIGNED_BYTE, 16, quads.data() + 12);
    glDrawArrays(GL_QUADS, 0, quad_count * 4);
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
}

} // namespace

float draw_text_at(const std::vector<std::string>& lines, float x, float y, int width, int height,
                   glm::vec3 color) {
    if (lines.empty() || width <= 0 || height <= 0)
        return 0.0f;
    glDisable(GL_VERTEX_PROGRAM_ARB);
    glDisable(GL_FRAGMENT_PROGRAM_ARB);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    draw_text_quads(lines, x, y, width, height, color);
    glEnable(GL_DEPTH_TEST);
    return float(lines.size()) * line_height * overlay_scale;
}

void draw_text_overlay(const std::vector<std::string>& lines, int width, int height,
                       glm::vec3 color) {
    draw_text_at(lines, 12.0f, 12.0f, width, height, color);
}

} // namespace lanterne

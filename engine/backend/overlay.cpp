#include "frontend/frontend.h"

#include "backend/backend.h"
#include "gl/gl.h"

#include <stb_easy_font.h>

namespace lanterne {

namespace {

// The font is drawn at twice its pixel size, for a readable overlay on large screens.
constexpr float font_scale = 2.0f;
constexpr float line_height = 12.0f; // font units

} // namespace

void draw_text_quads(const std::vector<std::string>& lines, float x, float y, int width, int height,
                     glm::vec3 color) {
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
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0.0, width / font_scale, height / font_scale, 0.0, -1.0, 1.0); // y down
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, 16, quads.data());
    glColorPointer(4, GL_UNSIGNED_BYTE, 16, quads.data() + 12);
    glDrawArrays(GL_QUADS, 0, quad_count * 4);
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
}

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
    return float(lines.size()) * line_height * font_scale;
}

void draw_text_overlay(const std::vector<std::string>& lines, int width, int height,
                       glm::vec3 color) {
    draw_text_at(lines, 12.0f, 12.0f, width, height, color);
}

} // namespace lanterne

// The procedural textures of content/textures: a stone wall (material and
// height, normal maps in both conventions), an emissive panel, floor tiles'
// height and a spot light's window gobo. Computed in double precision and
// rounded to 8 bits once, at the end.
#include "content/content.h"
#include "content/noise.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace lanterne::content {

namespace {

using namespace noise;

constexpr int kSize = 256;

struct Rgb {
    double r = 0, g = 0, b = 0;
};

struct Img {
    int w = 0, h = 0;
    std::vector<double> px; // 3 channels, rows top to bottom
    Img(int width, int height)
        : w(width), h(height), px(static_cast<std::size_t>(width) * height * 3, 0.0) {}
    double* at(int x, int y) { return &px[(static_cast<std::size_t>(y) * w + x) * 3]; }
    void set(int x, int y, double r, double g, double b) {
        double* p = at(x, y);
        p[0] = r;
        p[1] = g;
        p[2] = b;
    }
    void set(int x, int y, const Rgb& c) { set(x, y, c.r, c.g, c.b); }
};

struct Field { // one channel, wraps
    int w = 0, h = 0;
    std::vector<double> v;
    Field(int width, int height)
        : w(width), h(height), v(static_cast<std::size_t>(width) * height, 0.0) {}
    double& at(int x, int y) { return v[static_cast<std::size_t>(y) * w + x]; }
    double get(int x, int y) const {
        return v[static_cast<std::size_t>(wrapi(y, h)) * w + wrapi(x, w)];
    }
};

TextureFile texture_file(const char* file, const Img& img) {
    TextureFile t;
    t.file = file;
    t.width = img.w;
    t.height = img.h;
    t.rgb.resize(static_cast<std::size_t>(img.w) * img.h * 3);
    for (std::size_t i = 0; i < t.rgb.size(); ++i)
        t.rgb[i] = static_cast<std::uint8_t>(std::lround(clamp01(img.px[i]) * 255.0));
    return t;
}

Img gray(const Field& f) {
    Img img(f.w, f.h);
    for (int y = 0; y < f.h; ++y)
        for (int x = 0; x < f.w; ++x) {
            double v = f.get(x, y);
            img.set(x, y, v, v, v);
        }
    return img;
}

// Tangent-space normal map (OpenGL convention) by central differences with wrap:
// u to the right, v upward (row index decreasing = +v).
Img normal_from_height(const Field& h, double k) {
    Img img(h.w, h.h);
    for (int y = 0; y < h.h; ++y)
        for (int x = 0; x < h.w; ++x) {
            double du = (h.get(x + 1, y) - h.get(x - 1, y)) * 0.5;
            double dv = (h.get(x, y - 1) - h.get(x, y + 1)) * 0.5;
            glm::dvec3 n = glm::normalize(glm::dvec3(-du * k, -dv * k, 1.0));
            img.set(x, y, n.x * 0.5 + 0.5, n.y * 0.5 + 0.5, n.z * 0.5 + 0.5);
        }
    return img;
}

// The DirectX convention: v downward.
Img flip_green(Img normal) {
    for (int y = 0; y < normal.h; ++y)
        for (int x = 0; x < normal.w; ++x)
            normal.at(x, y)[1] = 1.0 - normal.at(x, y)[1];
    return normal;
}

// ---- stone wall ----

struct Stone {
    int id = -1;       // unique per stone, -1 in mortar
    double inside = 0; // distance inside the stone's rounded outline (pixels), < 0 in mortar
    double cx = 0, cy = 0, hw = 1, hh = 1; // center and half extent, in the warped frame
};

struct StoneRow {
    int offset = 0;
    std::vector<int> block_start;  // block boundaries from 0 to kSize
    std::vector<bool> block_split; // block split in two stacked stones
};

struct StoneLayout {
    std::vector<int> row_start; // kSize-periodic, row_start[0] == 0, size rows + 1
    std::vector<StoneRow> rows;
};

std::vector<int> row_starts(int rows, std::uint32_t seed) {
    std::vector<double> wts;
    double total = 0;
    for (int r = 0; r < rows; ++r) {
        double w = 0.75 + 0.5 * rnd(static_cast<std::uint32_t>(r), 0, seed);
        wts.push_back(w);
        total += w;
    }
    double acc = 0;
    std::vector<int> starts{0};
    for (int r = 0; r < rows; ++r) {
        acc += wts[r];
        starts.push_back(static_cast<int>(std::lround(acc / total * kSize)));
    }
    starts.back() = kSize;
    return starts;
}

StoneRow stone_row(int r, std::uint32_t seed) {
    const std::uint32_t ru = static_cast<std::uint32_t>(r);
    StoneRow row;
    row.offset = static_cast<int>(rnd(ru, 1, seed) * kSize);
    int n = 3 + static_cast<int>(rnd(ru, 2, seed) * 2.0); // 3 or 4
    std::vector<double> bw;
    double bt = 0;
    for (int b = 0; b < n; ++b) {
        double w = 0.6 + 0.8 * rnd(ru, 10U + static_cast<std::uint32_t>(b), seed);
        bw.push_back(w);
        bt += w;
    }
    row.block_start.push_back(0);
    double a = 0;
    for (int b = 0; b < n; ++b) {
        a += bw[b];
        row.block_start.push_back(static_cast<int>(std::lround(a / bt * kSize)));
        // Wide blocks are sometimes two stacked stones.
        double width = bw[b] / bt * kSize;
        row.block_split.push_back(width > 70.0 &&
                                  rnd(ru, 30U + static_cast<std::uint32_t>(b), seed) < 0.45);
    }
    row.block_start.back() = kSize;
    return row;
}

StoneLayout make_stone_layout() {
    const int rows = 5;
    const std::uint32_t seed = 11;
    StoneLayout layout;
    layout.row_start = row_starts(rows, seed);
    for (int r = 0; r < rows; ++r)
        layout.rows.push_back(stone_row(r, seed));
    return layout;
}

double rounded_box_inside(double px, double py, double hx, double hy, double radius) {
    // Signed distance to a rounded box centered at the origin, negated (inside > 0).
    radius = std::min(radius, std::min(hx, hy));
    double qx = std::fabs(px) - (hx - radius), qy = std::fabs(py) - (hy - radius);
    double outside =
        std::sqrt(std::max(qx, 0.0) * std::max(qx, 0.0) + std::max(qy, 0.0) * std::max(qy, 0.0));
    double inner = std::min(std::max(qx, qy), 0.0);
    return -(outside + inner - radius);
}

Stone stone_at(const StoneLayout& layout, double x, double y) {
    const std::uint32_t seed = 23;
    y = wrapd(y, kSize);
    int rows = static_cast<int>(layout.row_start.size()) - 1;
    int r = 0;
    while (r + 1 < rows && y >= layout.row_start[r + 1])
        ++r;
    const StoneRow& row = layout.rows[r];
    double y0 = layout.row_start[r], y1 = layout.row_start[r + 1];
    double xl = wrapd(x - row.offset, kSize);
    const auto& bs = row.block_start;
    int b = 0;
    while (b + 2 < static_cast<int>(bs.size()) && xl >= bs[b + 1])
        ++b;
    double x0 = bs[b], x1 = bs[b + 1];
    int sub = 0;
    if (row.block_split[b]) {
        // Split horizontally (two stacked stones) at a hashed height.
        double t =
            0.4 + 0.2 * rnd(static_cast<std::uint32_t>(r), static_cast<std::uint32_t>(b), 91);
        double ym = y0 + (y1 - y0) * t;
        if (y < ym) {
            y1 = ym;
        } else {
            y0 = ym;
            sub = 1;
        }
    }
    Stone s;
    s.id = r * 64 + b * 2 + sub;
    std::uint32_t sid = static_cast<std::uint32_t>(s.id);
    double mortar = 2.2 + 1.6 * rnd(sid, 1, seed);
    double radius = 3.0 + 6.0 * rnd(sid, 2, seed);
    s.cx = (x0 + x1) * 0.5;
    s.cy = (y0 + y1) * 0.5;
    s.hw = (x1 - x0) * 0.5 - mortar;
    s.hh = (y1 - y0) * 0.5 - mortar;
    s.inside = rounded_box_inside(xl - s.cx, y - s.cy, s.hw, s.hh, radius);
    s.cx = xl - s.cx; // keep the local position for per-stone gradients
    s.cy = y - s.cy;
    return s;
}

// What the three stone maps share at one pixel.
struct StonePixel {
    Stone stone;
    std::uint32_t sid = 0;
    double inside = 0;  // Stone::inside with the edges chipped
    double pit = 0;     // small pits in the stone surface
    double profile = 0; // 0 at the outline to 1 inside the bevel
    double joint = 0;   // antialiased: 0 in the mortar, 1 on the stone
};

StonePixel stone_pixel(const StoneLayout& layout, int x, int y) {
    StonePixel p;
    // Irregular joints: warp the lookup with low-frequency noise.
    double wx = x + 5.0 * (fbm(x, y, kSize, 8, 3, 101) - 0.5) * 2.0;
    double wy = y + 4.0 * (fbm(x, y, kSize, 8, 3, 202) - 0.5) * 2.0;
    p.stone = stone_at(layout, wx, wy);
    p.sid = static_cast<std::uint32_t>(p.stone.id);
    double chip = (fbm(x, y, kSize, 32, 3, 303) - 0.5) * 4.0;
    p.inside = p.stone.inside + chip;
    p.pit = smoothstep(0.75, 0.87, fbm(x, y, kSize, 32, 2, 707));
    double bevel = 7.0 + 4.0 * rnd(p.sid, 6, 7);
    double e = clamp01(p.inside / bevel);
    p.profile = 1.0 - (1.0 - e) * (1.0 - e); // rounded edge
    p.joint = smoothstep(-0.7, 0.7, p.inside);
    return p;
}

double stone_height(const StonePixel& p, int x, int y) {
    const Stone& s = p.stone;
    const std::uint32_t sid = p.sid;
    double mortar_h = 0.08 + 0.06 * fbm(x, y, kSize, 64, 2, 404);
    double tilt_x = (rnd(sid, 3, 7) - 0.5) * 0.10 / std::max(1.0, s.hw);
    double tilt_y = (rnd(sid, 4, 7) - 0.5) * 0.10 / std::max(1.0, s.hh);
    double surf = 0.80 + 0.10 * (rnd(sid, 5, 7) - 0.5) +
                  0.14 * (fbm(x, y, kSize, 16, 4, 505 + sid) - 0.5) + tilt_x * s.cx +
                  tilt_y * s.cy + 0.03 * (fbm(x, y, kSize, 128, 1, 606) - 0.5);
    surf -= 0.10 * p.pit;
    surf = std::min(1.0, std::max(0.62, surf));
    return p.inside > 0.0 ? mix(mortar_h, surf, p.profile) : mortar_h;
}

// Albedo only, no shading.
Rgb stone_diffuse(const StonePixel& p, int x, int y) {
    static const double palette[6][3] = {
        {0.56, 0.54, 0.50}, {0.60, 0.56, 0.50}, {0.52, 0.52, 0.52},
        {0.58, 0.53, 0.47}, {0.50, 0.49, 0.47}, {0.63, 0.60, 0.55},
    };
    const std::uint32_t sid = p.sid;
    const double* base = palette[hash3(sid, 8, 7) % 6];
    double mottle = 0.86 + 0.28 * fbm(x, y, kSize, 8, 5, 808 + sid);
    double grain = 0.94 + 0.12 * fbm(x, y, kSize, 128, 1, 909);
    double stain = 1.0 - 0.12 * smoothstep(0.55, 0.8, fbm(x, y, kSize, 4, 4, 1010));
    double sr = base[0] * mottle * grain * stain, sg = base[1] * mottle * grain * stain,
           sb = base[2] * mottle * grain * stain;
    // Lichen-ish tint patches.
    double lichen = smoothstep(0.68, 0.82, fbm(x, y, kSize, 16, 3, 1111)) * 0.5;
    sr = mix(sr, 0.50, lichen * 0.5);
    sg = mix(sg, 0.54, lichen * 0.5);
    sb = mix(sb, 0.40, lichen * 0.5);
    double mg = 0.90 + 0.2 * fbm(x, y, kSize, 64, 2, 1212);
    double mr = 0.46 * mg, mgc = 0.44 * mg, mb = 0.40 * mg;
    double t = p.joint;
    return {mix(mr, sr, t), mix(mgc, sg, t), mix(mb, sb, t)};
}

// RGB specular color.
Rgb stone_gloss(const StonePixel& p, int x, int y) {
    double wet = smoothstep(0.45, 0.72, fbm(x, y, kSize, 8, 4, 1313));
    double level = (0.22 + 0.55 * wet + 0.15 * rnd(p.sid, 9, 7)) * (0.6 + 0.4 * p.profile) *
                   (1.0 - 0.7 * p.pit);
    double hue = fbm(x, y, kSize, 4, 2, 1414);
    double warm = rnd(p.sid, 10, 7);
    double gr = level * (0.85 + 0.15 * warm + 0.10 * hue);
    double gg = level * (0.88 + 0.06 * hue);
    double gb = level * (1.0 - 0.20 * warm + 0.10 * (1.0 - hue));
    double mortar_gloss = 0.04;
    double t = p.joint;
    return {mix(mortar_gloss, gr, t), mix(mortar_gloss, gg, t), mix(mortar_gloss * 0.9, gb, t)};
}

struct StoneMaps {
    Field height{kSize, kSize};
    Img diffuse{kSize, kSize};
    Img gloss{kSize, kSize};
};

StoneMaps make_stone() {
    StoneLayout layout = make_stone_layout();
    StoneMaps m;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            StonePixel p = stone_pixel(layout, x, y);
            m.height.at(x, y) = stone_height(p, x, y);
            m.diffuse.set(x, y, stone_diffuse(p, x, y));
            m.gloss.set(x, y, stone_gloss(p, x, y));
        }
    return m;
}

// ---- emissive panel ----

double seg_dist(double px, double py, double ax, double ay, double bx, double by) {
    double vx = bx - ax, vy = by - ay, wx = px - ax, wy = py - ay;
    double l2 = vx * vx + vy * vy;
    double t = l2 > 0 ? clamp01((wx * vx + wy * vy) / l2) : 0.0;
    double dx = wx - t * vx, dy = wy - t * vy;
    return std::sqrt(dx * dx + dy * dy);
}

// A rune: 3-5 strokes between points of a 3x3 dot grid, in a cell of `size` pixels.
double rune_dist(double lx, double ly, double size, std::uint32_t id) {
    static const int strokes[][4] = {
        {0, 0, 2, 0}, {0, 2, 2, 2}, {0, 0, 0, 2}, {2, 0, 2, 2}, {1, 0, 1, 2}, {0, 1, 2, 1},
        {0, 0, 2, 2}, {0, 2, 2, 0}, {0, 0, 1, 2}, {1, 0, 2, 2}, {0, 1, 1, 0}, {1, 2, 2, 1},
        {0, 2, 1, 1}, {1, 1, 2, 0}, {0, 0, 1, 1}, {1, 1, 2, 2},
    };
    const int count = 16;
    double d = 1e9;
    double margin = size * 0.2, step = (size - 2 * margin) * 0.5;
    int n = 3 + static_cast<int>(hash3(id, 0, 77) % 3);
    for (int i = 0; i < n; ++i) {
        const int* s = strokes[hash3(id, static_cast<std::uint32_t>(i + 1), 77) % count];
        d = std::min(d, seg_dist(lx, ly, margin + s[0] * step, margin + s[1] * step,
                                 margin + s[2] * step, margin + s[3] * step));
    }
    return d;
}

constexpr double kPlate = 128.0;

// One pixel of the panel's four maps, in the coordinates of its plate.
struct PanelPixel {
    double lx = 0, ly = 0; // in-plate coordinates
    double dr = 0, dg = 0, db = 0;
    double er = 0, eg = 0, eb = 0;
    double gr = 0, gg = 0, gb = 0;
    double h = 0;

    void glass(double t) { // dark glass under emissive features
        dr = mix(dr, 0.04, t);
        dg = mix(dg, 0.05, t);
        db = mix(db, 0.06, t);
        gr = mix(gr, 0.9, t);
        gg = mix(gg, 0.9, t);
        gb = mix(gb, 0.9, t);
    }
};

// Brushed dark metal, beveled toward the plate's border.
void brushed_metal(PanelPixel& p, double px, double py, int qx, int qy, double bevel) {
    double brush = fbm_aniso(px, py, kSize, 2, 128, 3, 2001);
    double blotch = fbm(px, py, kSize, 4, 4, 2002);
    double plate_tone =
        0.9 + 0.2 * rnd(static_cast<std::uint32_t>(qx), static_cast<std::uint32_t>(qy), 2003);
    double metal = (0.17 + 0.06 * brush + 0.05 * blotch) * plate_tone;
    p.dr = metal * 0.95;
    p.dg = metal * 1.0;
    p.db = metal * 1.10;
    p.h = 0.1 + 0.6 * bevel;
    double gl = (0.35 + 0.25 * brush) * bevel;
    p.gr = gl * 0.95;
    p.gg = gl * 0.97;
    p.gb = gl * 1.0;
}

// Rivets at the plate corners.
void rivets(PanelPixel& p) {
    for (int c = 0; c < 4; ++c) {
        double rx = (c & 1) ? kPlate - 9.0 : 9.0, ry = (c & 2) ? kPlate - 9.0 : 9.0;
        double d = std::hypot(p.lx - rx, p.ly - ry);
        if (d < 4.0) {
            double dome = std::sqrt(1.0 - (d / 4.0) * (d / 4.0));
            p.h = std::max(p.h, 0.7 + 0.3 * dome);
            double t = smoothstep(4.0, 3.0, d);
            p.dr = mix(p.dr, 0.32, t);
            p.dg = mix(p.dg, 0.31, t);
            p.db = mix(p.db, 0.30, t);
            p.gr = mix(p.gr, 0.8, t);
            p.gg = mix(p.gg, 0.75, t);
            p.gb = mix(p.gb, 0.65, t);
        }
    }
}

// The screen's glowing text lines, placed from its top left corner (sx0, sy0).
void screen_text(PanelPixel& p, double sx0, double sy0) {
    const double lx = p.lx, ly = p.ly;
    int line = static_cast<int>((ly - sy0 - 6.0) / 9.0);
    double fy = (ly - sy0 - 6.0) - line * 9.0;
    double len = 20.0 + 60.0 * rnd(static_cast<std::uint32_t>(line), 0, 2101);
    bool on = line >= 0 && line < 8 && fy > 2.0 && fy < 5.0 && lx - sx0 - 6.0 < len;
    // Word gaps.
    double word = std::fmod(lx - sx0 - 6.0, 14.0);
    bool gap = word > 11.0 && rnd(static_cast<std::uint32_t>(line),
                                  static_cast<std::uint32_t>((lx - sx0) / 14.0), 2102) < 0.6;
    double scan = 0.06 + 0.03 * (static_cast<int>(ly) % 2); // faint backlight
    p.er = 0.02 * scan * 10;
    p.eg = 0.10 * scan * 10 * 0.5;
    p.eb = 0.08 * scan * 10 * 0.5;
    if (on && !gap && lx - sx0 >= 6.0) {
        double k = line == 0 ? 1.0 : 0.85;
        p.er = 0.25 * k;
        p.eg = 1.0 * k;
        p.eb = 0.85 * k;
    }
}

// Plate (0, 0): a screen with glowing text lines.
void screen(PanelPixel& p) {
    double sx0 = 18, sx1 = 110, sy0 = 22, sy1 = 106;
    double in = std::min(std::min(p.lx - sx0, sx1 - p.lx), std::min(p.ly - sy0, sy1 - p.ly));
    if (in > -3.0) {
        double t = smoothstep(-0.5, 0.5, in);
        p.h = mix(std::max(p.h, 0.8), 0.45, t); // raised bezel, recessed glass
        p.glass(t);
        if (in > 4.0)
            screen_text(p, sx0, sy0);
    }
}

// Plate (1, 0): 3x3 glowing runes engraved in the plate.
void runes(PanelPixel& p) {
    double cell = 30.0, ox = 19.0, oy = 19.0;
    int cxi = static_cast<int>(std::floor((p.lx - ox) / cell));
    int cyi = static_cast<int>(std::floor((p.ly - oy) / cell));
    if (cxi >= 0 && cxi < 3 && cyi >= 0 && cyi < 3) {
        double d = rune_dist(p.lx - ox - cxi * cell, p.ly - oy - cyi * cell, cell,
                             static_cast<std::uint32_t>(cyi * 3 + cxi));
        double core = smoothstep(2.2, 1.2, d);
        double halo = std::exp(-std::max(0.0, d - 1.2) * 0.9) * 0.35 * (d < 5.0 ? 1.0 : 0.0);
        double e = std::max(core, halo);
        p.er = 0.15 * e;
        p.eg = 0.85 * e;
        p.eb = 1.0 * e;
        p.h = mix(p.h, 0.5, core);
        p.glass(core);
    }
}

// One button `d` pixels from its center: lit orange, cyan, or off.
void button(PanelPixel& p, double d, std::uint32_t id) {
    static const int states[8] = {0, 1, 2, 0, 1, 0, 2, 1}; // orange, cyan, off
    int state = states[id];
    double ring = smoothstep(12.0, 11.0, d);
    p.h = std::max(p.h, mix(p.h, 0.55, ring));
    double cap = smoothstep(9.0, 8.0, d);
    p.h = mix(p.h, 0.75 + 0.15 * std::sqrt(std::max(0.0, 1.0 - d * d / 81.0)), cap);
    p.glass(cap);
    double glow = cap * (0.75 + 0.25 * (1.0 - d / 9.0));
    if (state == 0) {
        p.er = 1.0 * glow;
        p.eg = 0.5 * glow;
        p.eb = 0.08 * glow;
    } else if (state == 1) {
        p.er = 0.1 * glow;
        p.eg = 0.9 * glow;
        p.eb = 1.0 * glow;
    } else {
        p.dr = mix(p.dr, 0.25, cap);
        p.dg = mix(p.dg, 0.07, cap);
        p.db = mix(p.db, 0.05, cap);
    }
}

// Plate (0, 1): two rows of four buttons and a glowing orange status bar under them.
void buttons(PanelPixel& p) {
    for (int by = 0; by < 2; ++by)
        for (int bx = 0; bx < 4; ++bx) {
            double cx = 22.0 + bx * 28.0, cy = 40.0 + by * 48.0;
            double d = std::hypot(p.lx - cx, p.ly - cy);
            if (d < 12.0)
                button(p, d, static_cast<std::uint32_t>(by * 4 + bx));
        }
    double bar =
        std::min(std::min(p.lx - 14.0, 114.0 - p.lx), std::min(p.ly - 112.0, 117.0 - p.ly));
    if (bar > -1.0) {
        double t = smoothstep(-0.5, 0.5, bar);
        p.glass(t);
        p.h = mix(p.h, 0.5, t);
        double seg = std::fmod(p.lx - 14.0, 10.0);
        double lit = (seg > 1.5 && p.lx < 84.0) ? 1.0 : 0.08;
        p.er = 1.0 * t * lit;
        p.eg = 0.45 * t * lit;
        p.eb = 0.05 * t * lit;
    }
}

// Plate (1, 1): a vent grille (not emissive) and a thin orange warning line.
void vent(PanelPixel& p) {
    double gx = p.lx - 20.0, gy = p.ly - 24.0;
    if (gx > 0 && gx < 88 && gy > 0 && gy < 60) {
        double f = std::fmod(gy, 10.0);
        double slot = smoothstep(1.0, 2.0, f) * smoothstep(7.0, 6.0, f) * smoothstep(0.0, 3.0, gx) *
                      smoothstep(88.0, 85.0, gx);
        p.h = mix(p.h, 0.2, slot);
        p.dr = mix(p.dr, 0.03, slot);
        p.dg = mix(p.dg, 0.03, slot);
        p.db = mix(p.db, 0.035, slot);
        p.gr *= 1.0 - 0.9 * slot;
        p.gg *= 1.0 - 0.9 * slot;
        p.gb *= 1.0 - 0.9 * slot;
    }
    double line =
        std::min(std::min(p.lx - 20.0, 108.0 - p.lx), std::min(p.ly - 100.0, 103.0 - p.ly));
    if (line > -1.0) {
        double t = smoothstep(-0.5, 0.5, line);
        p.glass(t);
        p.er = 1.0 * t;
        p.eg = 0.35 * t;
        p.eb = 0.02 * t;
    }
}

PanelPixel panel_pixel(int x, int y) {
    double px = x + 0.5, py = y + 0.5;
    int qx = x / 128, qy = y / 128; // plate index
    PanelPixel p;
    p.lx = px - qx * kPlate;
    p.ly = py - qy * kPlate;
    // Seam: distance to the plate border.
    double border = std::min(std::min(p.lx, kPlate - p.lx), std::min(p.ly, kPlate - p.ly));
    double seam = smoothstep(1.5, 3.0, border); // 0 in the seam
    double bevel = smoothstep(1.5, 6.0, border);
    brushed_metal(p, px, py, qx, qy, bevel);
    rivets(p);
    if (qx == 0 && qy == 0)
        screen(p);
    else if (qx == 1 && qy == 0)
        runes(p);
    else if (qx == 0 && qy == 1)
        buttons(p);
    else
        vent(p);
    p.dr *= seam * 0.8 + 0.2;
    p.dg *= seam * 0.8 + 0.2;
    p.db *= seam * 0.8 + 0.2;
    p.gr *= seam;
    p.gg *= seam;
    p.gb *= seam;
    p.h = mix(0.1, p.h, seam);
    return p;
}

struct PanelMaps {
    Img diffuse{kSize, kSize};
    Img emissive{kSize, kSize};
    Img gloss{kSize, kSize};
    Field height{kSize, kSize};
};

PanelMaps make_panel() {
    PanelMaps m;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            PanelPixel p = panel_pixel(x, y);
            m.diffuse.set(x, y, p.dr, p.dg, p.db);
            m.emissive.set(x, y, p.er, p.eg, p.eb);
            m.gloss.set(x, y, p.gr, p.gg, p.gb);
            m.height.at(x, y) = p.h;
        }
    return m;
}

// ---- floor tiles (height only) ----

Field make_tiles_height() {
    Field f(kSize, kSize);
    const double tile = 64.0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            double px = x + 0.5, py = y + 0.5;
            double lx = std::fmod(px, tile), ly = std::fmod(py, tile);
            double border = std::min(std::min(lx, tile - lx), std::min(ly, tile - ly));
            int tx = x / 64, ty = y / 64;
            double top =
                0.82 +
                0.06 * rnd(static_cast<std::uint32_t>(tx), static_cast<std::uint32_t>(ty), 3001) +
                0.05 * (fbm(px, py, kSize, 32, 3, 3002) - 0.5);
            double grout = 0.1 + 0.03 * fbm(px, py, kSize, 64, 2, 3003);
            double e = clamp01((border - 2.5) / 6.0); // 2.5 px grout half-width, 6 px bevel
            double profile = e * e * (3.0 - 2.0 * e);
            f.at(x, y) = mix(grout, top, profile);
        }
    return f;
}

// A spot light's projected image (a gobo): a leaded window of 3 x 3 warm panes, soft
// toward the round edge of the beam, black outside it, so the spot's cone shows as a
// disc with the window's bars across it.
Img make_window_gobo() {
    const int n = 256;
    Img img(n, n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const double u = (x + 0.5) / n * 2.0 - 1.0, v = (y + 0.5) / n * 2.0 - 1.0;
            const double r = std::sqrt(u * u + v * v);
            const double beam = std::clamp((0.95 - r) / 0.15, 0.0, 1.0);
            // Bars 1/24 of the side wide, at thirds.
            auto bar = [](double t) {
                const double third = std::abs(std::fmod((t + 1.0) * 1.5, 1.0) - 0.5);
                return third > 0.5 - 1.0 / 32.0;
            };
            const double lit = bar(u) || bar(v) ? 0.0 : beam;
            img.set(x, y, lit, lit * 0.92, lit * 0.8);
        }
    return img;
}

} // namespace

std::vector<TextureFile> textures() {
    const double kStoneSlope = 5.0;
    std::vector<TextureFile> files;
    {
        StoneMaps stone = make_stone();
        Img normal = normal_from_height(stone.height, kStoneSlope);
        files.push_back(texture_file("stone_diffuse.png", stone.diffuse));
        files.push_back(texture_file("stone_normal.png", normal));
        files.push_back(texture_file("stone_height.png", gray(stone.height)));
        files.push_back(texture_file("stone_gloss.png", stone.gloss));
        files.push_back(texture_file("stone_normal_dx.png", flip_green(std::move(normal))));
    }
    PanelMaps panel = make_panel();
    files.push_back(texture_file("panel_diffuse.png", panel.diffuse));
    files.push_back(texture_file("panel_emissive.png", panel.emissive));
    files.push_back(texture_file("panel_gloss.png", panel.gloss));
    files.push_back(texture_file("panel_height.png", gray(panel.height)));
    files.push_back(texture_file("tiles_height.png", gray(make_tiles_height())));
    files.push_back(texture_file("window_gobo.png", make_window_gobo()));
    return files;
}

} // namespace lanterne::content

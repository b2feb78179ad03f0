// make_content: writes the procedural textures and models the example scenes use.
//
//   make_content [output-directory]      (default: content)
//
// Everything is deterministic: integer hashing, periodic value noise, no clock and
// no std::random_device, so two runs give byte-identical files. Textures tile
// seamlessly (all noise and layouts wrap at the image size).
//
// Writes textures/ (stone material, DirectX-convention stone normal map, emissive
// panel material, a floor-tile height map) and models/ (room, cube, sphere, pillar,
// torus, crate + MTL, a blob without normals). The models' geometry comes from
// engine/content, which the generated hall shares; the blob and the textures are
// made only here.

#include "base/files.h"
#include "content/content.h"

#include <glm/glm.hpp>

#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace {

namespace fs = std::filesystem;
namespace content = lanterne::content;

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------
// Hashing and noise
// ---------------------------------------------------------------------------

std::uint32_t hash32(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

std::uint32_t hash3(std::uint32_t a, std::uint32_t b, std::uint32_t seed) {
    return hash32(a * 0x9E3779B1U ^ hash32(b * 0x85EBCA77U ^ hash32(seed + 0x68E31DA4U)));
}

// Uniform in [0, 1).
double rnd(std::uint32_t a, std::uint32_t b, std::uint32_t seed) {
    return static_cast<double>(hash3(a, b, seed) >> 8) * (1.0 / 16777216.0);
}

int wrapi(int v, int n) {
    int r = v % n;
    return r < 0 ? r + n : r;
}

double wrapd(double v, double n) {
    double r = std::fmod(v, n);
    return r < 0.0 ? r + n : r;
}

double fade(double t) {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}
double clamp01(double v) {
    return std::min(1.0, std::max(0.0, v));
}
double smoothstep(double e0, double e1, double x) {
    double t = clamp01((x - e0) / (e1 - e0));
    return t * t * (3.0 - 2.0 * t);
}
double mix(double a, double b, double t) {
    return a + (b - a) * t;
}

// Value noise on a lattice of `period` x `period` cells that wraps; x, y in cells.
double value_noise(double x, double y, int period, std::uint32_t seed) {
    double fx = std::floor(x), fy = std::floor(y);
    int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    double tx = fade(x - fx), ty = fade(y - fy);
    auto at = [&](int i, int j) {
        return rnd(static_cast<std::uint32_t>(wrapi(i, period)),
                   static_cast<std::uint32_t>(wrapi(j, period)), seed);
    };
    double a = mix(at(ix, iy), at(ix + 1, iy), tx);
    double b = mix(at(ix, iy + 1), at(ix + 1, iy + 1), tx);
    return mix(a, b, ty);
}

// Fractal value noise over an image of `size` pixels that wraps; result in [0, 1].
// `cells` is the lattice size of the first octave (must divide nicely into size).
double fbm(double px, double py, int size, int cells, int octaves, std::uint32_t seed,
           double gain = 0.5) {
    double sum = 0.0, amp = 1.0, norm = 0.0;
    int c = cells;
    for (int o = 0; o < octaves; ++o) {
        double s = static_cast<double>(c) / size;
        sum += amp * value_noise(px * s, py * s, c, seed + 977U * static_cast<std::uint32_t>(o));
        norm += amp;
        amp *= gain;
        c *= 2;
    }
    return sum / norm;
}

// Anisotropic version (different cell counts along x and y), for brushed metal.
double fbm_aniso(double px, double py, int size, int cx, int cy, int octaves, std::uint32_t seed) {
    double sum = 0.0, amp = 1.0, norm = 0.0;
    for (int o = 0; o < octaves; ++o) {
        // Separate periods per axis: evaluate on a cx*cy lattice by scaling.
        double sx = static_cast<double>(cx) / size, sy = static_cast<double>(cy) / size;
        double x = px * sx, y = py * sy;
        double fx = std::floor(x), fy = std::floor(y);
        int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
        double tx = fade(x - fx), ty = fade(y - fy);
        std::uint32_t sd = seed + 131U * static_cast<std::uint32_t>(o);
        auto at = [&](int i, int j) {
            return rnd(static_cast<std::uint32_t>(wrapi(i, cx)),
                       static_cast<std::uint32_t>(wrapi(j, cy)), sd);
        };
        double a = mix(at(ix, iy), at(ix + 1, iy), tx);
        double b = mix(at(ix, iy + 1), at(ix + 1, iy + 1), tx);
        sum += amp * mix(a, b, ty);
        norm += amp;
        amp *= 0.5;
        cx *= 2;
        cy *= 2;
    }
    return sum / norm;
}

// ---------------------------------------------------------------------------
// Images
// ---------------------------------------------------------------------------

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

std::vector<std::string> g_written;

void report(const std::string& path) {
    std::printf("%s\n", path.c_str());
    g_written.push_back(path);
}

// Every file through the engine's one atomic write.
void write_text(const fs::path& path, const std::string& text) {
    std::string error;
    if (!lanterne::write_file_atomic(path.string(), text, &error)) {
        std::fprintf(stderr, "make_content: %s\n", error.c_str());
        std::exit(1);
    }
    report(path.string());
}

void write_png(const fs::path& path, const Img& img) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(img.w) * img.h * 3);
    for (std::size_t i = 0; i < bytes.size(); ++i) {
        double v = clamp01(img.px[i]);
        bytes[i] = static_cast<std::uint8_t>(std::lround(v * 255.0));
    }
    stbi_write_png_compression_level = 9;
    std::string png;
    auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                                   static_cast<std::size_t>(size));
    };
    if (!stbi_write_png_to_func(append, &png, img.w, img.h, 3, bytes.data(), img.w * 3)) {
        std::fprintf(stderr, "make_content: cannot encode %s\n", path.string().c_str());
        std::exit(1);
    }
    write_text(path, png);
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

// ---------------------------------------------------------------------------
// Stone wall
// ---------------------------------------------------------------------------

constexpr int kSize = 256;

struct Stone {
    int id = -1;       // unique per stone, -1 in mortar
    double inside = 0; // distance inside the stone's rounded outline (pixels), < 0 in mortar
    double cx = 0, cy = 0, hw = 1, hh = 1; // center and half extent, in the warped frame
};

struct StoneLayout {
    std::vector<int> row_start; // kSize-periodic, row_start[0] == 0, size rows + 1
    std::vector<int> row_offset;
    std::vector<std::vector<int>> block_start;  // per row, block boundaries from 0 to kSize
    std::vector<std::vector<bool>> block_split; // per row, block split in two stacked stones
};

StoneLayout make_stone_layout() {
    StoneLayout L;
    const int rows = 5;
    const std::uint32_t seed = 11;
    std::vector<double> wts;
    double total = 0;
    for (int r = 0; r < rows; ++r) {
        double w = 0.75 + 0.5 * rnd(static_cast<std::uint32_t>(r), 0, seed);
        wts.push_back(w);
        total += w;
    }
    double acc = 0;
    L.row_start.push_back(0);
    for (int r = 0; r < rows; ++r) {
        acc += wts[r];
        L.row_start.push_back(static_cast<int>(std::lround(acc / total * kSize)));
    }
    L.row_start.back() = kSize;
    for (int r = 0; r < rows; ++r) {
        L.row_offset.push_back(
            static_cast<int>(rnd(static_cast<std::uint32_t>(r), 1, seed) * kSize));
        int n = 3 + static_cast<int>(rnd(static_cast<std::uint32_t>(r), 2, seed) * 2.0); // 3 or 4
        std::vector<double> bw;
        double bt = 0;
        for (int b = 0; b < n; ++b) {
            double w = 0.6 + 0.8 * rnd(static_cast<std::uint32_t>(r),
                                       10U + static_cast<std::uint32_t>(b), seed);
            bw.push_back(w);
            bt += w;
        }
        std::vector<int> starts{0};
        std::vector<bool> split;
        double a = 0;
        for (int b = 0; b < n; ++b) {
            a += bw[b];
            starts.push_back(static_cast<int>(std::lround(a / bt * kSize)));
            // Wide blocks are sometimes two stacked stones.
            double width = bw[b] / bt * kSize;
            split.push_back(width > 70.0 && rnd(static_cast<std::uint32_t>(r),
                                                30U + static_cast<std::uint32_t>(b), seed) < 0.45);
        }
        starts.back() = kSize;
        L.block_start.push_back(starts);
        L.block_split.push_back(split);
    }
    return L;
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

Stone stone_at(const StoneLayout& L, double x, double y) {
    const std::uint32_t seed = 23;
    y = wrapd(y, kSize);
    int rows = static_cast<int>(L.row_start.size()) - 1;
    int r = 0;
    while (r + 1 < rows && y >= L.row_start[r + 1])
        ++r;
    double y0 = L.row_start[r], y1 = L.row_start[r + 1];
    double xl = wrapd(x - L.row_offset[r], kSize);
    const auto& bs = L.block_start[r];
    int b = 0;
    while (b + 2 < static_cast<int>(bs.size()) && xl >= bs[b + 1])
        ++b;
    double x0 = bs[b], x1 = bs[b + 1];
    int sub = 0;
    if (L.block_split[r][b]) {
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

struct StoneMaps {
    Field height{kSize, kSize};
    Img diffuse{kSize, kSize};
    Img gloss{kSize, kSize};
};

StoneMaps make_stone() {
    StoneLayout L = make_stone_layout();
    StoneMaps m;
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            // Irregular joints: warp the lookup with low-frequency noise.
            double wx = x + 5.0 * (fbm(x, y, kSize, 8, 3, 101) - 0.5) * 2.0;
            double wy = y + 4.0 * (fbm(x, y, kSize, 8, 3, 202) - 0.5) * 2.0;
            Stone s = stone_at(L, wx, wy);
            std::uint32_t sid = static_cast<std::uint32_t>(s.id);

            // Edge chipping noise perturbs the outline distance.
            double chip = (fbm(x, y, kSize, 32, 3, 303) - 0.5) * 4.0;
            double inside = s.inside + chip;

            // --- height ---
            double mortar_h = 0.08 + 0.06 * fbm(x, y, kSize, 64, 2, 404);
            double tilt_x = (rnd(sid, 3, 7) - 0.5) * 0.10 / std::max(1.0, s.hw);
            double tilt_y = (rnd(sid, 4, 7) - 0.5) * 0.10 / std::max(1.0, s.hh);
            double surf = 0.80 + 0.10 * (rnd(sid, 5, 7) - 0.5) +
                          0.14 * (fbm(x, y, kSize, 16, 4, 505 + sid) - 0.5) + tilt_x * s.cx +
                          tilt_y * s.cy + 0.03 * (fbm(x, y, kSize, 128, 1, 606) - 0.5);
            // Small pits in the stone surface.
            double pit = smoothstep(0.75, 0.87, fbm(x, y, kSize, 32, 2, 707));
            surf -= 0.10 * pit;
            surf = std::min(1.0, std::max(0.62, surf));
            double bevel = 7.0 + 4.0 * rnd(sid, 6, 7);
            double e = clamp01(inside / bevel);
            double profile = 1.0 - (1.0 - e) * (1.0 - e); // rounded edge
            double h = inside > 0.0 ? mix(mortar_h, surf, profile) : mortar_h;
            m.height.at(x, y) = h;

            // --- diffuse (albedo only, no shading) ---
            static const double palette[6][3] = {
                {0.56, 0.54, 0.50}, {0.60, 0.56, 0.50}, {0.52, 0.52, 0.52},
                {0.58, 0.53, 0.47}, {0.50, 0.49, 0.47}, {0.63, 0.60, 0.55},
            };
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
            double t = smoothstep(-0.7, 0.7, inside); // antialiased joint
            m.diffuse.set(x, y, mix(mr, sr, t), mix(mgc, sg, t), mix(mb, sb, t));

            // --- gloss (RGB specular color) ---
            double wet = smoothstep(0.45, 0.72, fbm(x, y, kSize, 8, 4, 1313));
            double level = (0.22 + 0.55 * wet + 0.15 * rnd(sid, 9, 7)) * (0.6 + 0.4 * profile) *
                           (1.0 - 0.7 * pit);
            double hue = fbm(x, y, kSize, 4, 2, 1414);
            double warm = rnd(sid, 10, 7);
            double gr = level * (0.85 + 0.15 * warm + 0.10 * hue);
            double gg = level * (0.88 + 0.06 * hue);
            double gb = level * (1.0 - 0.20 * warm + 0.10 * (1.0 - hue));
            double mortar_gloss = 0.04;
            m.gloss.set(x, y, mix(mortar_gloss, gr, t), mix(mortar_gloss, gg, t),
                        mix(mortar_gloss * 0.9, gb, t));
        }
    }
    return m;
}

// ---------------------------------------------------------------------------
// Emissive panel
// ---------------------------------------------------------------------------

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

struct PanelMaps {
    Img diffuse{kSize, kSize};
    Img emissive{kSize, kSize};
    Img gloss{kSize, kSize};
    Field height{kSize, kSize};
};

PanelMaps make_panel() {
    PanelMaps m;
    const double plate = 128.0;
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            double px = x + 0.5, py = y + 0.5;
            int qx = x / 128, qy = y / 128;                    // plate index
            double lx = px - qx * plate, ly = py - qy * plate; // in-plate coordinates
            // Seam: distance to the plate border.
            double border = std::min(std::min(lx, plate - lx), std::min(ly, plate - ly));
            double seam = smoothstep(1.5, 3.0, border); // 0 in the seam
            double bevel = smoothstep(1.5, 6.0, border);

            // Brushed dark metal.
            double brush = fbm_aniso(px, py, kSize, 2, 128, 3, 2001);
            double blotch = fbm(px, py, kSize, 4, 4, 2002);
            double plate_tone = 0.9 + 0.2 * rnd(static_cast<std::uint32_t>(qx),
                                                static_cast<std::uint32_t>(qy), 2003);
            double metal = (0.17 + 0.06 * brush + 0.05 * blotch) * plate_tone;
            double dr = metal * 0.95, dg = metal * 1.0, db = metal * 1.10;
            double h = 0.1 + 0.6 * bevel;
            double gl = (0.35 + 0.25 * brush) * bevel;
            double gr = gl * 0.95, gg = gl * 0.97, gb = gl * 1.0;
            double er = 0, eg = 0, eb = 0;

            // Rivets at the plate corners.
            for (int c = 0; c < 4; ++c) {
                double rx = (c & 1) ? plate - 9.0 : 9.0, ry = (c & 2) ? plate - 9.0 : 9.0;
                double d = std::hypot(lx - rx, ly - ry);
                if (d < 4.0) {
                    double dome = std::sqrt(1.0 - (d / 4.0) * (d / 4.0));
                    h = std::max(h, 0.7 + 0.3 * dome);
                    double t = smoothstep(4.0, 3.0, d);
                    dr = mix(dr, 0.32, t);
                    dg = mix(dg, 0.31, t);
                    db = mix(db, 0.30, t);
                    gr = mix(gr, 0.8, t);
                    gg = mix(gg, 0.75, t);
                    gb = mix(gb, 0.65, t);
                }
            }

            auto glass = [&](double t) { // dark glass under emissive features
                dr = mix(dr, 0.04, t);
                dg = mix(dg, 0.05, t);
                db = mix(db, 0.06, t);
                gr = mix(gr, 0.9, t);
                gg = mix(gg, 0.9, t);
                gb = mix(gb, 0.9, t);
            };

            if (qx == 0 && qy == 0) {
                // Screen with glowing text lines.
                double sx0 = 18, sx1 = 110, sy0 = 22, sy1 = 106;
                double in = std::min(std::min(lx - sx0, sx1 - lx), std::min(ly - sy0, sy1 - ly));
                if (in > -3.0) {
                    double t = smoothstep(-0.5, 0.5, in);
                    h = mix(std::max(h, 0.8), 0.45, t); // raised bezel, recessed glass
                    glass(t);
                    if (in > 4.0) {
                        int line = static_cast<int>((ly - sy0 - 6.0) / 9.0);
                        double fy = (ly - sy0 - 6.0) - line * 9.0;
                        double len = 20.0 + 60.0 * rnd(static_cast<std::uint32_t>(line), 0, 2101);
                        bool on =
                            line >= 0 && line < 8 && fy > 2.0 && fy < 5.0 && lx - sx0 - 6.0 < len;
                        // Word gaps.
                        double word = std::fmod(lx - sx0 - 6.0, 14.0);
                        bool gap = word > 11.0 &&
                                   rnd(static_cast<std::uint32_t>(line),
                                       static_cast<std::uint32_t>((lx - sx0) / 14.0), 2102) < 0.6;
                        double scan = 0.06 + 0.03 * (static_cast<int>(ly) % 2); // faint backlight
                        er = 0.02 * scan * 10;
                        eg = 0.10 * scan * 10 * 0.5;
                        eb = 0.08 * scan * 10 * 0.5;
                        if (on && !gap && lx - sx0 >= 6.0) {
                            double k = line == 0 ? 1.0 : 0.85;
                            er = 0.25 * k;
                            eg = 1.0 * k;
                            eb = 0.85 * k;
                        }
                    }
                }
            } else if (qx == 1 && qy == 0) {
                // 3x3 glowing runes engraved in the plate.
                double cell = 30.0, ox = 19.0, oy = 19.0;
                int cxi = static_cast<int>(std::floor((lx - ox) / cell));
                int cyi = static_cast<int>(std::floor((ly - oy) / cell));
                if (cxi >= 0 && cxi < 3 && cyi >= 0 && cyi < 3) {
                    double d = rune_dist(lx - ox - cxi * cell, ly - oy - cyi * cell, cell,
                                         static_cast<std::uint32_t>(cyi * 3 + cxi));
                    double core = smoothstep(2.2, 1.2, d);
                    double halo =
                        std::exp(-std::max(0.0, d - 1.2) * 0.9) * 0.35 * (d < 5.0 ? 1.0 : 0.0);
                    double e = std::max(core, halo);
                    er = 0.15 * e;
                    eg = 0.85 * e;
                    eb = 1.0 * e;
                    h = mix(h, 0.5, core);
                    glass(core);
                }
            } else if (qx == 0 && qy == 1) {
                // Buttons: two rows of four, some lit orange, some cyan, some off.
                for (int by = 0; by < 2; ++by)
                    for (int bx = 0; bx < 4; ++bx) {
                        double cx = 22.0 + bx * 28.0, cy = 40.0 + by * 48.0;
                        double d = std::hypot(lx - cx, ly - cy);
                        if (d < 12.0) {
                            std::uint32_t id = static_cast<std::uint32_t>(by * 4 + bx);
                            static const int states[8] = {0, 1, 2, 0,
                                                          1, 0, 2, 1}; // orange, cyan, off
                            int state = states[id];
                            double ring = smoothstep(12.0, 11.0, d);
                            h = std::max(h, mix(h, 0.55, ring));
                            double cap = smoothstep(9.0, 8.0, d);
                            h = mix(h, 0.75 + 0.15 * std::sqrt(std::max(0.0, 1.0 - d * d / 81.0)),
                                    cap);
                            glass(cap);
                            double glow = cap * (0.75 + 0.25 * (1.0 - d / 9.0));
                            if (state == 0) {
                                er = 1.0 * glow;
                                eg = 0.5 * glow;
                                eb = 0.08 * glow;
                            } else if (state == 1) {
                                er = 0.1 * glow;
                                eg = 0.9 * glow;
                                eb = 1.0 * glow;
                            } else {
                                dr = mix(dr, 0.25, cap);
                                dg = mix(dg, 0.07, cap);
                                db = mix(db, 0.05, cap);
                            }
                        }
                    }
                // A glowing orange status bar under the buttons.
                double bar =
                    std::min(std::min(lx - 14.0, 114.0 - lx), std::min(ly - 112.0, 117.0 - ly));
                if (bar > -1.0) {
                    double t = smoothstep(-0.5, 0.5, bar);
                    glass(t);
                    h = mix(h, 0.5, t);
                    double seg = std::fmod(lx - 14.0, 10.0);
                    double lit = (seg > 1.5 && lx < 84.0) ? 1.0 : 0.08;
                    er = 1.0 * t * lit;
                    eg = 0.45 * t * lit;
                    eb = 0.05 * t * lit;
                }
            } else {
                // Vent grille (not emissive) and a thin orange warning line.
                double gx = lx - 20.0, gy = ly - 24.0;
                if (gx > 0 && gx < 88 && gy > 0 && gy < 60) {
                    double f = std::fmod(gy, 10.0);
                    double slot = smoothstep(1.0, 2.0, f) * smoothstep(7.0, 6.0, f) *
                                  smoothstep(0.0, 3.0, gx) * smoothstep(88.0, 85.0, gx);
                    h = mix(h, 0.2, slot);
                    dr = mix(dr, 0.03, slot);
                    dg = mix(dg, 0.03, slot);
                    db = mix(db, 0.035, slot);
                    gr *= 1.0 - 0.9 * slot;
                    gg *= 1.0 - 0.9 * slot;
                    gb *= 1.0 - 0.9 * slot;
                }
                double line =
                    std::min(std::min(lx - 20.0, 108.0 - lx), std::min(ly - 100.0, 103.0 - ly));
                if (line > -1.0) {
                    double t = smoothstep(-0.5, 0.5, line);
                    glass(t);
                    er = 1.0 * t;
                    eg = 0.35 * t;
                    eb = 0.02 * t;
                }
            }

            dr *= seam * 0.8 + 0.2;
            dg *= seam * 0.8 + 0.2;
            db *= seam * 0.8 + 0.2;
            gr *= seam;
            gg *= seam;
            gb *= seam;
            h = mix(0.1, h, seam);
            m.diffuse.set(x, y, dr, dg, db);
            m.emissive.set(x, y, er, eg, eb);
            m.gloss.set(x, y, gr, gg, gb);
            m.height.at(x, y) = h;
        }
    }
    return m;
}

// ---------------------------------------------------------------------------
// Floor tiles (height only)
// ---------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------
// OBJ models
// ---------------------------------------------------------------------------

// An OBJ file: the polygons of one of engine/content's generators (or the blob's),
// with the file's header comment and material library.
struct Obj {
    std::string header;
    std::string mtllib;
    content::PolyMesh mesh;
};

double snap(double x) {
    double r = std::round(x * 1e6) / 1e6;
    return r == 0.0 ? 0.0 : r; // no "-0.000000"
}

// Every polygon's winding must agree with its normals (or with `outward` when the
// file has none): catches mistakes in the generators.
void check_winding(const content::PolyMesh& mesh, const std::string& name,
                   const std::function<glm::dvec3(const glm::dvec3&)>& outward) {
    if (!content::winding_agrees(mesh, outward)) {
        std::fprintf(stderr, "make_content: %s: a face is wound against its normal\n",
                     name.c_str());
        std::exit(1);
    }
}

void write_obj(const fs::path& path, const Obj& o) {
    std::string s = o.header;
    char buf[160];
    if (!o.mtllib.empty())
        s += "mtllib " + o.mtllib + "\n";
    for (const auto& p : o.mesh.positions) {
        std::snprintf(buf, sizeof buf, "v %.6f %.6f %.6f\n", snap(p.x), snap(p.y), snap(p.z));
        s += buf;
    }
    for (const auto& t : o.mesh.uvs) {
        std::snprintf(buf, sizeof buf, "vt %.6f %.6f\n", snap(t.x), snap(t.y));
        s += buf;
    }
    for (const auto& n : o.mesh.normals) {
        std::snprintf(buf, sizeof buf, "vn %.6f %.6f %.6f\n", snap(n.x), snap(n.y), snap(n.z));
        s += buf;
    }
    std::string group = "\x01", material = "\x01";
    for (const content::Polygon& f : o.mesh.polygons) {
        if (f.group != group) {
            group = f.group;
            if (!group.empty())
                s += "g " + group + "\n";
        }
        if (f.material != material) {
            material = f.material;
            if (!material.empty())
                s += "usemtl " + material + "\n";
        }
        s += "f";
        for (const content::Corner& c : f.corners) {
            if (c.n >= 0)
                std::snprintf(buf, sizeof buf, " %d/%d/%d", c.v + 1, c.t + 1, c.n + 1);
            else
                std::snprintf(buf, sizeof buf, " %d/%d", c.v + 1, c.t + 1);
            s += buf;
        }
        s += "\n";
    }
    write_text(path, s);
}

// A lumpy rock without normals: a cube-sphere of quads (positions shared along the
// cube edges), displaced by noise, its bottom flattened, one face an 8-gon.
Obj make_blob() {
    Obj obj;
    content::PolyMesh& o = obj.mesh;
    obj.header = "# Lanterne blob: no normals (generated at load), quads and one polygon\no blob\n";
    const int n = 6;
    std::map<std::tuple<int, int, int>, int> shared;
    auto noise3 = [](const glm::dvec3& p) {
        // Smooth 3D value noise from the hash.
        double sum = 0, amp = 1, norm = 0;
        glm::dvec3 q = p * 2.0;
        for (int o2 = 0; o2 < 3; ++o2) {
            glm::dvec3 f = glm::floor(q);
            glm::dvec3 t = q - f;
            t = t * t * (3.0 - 2.0 * t);
            auto h = [&](int dx, int dy, int dz) {
                std::uint32_t a = static_cast<std::uint32_t>(static_cast<int>(f.x) + dx + 1000);
                std::uint32_t b = static_cast<std::uint32_t>(static_cast<int>(f.y) + dy + 1000);
                std::uint32_t c = static_cast<std::uint32_t>(static_cast<int>(f.z) + dz + 1000);
                return rnd(a, hash32(b) ^ c, 4001U + static_cast<std::uint32_t>(o2));
            };
            double x00 = mix(h(0, 0, 0), h(1, 0, 0), t.x), x10 = mix(h(0, 1, 0), h(1, 1, 0), t.x);
            double x01 = mix(h(0, 0, 1), h(1, 0, 1), t.x), x11 = mix(h(0, 1, 1), h(1, 1, 1), t.x);
            sum += amp * mix(mix(x00, x10, t.y), mix(x01, x11, t.y), t.z);
            norm += amp;
            amp *= 0.5;
            q *= 2.0;
        }
        return sum / norm;
    };
    auto position = [&](int ix, int iy, int iz) {
        auto key = std::make_tuple(ix, iy, iz);
        auto it = shared.find(key);
        if (it != shared.end())
            return it->second;
        glm::dvec3 c(ix / double(n) * 2.0 - 1.0, iy / double(n) * 2.0 - 1.0,
                     iz / double(n) * 2.0 - 1.0);
        glm::dvec3 d = glm::normalize(c);
        double radius = 0.5 * (0.8 + 0.45 * noise3(d));
        glm::dvec3 p = d * radius;
        p.y = std::max(p.y, -0.3); // flattened base
        p.y += 0.3;                // resting on y = 0
        o.positions.push_back(p);
        int id = static_cast<int>(o.positions.size()) - 1;
        shared[key] = id;
        return id;
    };
    for (int f = 0; f < 6; ++f) {
        const content::CubeFace& cf = content::cube_faces[f];
        o.group = cf.name;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                content::Polygon face;
                face.group = o.group;
                int ci[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
                for (auto& c : ci) {
                    // Integer lattice point of the cube surface, so edge vertices are shared.
                    glm::dvec3 lp =
                        (cf.n * 0.5 - cf.a * 0.5 - cf.b * 0.5 + cf.a * (c[0] / double(n)) +
                         cf.b * (c[1] / double(n)) + glm::dvec3(0.5)) *
                        double(n);
                    int vi = position(static_cast<int>(std::lround(lp.x)),
                                      static_cast<int>(std::lround(lp.y)),
                                      static_cast<int>(std::lround(lp.z)));
                    o.uvs.push_back({c[0] / double(n), c[1] / double(n)});
                    face.corners.push_back({vi, static_cast<int>(o.uvs.size()) - 1, -1});
                }
                o.polygons.push_back(face);
            }
    }
    // Triangulation is exercised by the non-planar quads above and by one 8-vertex
    // "chip" polygon replacing the 4 central quads of the +x face.
    {
        // The +x face is faces [0, n*n). Its quads (i, j) with i, j in {2, 3} form a
        // 2x2 block: replace them by one 8-vertex polygon around the block border.
        std::vector<content::Polygon> kept;
        content::Polygon poly;
        poly.group = "px_chip";
        const content::CubeFace& cf = content::cube_faces[0];
        int ring[8][2] = {{2, 2}, {3, 2}, {4, 2}, {4, 3}, {4, 4}, {3, 4}, {2, 4}, {2, 3}};
        for (auto& c : ring) {
            glm::dvec3 lp = (cf.n * 0.5 - cf.a * 0.5 - cf.b * 0.5 + cf.a * (c[0] / double(n)) +
                             cf.b * (c[1] / double(n)) + glm::dvec3(0.5)) *
                            double(n);
            int vi = shared.at(std::make_tuple(static_cast<int>(std::lround(lp.x)),
                                               static_cast<int>(std::lround(lp.y)),
                                               static_cast<int>(std::lround(lp.z))));
            o.uvs.push_back({c[0] / double(n), c[1] / double(n)});
            poly.corners.push_back({vi, static_cast<int>(o.uvs.size()) - 1, -1});
        }
        for (int k = 0; k < static_cast<int>(o.polygons.size()); ++k) {
            int fi = k / (n * n), rest = k % (n * n);
            int j = rest / n, i = rest % n;
            if (fi == 0 && (i == 2 || i == 3) && (j == 2 || j == 3)) {
                if (i == 2 && j == 2)
                    kept.push_back(poly);
                continue;
            }
            kept.push_back(o.polygons[k]);
        }
        o.polygons = kept;
    }
    check_winding(o, "blob", [](const glm::dvec3& c) { return c - glm::dvec3(0, 0.3, 0); });
    return obj;
}

const char* kCrateMtl = "# Lanterne crate materials (paths relative to this file)\n"
                        "newmtl crate_stone\n"
                        "Kd 1 1 1\n"
                        "Ks 1 1 1\n"
                        "Ns 8\n"
                        "map_Kd ../textures/stone_diffuse.png\n"
                        "map_bump ../textures/stone_normal.png\n"
                        "map_Ks ../textures/stone_gloss.png\n"
                        "disp ../textures/stone_height.png\n"
                        "\n"
                        "newmtl crate_lid\n"
                        "Kd 0.55 0.38 0.2\n"
                        "Ks 0.6 0.55 0.45\n"
                        "Ns 32\n"
                        "\n"
                        "newmtl crate_panel\n"
                        "Kd 1 1 1\n"
                        "Ks 1 1 1\n"
                        "Ns 24\n"
                        "map_Kd ../textures/panel_diffuse.png\n"
                        "map_Ks ../textures/panel_gloss.png\n"
                        "map_Ke ../textures/panel_emissive.png\n"
                        "disp ../textures/panel_height.png\n";

} // namespace

int main(int argc, char** argv) {
    if (argc > 2 ||
        (argc == 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help"))) {
        std::fprintf(stderr, "usage: make_content [output-directory]   (default: content)\n");
        return argc > 2 ? 2 : 0;
    }
    fs::path root = argc == 2 ? fs::path(argv[1]) : fs::path("content");
    fs::path tex = root / "textures", models = root / "models";
    std::error_code ec;
    fs::create_directories(tex, ec);
    fs::create_directories(models, ec);
    if (!fs::is_directory(tex) || !fs::is_directory(models)) {
        std::fprintf(stderr, "make_content: cannot create %s\n", root.string().c_str());
        return 1;
    }

    // Stone wall.
    StoneMaps stone = make_stone();
    const double kStoneSlope = 5.0;
    Img normal = normal_from_height(stone.height, kStoneSlope);
    write_png(tex / "stone_diffuse.png", stone.diffuse);
    write_png(tex / "stone_normal.png", normal);
    write_png(tex / "stone_height.png", gray(stone.height));
    write_png(tex / "stone_gloss.png", stone.gloss);
    Img normal_dx = normal;
    for (int y = 0; y < normal_dx.h; ++y)
        for (int x = 0; x < normal_dx.w; ++x)
            normal_dx.at(x, y)[1] = 1.0 - normal_dx.at(x, y)[1];
    write_png(tex / "stone_normal_dx.png", normal_dx);

    // Emissive panel.
    PanelMaps panel = make_panel();
    write_png(tex / "panel_diffuse.png", panel.diffuse);
    write_png(tex / "panel_emissive.png", panel.emissive);
    write_png(tex / "panel_gloss.png", panel.gloss);
    write_png(tex / "panel_height.png", gray(panel.height));

    // Floor tiles, height only.
    write_png(tex / "tiles_height.png", gray(make_tiles_height()));

    // A spot light's projected image.
    write_png(tex / "window_gobo.png", make_window_gobo());

    // Models.
    auto model = [](const char* header, content::PolyMesh mesh, const std::string& mtllib = {}) {
        Obj o;
        o.header = header;
        o.mtllib = mtllib;
        o.mesh = std::move(mesh);
        return o;
    };
    {
        content::PolyMesh room = content::room();
        check_winding(room, "room", [](const glm::dvec3& c) { return glm::dvec3(0, 2, 0) - c; });
        write_obj(models / "room.obj",
                  model("# Lanterne room: 10 x 10 x 4 m, seen from inside (normals inward), UV = "
                        "meters / 2\no room\n",
                        std::move(room)));
    }
    const auto from_center = [](const glm::dvec3& c) { return c; };
    {
        content::PolyMesh cube = content::cube(8);
        check_winding(cube, "cube", from_center);
        write_obj(models / "cube.obj",
                  model("# Lanterne unit cube centered at the origin, 0..1 UVs per face\no cube\n",
                        std::move(cube)));
    }
    {
        content::PolyMesh sphere = content::sphere(32, 16);
        check_winding(sphere, "sphere", from_center);
        write_obj(models / "sphere.obj",
                  model("# Lanterne UV sphere, radius 0.5\no sphere\n", std::move(sphere)));
    }
    {
        content::PolyMesh pillar = content::pillar(24, 6);
        check_winding(pillar, "pillar",
                      [](const glm::dvec3& c) { return glm::dvec3(c.x, c.y - 1.5, c.z); });
        write_obj(models / "pillar.obj",
                  model("# Lanterne pillar: cylinder radius 0.3, height 3, base at y = 0\no "
                        "pillar\n",
                        std::move(pillar)));
    }
    {
        content::PolyMesh torus = content::torus(32, 16);
        check_winding(torus, "torus", [](const glm::dvec3& c) {
            glm::dvec3 radial = glm::normalize(glm::dvec3(c.x, 0, c.z));
            return c - radial * 0.4;
        });
        write_obj(models / "torus.obj",
                  model("# Lanterne torus: major radius 0.4, minor radius 0.15, around Y\no "
                        "torus\n",
                        std::move(torus)));
    }
    {
        // The tutorial's own test: one bumpy quad facing the camera (configs/quad.json).
        content::PolyMesh quad;
        content::add_grid(quad, glm::dvec3(-1, -1, 0), glm::dvec3(2, 0, 0), glm::dvec3(0, 2, 0), 1,
                          1, glm::dvec2(0, 0), glm::dvec2(1, 0), glm::dvec2(0, 1));
        check_winding(quad, "quad", [](const glm::dvec3&) { return glm::dvec3(0, 0, 1); });
        write_obj(models / "quad.obj",
                  model("# Lanterne quad: 2 x 2 m in the z = 0 plane, facing +z, 0..1 UVs\no "
                        "quad\n",
                        std::move(quad)));
    }
    write_text(models / "crate.mtl", kCrateMtl);
    {
        // Front (+z) is the glowing panel, top the plain lid, the rest stone.
        content::PolyMesh crate = content::cube(4, [](int f) {
            return std::string(f == 4 ? "crate_panel" : f == 2 ? "crate_lid" : "crate_stone");
        });
        check_winding(crate, "cube", from_center);
        write_obj(models / "crate.obj",
                  model("# Lanterne crate: unit cube with three MTL materials\n", std::move(crate),
                        "crate.mtl\no crate"));
    }
    write_obj(models / "blob_nonormals.obj", make_blob());
    return 0;
}

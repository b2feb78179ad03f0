// Periodic value noise on base/hash.h's 32-bit hash, for the textures and the
// blob: everything wraps at the image size, so the textures tile seamlessly.
#pragma once

#include "base/hash.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lanterne::content::noise {

inline std::uint32_t hash3(std::uint32_t a, std::uint32_t b, std::uint32_t seed) {
    return hash32(a * 0x9E3779B1U ^ hash32(b * 0x85EBCA77U ^ hash32(seed + 0x68E31DA4U)));
}

// Uniform in [0, 1).
inline double rnd(std::uint32_t a, std::uint32_t b, std::uint32_t seed) {
    return static_cast<double>(hash3(a, b, seed) >> 8) * (1.0 / 16777216.0);
}

inline int wrapi(int v, int n) {
    int r = v % n;
    return r < 0 ? r + n : r;
}

inline double wrapd(double v, double n) {
    double r = std::fmod(v, n);
    return r < 0.0 ? r + n : r;
}

inline double fade(double t) {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}
inline double clamp01(double v) {
    return std::min(1.0, std::max(0.0, v));
}
inline double smoothstep(double e0, double e1, double x) {
    double t = clamp01((x - e0) / (e1 - e0));
    return t * t * (3.0 - 2.0 * t);
}
inline double mix(double a, double b, double t) {
    return a + (b - a) * t;
}

// Value noise on a lattice of `period_x` x `period_y` cells that wraps; x, y in cells.
inline double value_noise(double x, double y, int period_x, int period_y, std::uint32_t seed) {
    double fx = std::floor(x), fy = std::floor(y);
    int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    double tx = fade(x - fx), ty = fade(y - fy);
    auto at = [&](int i, int j) {
        return rnd(static_cast<std::uint32_t>(wrapi(i, period_x)),
                   static_cast<std::uint32_t>(wrapi(j, period_y)), seed);
    };
    double a = mix(at(ix, iy), at(ix + 1, iy), tx);
    double b = mix(at(ix, iy + 1), at(ix + 1, iy + 1), tx);
    return mix(a, b, ty);
}

// Fractal value noise over an image of `size` pixels that wraps; result in [0, 1].
// `cells` is the lattice size of the first octave (must divide nicely into size).
inline double fbm(double px, double py, int size, int cells, int octaves, std::uint32_t seed,
                  double gain = 0.5) {
    double sum = 0.0, amp = 1.0, norm = 0.0;
    int c = cells;
    for (int o = 0; o < octaves; ++o) {
        double s = static_cast<double>(c) / size;
        sum += amp * value_noise(px * s, py * s, c, c, seed + 977U * static_cast<std::uint32_t>(o));
        norm += amp;
        amp *= gain;
        c *= 2;
    }
    return sum / norm;
}

// Anisotropic version (different cell counts along x and y), for brushed metal.
inline double fbm_aniso(double px, double py, int size, int cx, int cy, int octaves,
                        std::uint32_t seed) {
    double sum = 0.0, amp = 1.0, norm = 0.0;
    for (int o = 0; o < octaves; ++o) {
        double sx = static_cast<double>(cx) / size, sy = static_cast<double>(cy) / size;
        std::uint32_t sd = seed + 131U * static_cast<std::uint32_t>(o);
        sum += amp * value_noise(px * sx, py * sy, cx, cy, sd);
        norm += amp;
        amp *= 0.5;
        cx *= 2;
        cy *= 2;
    }
    return sum / norm;
}

} // namespace lanterne::content::noise

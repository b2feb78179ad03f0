// The color pipeline's math, shared by the reference, the reports and the tests
// (the GPU computes the same in its texture units, its sRGB framebuffer and the
// resolve program of engine/lighting/programs.cpp): sRGB transfer functions, the
// exposure factor and the tone curves. Values are per channel.
#pragma once

#include "scene/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace lanterne {

// The scene's "color" choices, in the order of the enums.
inline const std::vector<std::string>& color_encoding_names() {
    static const std::vector<std::string> names = {"linear", "srgb"};
    return names;
}
inline const std::vector<std::string>& tone_curve_names() {
    static const std::vector<std::string> names = {"clamp", "reinhard", "aces"};
    return names;
}

// The range of "exposure_ev": 2^20 is already a million times brighter; beyond
// that a value is a typo, not a choice.
constexpr double exposure_ev_limit = 20.0;

// IEC 61966-2-1, the piecewise curve GL_SRGB8_ALPHA8 and GL_FRAMEBUFFER_SRGB use.
inline double srgb_to_linear(double encoded) {
    return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}
inline double linear_to_srgb(double linear) {
    return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

inline double exposure_scale(double exposure_ev) {
    return std::exp2(exposure_ev);
}

// Narkowicz 2015, "ACES Filmic Tone Mapping Curve": a rational fit of the ACES
// reference rendering and output transforms, without his optional 0.6 pre-scale.
constexpr double aces_a = 2.51, aces_b = 0.03, aces_c = 2.43, aces_d = 0.59, aces_e = 0.14;

// Where each curve's input is clamped before the curve, so that no finite input
// overflows it (issue 19): ACES squares its input, which overflows float above
// 1.8e19 and then divides inf by inf; Reinhard's reciprocal of 1 + x flushes to 0
// above 8.5e37. The clamps change nothing one can see: ACES rises monotonically
// (its derivative's numerator, (ad - bc) x^2 + 2ae x + be, is positive) and
// reaches 1 at x = 7.243, so every input above 8 displays as 1 either way;
// Reinhard at 2^24 is 1 - 6e-8, under a float's half ulp at 1.
constexpr double aces_input_limit = 8.0;
constexpr double reinhard_input_limit = 16777216.0;

// A linear value (already exposed) to the displayable [0, 1].
inline double tone_map(ToneCurve curve, double linear) {
    const double x = std::max(linear, 0.0);
    switch (curve) {
    case ToneCurve::Clamp:
        break;
    case ToneCurve::Reinhard:
        return std::min(x, reinhard_input_limit) / (1.0 + std::min(x, reinhard_input_limit));
    case ToneCurve::Aces: {
        const double a = std::min(x, aces_input_limit);
        return std::clamp(a * (aces_a * a + aces_b) / (a * (aces_c * a + aces_d) + aces_e), 0.0,
                          1.0);
    }
    }
    return std::min(x, 1.0);
}

// Whether the sum reaches its 8-bit output through a program (a tone curve, or the
// sRGB encoding done in the program) rather than a plain copy.
inline bool needs_resolve_program(const ColorPipeline& color) {
    return color.output == ColorEncoding::Srgb || color.tone != ToneCurve::Clamp;
}

// The whole pipeline after the sum of the lights: exposure, tone curve, output
// encoding. The result is the value an 8-bit output stores (times 255).
inline double display_value(const ColorPipeline& color, double linear_sum) {
    double shown = tone_map(color.tone, linear_sum * exposure_scale(color.exposure_ev));
    return color.output == ColorEncoding::Srgb ? linear_to_srgb(shown) : shown;
}

// One line for `lanterne check` and the reports:
// "textures srgb, output srgb, exposure +1 EV, tone aces".
inline std::string describe(const ColorPipeline& color) {
    char exposure[32];
    std::snprintf(exposure, sizeof exposure, "%+g", color.exposure_ev);
    return "textures " + color_encoding_names()[static_cast<std::size_t>(color.textures)] +
           ", output " + color_encoding_names()[static_cast<std::size_t>(color.output)] +
           ", exposure " + exposure + " EV, tone " +
           tone_curve_names()[static_cast<std::size_t>(color.tone)];
}

} // namespace lanterne

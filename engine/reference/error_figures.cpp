// Error figures of a rendered frame against the reference.
#include "reference/reference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace lanterne {

namespace {

// A view-depth step larger than this fraction of the pixel's own depth, between
// neighbours on the same object, is a self-occlusion edge.
constexpr double kDepthStep = 0.02;

std::size_t pixel_count(const ReferenceImage& r) {
    return static_cast<std::size_t>(std::max(r.width, 0)) *
           static_cast<std::size_t>(std::max(r.height, 0));
}

void check_sizes(std::size_t frame_values, const ReferenceImage& r) {
    const std::size_t n = pixel_count(r);
    if (r.rgb.size() != n * 3 || r.object.size() != n || r.depth.size() != n)
        throw std::invalid_argument("compare_with_reference: the reference image is inconsistent");
    if (frame_values != n * 4)
        throw std::invalid_argument("compare_with_reference: the frame has " +
                                    std::to_string(frame_values) + " values, expected " +
                                    std::to_string(n * 4) + " (RGBA of " + std::to_string(r.width) +
                                    "x" + std::to_string(r.height) + ")");
}

// Why compare leaves a pixel out; a pixel both on a silhouette and on a shadow
// boundary counts as a silhouette.
enum class Exclusion : std::uint8_t { None, Silhouette, ShadowBoundary };
std::vector<Exclusion> exclusions(const ReferenceImage& reference);

// Half an 8-bit level: below it a channel is stored as 0.
constexpr double kBlack = 0.5 / 255.0;

// The larger, where a NaN is never dropped (std::max keeps its first argument
// when either is NaN).
double nan_max(double a, double b) {
    return std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::quiet_NaN()
                                          : std::max(a, b);
}

std::string non_finite(const char* image, std::size_t nan, std::size_t inf) {
    std::string s = std::string(image) + " has ";
    if (nan)
        s += std::to_string(nan) + " NaN";
    if (nan && inf)
        s += " and ";
    if (inf)
        s += std::to_string(inf) + " Inf";
    return s + " colour value" + (nan + inf == 1 ? "" : "s");
}

// Sets `invalid_reason` from the counts and, when invalid, withdraws the figures.
void settle_validity(ErrorReport& report) {
    std::string reason;
    auto add = [&](const std::string& part) { reason += (reason.empty() ? "" : "; ") + part; };
    if (report.reference_nan_count + report.reference_inf_count)
        add(non_finite("the reference", report.reference_nan_count, report.reference_inf_count));
    if (report.nan_count + report.inf_count)
        add(non_finite("the frame", report.nan_count, report.inf_count));
    if (report.compared_pixels == 0)
        add(report.excluded_pixels
                ? "no pixel compared: all " + std::to_string(report.excluded_pixels) +
                      (report.shadow_boundary_pixels ? " are silhouette or shadow-boundary pixels"
                                                     : " are silhouette pixels")
                : std::string("no pixel compared: the image is empty"));
    report.invalid_reason = reason;
    if (!report.valid()) {
        const double none = std::numeric_limits<double>::quiet_NaN();
        report.rmse = report.psnr = report.max_abs = report.p99 = none;
    }
}

// `value(i)`: channel value i of the frame (RGBA, top row first) on [0, 1].
template <typename Value>
ErrorReport error_figures(std::size_t frame_values, Value value, const ReferenceImage& reference) {
    check_sizes(frame_values, reference);
    ErrorReport report;
    report.space = reference.encoding;
    const std::size_t n = pixel_count(reference);
    const std::vector<Exclusion> excluded = exclusions(reference);
    std::vector<double> errors;
    errors.reserve(n * 3);
    double sum_sq = 0.0;
    bool identical = true; // not sum_sq == 0, which tiny errors' squares underflow to
    for (std::size_t i = 0; i < n; ++i) {
        double frame_max = 0.0, reference_max = 0.0;
        bool finite = true;
        const bool skip = excluded[i] != Exclusion::None;
        for (int c = 0; c < 3; ++c) {
            const double v = value(4 * i + static_cast<std::size_t>(c));
            const double r = reference.rgb[3 * i + static_cast<std::size_t>(c)];
            report.nan_count += std::isnan(v);
            report.inf_count += std::isinf(v);
            report.reference_nan_count += std::isnan(r);
            report.reference_inf_count += std::isinf(r);
            finite = finite && std::isfinite(v) && std::isfinite(r);
            if (skip)
                continue;
            // A non-finite value withdraws the figures (settle_validity); 1 keeps
            // NaN out of nth_element, whose ordering it would break.
            const double e = std::isfinite(v) && std::isfinite(r) ? std::abs(v - r) : 1.0;
            identical = identical && e == 0.0;
            errors.push_back(e);
            sum_sq += e * e;
            report.max_abs = nan_max(report.max_abs, e);
            frame_max = nan_max(frame_max, v);
            reference_max = nan_max(reference_max, r);
        }
        if (skip) {
            report.excluded_pixels += 1;
            report.shadow_boundary_pixels += excluded[i] == Exclusion::ShadowBoundary;
            continue;
        }
        report.compared_pixels += 1;
        if (finite && ((frame_max < kBlack && reference_max > kBlackMismatchLit) ||
                       (reference_max < kBlack && frame_max > kBlackMismatchLit)))
            report.black_mismatch_pixels += 1;
    }
    if (!errors.empty()) {
        report.rmse = std::sqrt(sum_sq / double(errors.size()));
        // 100 dB is kept for identical images: a tiny but nonzero error (which
        // the formula would put above 100 dB) scores just below.
        report.psnr = psnr_of(report.rmse, identical);
        // Nearest rank: the smallest error that at least 99% of the errors do not exceed.
        std::size_t rank = static_cast<std::size_t>(std::ceil(0.99 * double(errors.size())));
        rank = std::clamp<std::size_t>(rank, 1, errors.size()) - 1;
        std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(rank),
                         errors.end());
        report.p99 = errors[rank];
    }
    settle_validity(report);
    return report;
}

// A pixel is excluded when it lies on a silhouette, where rasterization (float
// coverage at the pixel center) and ray casting (double) may legitimately see
// different surfaces. With o the object a pixel sees (-1 for nothing) and d its
// view depth, pixel p is excluded when one of its 4 neighbours q
//   - sees a different object: an outline, or an edge against the background, or
//   - sees the same object across a depth jump, an occlusion of the object by
//     itself: |d_q - d_p| > 2% of d_p and more than 4 times the step on p's other
//     side (at the image border, the step beyond q). A smooth surface, even at a grazing angle, or
//     a fold such as a room's corner, steps alike on both sides and is compared.
// Folds (a room's corner, a box's edge) are compared like any other pixel: the
// issue allows silhouettes alone. Only a one-pixel band on each side of an
// edge; nothing else is excluded but the shadow boundaries the reference flags
// (ReferenceImage::shadow_boundary, see exclusions).
std::vector<bool> geometric_silhouettes(const ReferenceImage& reference) {
    const int w = reference.width, h = reference.height;
    const std::size_t n = pixel_count(reference);
    std::vector<bool> mask(n, false);
    if (reference.object.size() != n || reference.depth.size() != n ||
        reference.triangle.size() != n)
        return mask;
    auto index = [w](int x, int y) { return static_cast<std::size_t>(y) * w + x; };
    const int steps[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t i = index(x, y);
            const std::int32_t o = reference.object[i];
            const double d = reference.depth[i];
            bool edge = false;
            for (const auto& step : steps) {
                const int qx = x + step[0], qy = y + step[1];
                if (qx < 0 || qy < 0 || qx >= w || qy >= h)
                    continue;
                const std::size_t q = index(qx, qy);
                if (reference.object[q] != o) {
                    edge = true;
                    break;
                }
                if (o < 0)
                    continue;
                const double jump = std::abs(reference.depth[q] - d);
                const int ox = x - step[0], oy = y - step[1];
                const bool has_other =
                    ox >= 0 && oy >= 0 && ox < w && oy < h && reference.object[index(ox, oy)] == o;
                // At the image border, the step beyond q stands in for p's other side.
                const int fx = qx + step[0], fy = qy + step[1];
                const bool has_far =
                    fx >= 0 && fy >= 0 && fx < w && fy < h && reference.object[index(fx, fy)] == o;
                const double other =
                    has_other ? std::abs(d - reference.depth[index(ox, oy)])
                    : has_far ? std::abs(reference.depth[index(fx, fy)] - reference.depth[q])
                              : 0.0;
                if (jump > kDepthStep * d && jump > 4.0 * other) {
                    edge = true;
                    break;
                }
            }
            if (edge)
                mask[i] = true;
        }
    }
    return mask;
}

std::vector<Exclusion> exclusions(const ReferenceImage& reference) {
    // Supersampled at the GL's sample positions, silhouettes are compared too.
    const std::vector<bool> silhouettes = reference.exclude_silhouettes
                                              ? geometric_silhouettes(reference)
                                              : std::vector<bool>(pixel_count(reference), false);
    std::vector<Exclusion> out(silhouettes.size(), Exclusion::None);
    // A reference made without the flags (an older caller's, a test's) has none.
    const bool flagged = reference.shadow_boundary.size() == out.size();
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = silhouettes[i]                            ? Exclusion::Silhouette
                 : flagged && reference.shadow_boundary[i] ? Exclusion::ShadowBoundary
                                                           : Exclusion::None;
    return out;
}

} // namespace

std::vector<bool> silhouette_mask(const ReferenceImage& reference) {
    const std::vector<Exclusion> excluded = exclusions(reference);
    std::vector<bool> mask(excluded.size());
    for (std::size_t i = 0; i < excluded.size(); ++i)
        mask[i] = excluded[i] != Exclusion::None;
    return mask;
}

bool within_bounds(const ErrorReport& report, double min_psnr) {
    return report.valid() && report.black_mismatch_pixels == 0 && report.psnr >= min_psnr;
}

ErrorReport compare_with_reference(const std::vector<float>& rgba,
                                   const ReferenceImage& reference) {
    return error_figures(
        rgba.size(), [&](std::size_t i) { return double(rgba[i]); }, reference);
}

ErrorReport compare_with_reference(const std::vector<std::uint8_t>& rgba,
                                   const ReferenceImage& reference) {
    return error_figures(
        rgba.size(), [&](std::size_t i) { return double(rgba[i]) / 255.0; }, reference);
}

ErrorReport compare_with_reference(const std::vector<std::uint8_t>& rgba,
                                   const std::vector<float>& unclamped,
                                   const ReferenceImage& reference) {
    if (unclamped.size() != rgba.size())
        throw std::invalid_argument("compare_with_reference: the float render has " +
                                    std::to_string(unclamped.size()) + " values, the frame " +
                                    std::to_string(rgba.size()));
    ErrorReport report = compare_with_reference(rgba, reference);
    for (std::size_t i = 0; i < unclamped.size(); ++i) {
        if (i % 4 == 3)
            continue; // alpha is not a colour
        report.nan_count += std::isnan(unclamped[i]);
        report.inf_count += std::isinf(unclamped[i]);
    }
    settle_validity(report);
    return report;
}

std::vector<std::uint8_t> error_heat_map(const std::vector<float>& rgba,
                                         const ReferenceImage& reference, double full_scale) {
    check_sizes(rgba.size(), reference);
    const std::size_t n = pixel_count(reference);
    const std::vector<bool> excluded = silhouette_mask(reference);
    std::vector<std::uint8_t> out(n * 4, 255);
    auto byte = [](double v) {
        return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
    };
    for (std::size_t i = 0; i < n; ++i) {
        std::uint8_t* p = &out[4 * i];
        if (excluded[i]) {
            p[0] = 0;
            p[1] = 0;
            p[2] = 255;
            continue;
        }
        double e = 0.0;
        for (int c = 0; c < 3; ++c) {
            const double v = rgba[4 * i + static_cast<std::size_t>(c)];
            const double r = reference.rgb[3 * i + static_cast<std::size_t>(c)];
            // A NaN in either image shows as full error, never as none.
            e = std::max(e, std::isfinite(v) && std::isfinite(r) ? std::abs(v - r) : 1.0);
        }
        // 0 black, 1/3 red, 2/3 yellow, 1 (full scale and beyond) white.
        const double s =
            full_scale > 0.0 ? std::clamp(e / full_scale, 0.0, 1.0) : (e > 0.0 ? 1.0 : 0.0);
        p[0] = byte(3.0 * s);
        p[1] = byte(3.0 * s - 1.0);
        p[2] = byte(3.0 * s - 2.0);
    }
    return out;
}

double psnr_of(double rmse, bool identical) {
    return identical ? 100.0 : std::min(99.99, -20.0 * std::log10(rmse));
}

} // namespace lanterne

// Error figures of a rendered frame against the reference.
#include "reference/reference.h"

#include <algorithm>
#include <cmath>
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

// `value(i)`: channel value i of the frame (RGBA, top row first) on [0, 1].
template <typename Value>
ErrorReport compare(std::size_t frame_values, Value value, const ReferenceImage& reference) {
    check_sizes(frame_values, reference);
    ErrorReport report;
    const std::size_t n = pixel_count(reference);
    const std::vector<bool> excluded = silhouette_mask(reference);
    std::vector<double> errors;
    errors.reserve(n * 3);
    double sum_sq = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) {
            const double v = value(4 * i + static_cast<std::size_t>(c));
            if (std::isnan(v))
                report.nan_count += 1;
            else if (std::isinf(v))
                report.inf_count += 1;
            if (excluded[i])
                continue;
            const double e = std::isfinite(v)
                                 ? std::abs(v - reference.rgb[3 * i + static_cast<std::size_t>(c)])
                                 : 1.0;
            errors.push_back(e);
            sum_sq += e * e;
            report.max_abs = std::max(report.max_abs, e);
        }
        if (excluded[i])
            report.excluded_pixels += 1;
        else
            report.compared_pixels += 1;
    }
    if (errors.empty()) {
        report.psnr = 100.0;
        return report;
    }
    report.rmse = std::sqrt(sum_sq / double(errors.size()));
    report.psnr = report.rmse > 0.0 ? std::min(100.0, 20.0 * std::log10(1.0 / report.rmse)) : 100.0;
    // Nearest rank: the smallest error that at least 99% of the errors do not exceed.
    std::size_t rank = static_cast<std::size_t>(std::ceil(0.99 * double(errors.size())));
    rank = std::clamp<std::size_t>(rank, 1, errors.size()) - 1;
    std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(rank),
                     errors.end());
    report.p99 = errors[rank];
    return report;
}

} // namespace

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
// edge; nothing else is excluded.
std::vector<bool> silhouette_mask(const ReferenceImage& reference) {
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

ErrorReport compare_with_reference(const std::vector<float>& rgba,
                                   const ReferenceImage& reference) {
    return compare(
        rgba.size(), [&](std::size_t i) { return double(rgba[i]); }, reference);
}

ErrorReport compare_with_reference(const std::vector<std::uint8_t>& rgba,
                                   const ReferenceImage& reference) {
    return compare(
        rgba.size(), [&](std::size_t i) { return double(rgba[i]) / 255.0; }, reference);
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
            e = std::max(e, std::isfinite(v)
                                ? std::abs(v - reference.rgb[3 * i + static_cast<std::size_t>(c)])
                                : 1.0);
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

} // namespace lanterne

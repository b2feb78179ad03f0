// The exact answer: a CPU ray caster of the same scene, camera and time that
// computes the lighting equation in double precision, and the error figures
// of a rendered frame against it.
#pragma once

#include "scene/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace lanterne {

struct ReferenceOptions {
    int threads = 0; // 0: one per hardware thread
    // The same parts of the equation the GPU path can leave out.
    bool specular = true, parallax = true, attenuation = true, emissive = true, normal_maps = true;
};

struct ReferenceImage {
    int width = 0, height = 0;
    // Linear RGB per pixel, top row first, already clamped once to [0, 1]
    // (the sum over lights is accumulated unclamped).
    std::vector<double> rgb;
    // Per pixel: the surface hit, -1 for none. `object` indexes Scene::objects;
    // `triangle` is a scene-wide triangle id; `depth` the view-space distance.
    std::vector<std::int32_t> object, triangle;
    std::vector<double> depth;
    double seconds = 0.0; // wall time of the render
    int threads_used = 0;
};

ReferenceImage render_reference(const Scene& scene, const CameraState& camera, double time,
                                int width, int height, const ReferenceOptions& options = {});

// Portable float map (PFM, little-endian RGB, bottom row first as the format says).
bool write_pfm(const std::string& path, const ReferenceImage& image, std::string* error);
// 8-bit RGBA of the reference, rounded as a framebuffer would store it.
std::vector<std::uint8_t> to_rgba8(const ReferenceImage& image);

// Error of a rendered frame (RGBA8 or float RGBA, top row first) against the
// reference, on [0, 1] values per channel, over the pixels not excluded.
struct ErrorReport {
    double rmse = 0.0;
    double psnr = 0.0; // dB; capped at 100 for identical images
    double max_abs = 0.0;
    double p99 = 0.0; // 99th percentile of the per-channel absolute error
    std::size_t compared_pixels = 0;
    // Silhouette pixels, where rasterization and ray casting may legitimately
    // see different surfaces; the only exclusion.
    std::size_t excluded_pixels = 0;
    std::size_t nan_count = 0, inf_count = 0; // channel values of the frame
};
ErrorReport compare_with_reference(const std::vector<float>& rgba, const ReferenceImage& reference);
ErrorReport compare_with_reference(const std::vector<std::uint8_t>& rgba,
                                   const ReferenceImage& reference);
// Which pixels compare_with_reference leaves out (true = excluded).
std::vector<bool> silhouette_mask(const ReferenceImage& reference);
// A heat map of the per-pixel maximum channel error: black at 0, through red and
// yellow to white at `full_scale`; excluded pixels blue. RGBA8, top row first.
std::vector<std::uint8_t> error_heat_map(const std::vector<float>& rgba,
                                         const ReferenceImage& reference, double full_scale = 0.1);

} // namespace lanterne

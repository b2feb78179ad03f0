// The exact answer: a CPU ray caster of the same scene, camera and time that
// computes the lighting equation in double precision, and the error figures
// of a rendered frame against it.
#pragma once

#include "geometry/camera.h"
#include "scene/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace lanterne {

struct ReferenceOptions {
    int threads = 0; // 0: one per hardware thread
    // The same parts of the equation the GPU path can leave out.
    bool specular = true, parallax = true, attenuation = true, emissive = true, normal_maps = true;
    bool shadows = true; // off: no light's shadows, as RenderToggles::shadows
    // > 0: textures with a side beyond it are sampled as the GPU path stores them,
    // downscaled_to_fit (scene/image.h), so that the error of a frame measures the
    // pipeline and not the downscale (backend/back_end.h: texture_side_limit).
    // 0: the images as loaded, the exact answer.
    int texture_side_limit = 0;
    // Supersampling, as the GL multisamples (RenderSettings::antialias): a ray per
    // position, each a point of the pixel as GL_SAMPLE_POSITION gives it (0 to 1
    // from the pixel's lower-left corner, y up). Empty: one ray through the center.
    // As multisampling does, each sample's ray finds the surface covering it and
    // its shadows (the stencil is per sample), and that surface is shaded where the
    // pixel's center ray meets its triangle's plane (a fragment program runs once
    // per pixel and triangle, its interpolants at the center). The pixel is the
    // mean of its samples' displayable linear values (after the exposure and the
    // tone curve or clamp, before the output encoding), as a GL resolve averages
    // linear values before encoding (backend execute.cpp: resolve_samples).
    std::vector<glm::dvec2> sample_positions;
};

// The standard sample positions of 2, 4 and 8 samples (Direct3D's, which Mesa and
// most GLs use), as GL_SAMPLE_POSITION reports them; empty for 1 or another count.
// For `lanterne reference` without a GL context, and where the GL reports none.
std::vector<glm::dvec2> standard_sample_positions(int samples);
// The positions `samples` names: `reported` (x, y pairs, the GL's) when it holds
// that many, else the standard table's. Empty for 1.
std::vector<glm::dvec2> sample_positions_for(int samples, const std::vector<float>& reported);

struct ReferenceImage {
    int width = 0, height = 0;
    // RGB per pixel, top row first, as the output shows it: the sum over lights,
    // accumulated unclamped, through the scene's color pipeline (exposure, tone
    // curve or a clamp to [0, 1], output encoding). With the default pipeline
    // that is linear RGB clamped once; with "output": "srgb" it is sRGB-encoded.
    std::vector<double> rgb;
    ColorEncoding encoding = ColorEncoding::Linear; // of `rgb`: the scene's "color"/"output"
    // Per pixel: the surface hit, -1 for none. `object` indexes Scene::objects;
    // `triangle` is a scene-wide triangle id; `depth` the view-space distance.
    std::vector<std::int32_t> object, triangle;
    std::vector<double> depth;
    // Per pixel, 1 where the shadow ray of a light with "shadows" passes near a
    // silhouette edge of a caster (as that light sees it), lit or not: a hard
    // shadow's edge, which a rasterized stencil shadow may draw a pixel away.
    // Only pixels that light reaches past its normal and radius tests are flagged.
    std::vector<std::uint8_t> shadow_boundary;
    // Rays per pixel: ReferenceOptions::sample_positions' count, 1 without.
    int samples = 1;
    // Whether comparisons leave silhouette pixels out: with one sample, where
    // rasterization and ray casting may see different surfaces at a pixel center;
    // not with several, where both sides average the same sample positions.
    bool exclude_silhouettes = true;
    double seconds = 0.0; // wall time of the render
    int threads_used = 0;
};

ReferenceImage render_reference(const Scene& scene, const CameraState& camera, double time,
                                int width, int height, const ReferenceOptions& options = {});

// Portable float map (PFM, little-endian RGB, bottom row first as the format says),
// to a path the user named (base/files.h: a FIFO or device written in place).
bool write_pfm(const std::string& path, const ReferenceImage& image, std::string* error);
// 8-bit RGBA of the reference, rounded as a framebuffer would store it.
std::vector<std::uint8_t> to_rgba8(const ReferenceImage& image);

// Error of a rendered frame (RGBA8 or float RGBA, top row first) against the
// reference, on [0, 1] values per channel, over the pixels not excluded.
//
// A comparison is invalid, and has no error figures, when either image holds a
// NaN or Inf colour value (in any pixel, excluded or not: a non-finite value is
// a bug of whichever renderer produced it, never a small error) or when no pixel
// was compared (an empty image, or every pixel a silhouette). An invalid report
// names why in `invalid_reason` and holds NaN in rmse, psnr, max_abs and p99, so
// that no comparison with a bound holds; gate on within_bounds(), not on psnr.
struct ErrorReport {
    double rmse = 0.0;
    // dB: exactly 100 only when every compared value is equal (rmse exactly 0);
    // any other image scores 20 log10(1 / rmse), capped at 99.99.
    double psnr = 0.0;
    double max_abs = 0.0;
    double p99 = 0.0; // 99th percentile of the per-channel absolute error
    std::size_t compared_pixels = 0;
    // Every pixel left out: silhouette pixels, where rasterization and ray casting
    // may legitimately see different surfaces, and shadow-boundary pixels
    // (ReferenceImage::shadow_boundary).
    std::size_t excluded_pixels = 0;
    // The part of excluded_pixels left out as shadow boundaries only (not also on
    // a silhouette): excluded_pixels - shadow_boundary_pixels are silhouettes.
    std::size_t shadow_boundary_pixels = 0;
    std::size_t nan_count = 0, inf_count = 0;                     // colour values of the frame
    std::size_t reference_nan_count = 0, reference_inf_count = 0; // and of the reference
    // Compared pixels black in one image (every channel below 0.5/255, 0 in 8
    // bits) and lit in the other (a channel above kBlackMismatchLit): a missing
    // or spurious light or surface, which no averaged figure may hide.
    std::size_t black_mismatch_pixels = 0;
    std::string invalid_reason; // empty when valid
    // The space the figures are measured in: that of the output values a user
    // sees (the 8-bit values, sRGB-encoded when the scene's output is sRGB).
    ColorEncoding space = ColorEncoding::Linear;

    bool valid() const { return invalid_reason.empty(); }
};
// Twice the most any tier legitimately lights a pixel the reference sees black:
// past a light's reach, a 3D attenuation texture interpolates toward texels
// still inside it, up to 13 levels of the light's power with a 16-side texture
// (7 with 32, 4 with 64; 14 measured for a light of intensity 2 over a white
// floor without ambient light). 8-bit rounding is half a level. A light bright
// enough to cross it makes a halo that is a visible error.
constexpr double kBlackMismatchLit = 32.0 / 255.0;

// True only when the report is valid, has no black mismatch and reaches `min_psnr`.
bool within_bounds(const ErrorReport& report, double min_psnr);
// PSNR of an RMSE on [0, 1] values: 100 dB for identical images alone (every
// compared error exactly 0), anything else 20 log10(1 / rmse) capped at 99.99.
double psnr_of(double rmse, bool identical);

ErrorReport compare_with_reference(const std::vector<float>& rgba, const ReferenceImage& reference);
ErrorReport compare_with_reference(const std::vector<std::uint8_t>& rgba,
                                   const ReferenceImage& reference);
// An 8-bit frame cannot hold NaN or Inf: `unclamped` is a float render of the same
// frame (RGBA, same size), where whatever the programs computed survives. Its
// NaN and Inf go in nan_count and inf_count (and make the report invalid); the
// figures are those of `rgba`, the frame as displayed.
ErrorReport compare_with_reference(const std::vector<std::uint8_t>& rgba,
                                   const std::vector<float>& unclamped,
                                   const ReferenceImage& reference);
// Which pixels compare_with_reference leaves out (true = excluded): silhouettes,
// and the shadow boundaries the reference flagged.
std::vector<bool> silhouette_mask(const ReferenceImage& reference);
// A heat map of the per-pixel maximum channel error: black at 0, through red and
// yellow to white at `full_scale`; excluded pixels blue. RGBA8, top row first.
std::vector<std::uint8_t> error_heat_map(const std::vector<float>& rgba,
                                         const ReferenceImage& reference, double full_scale = 0.1);

} // namespace lanterne

// Which draws need mipmaps. A surface whose textures are magnified everywhere
// on screen is sampled at level 0 by trilinear filtering anyway (GL switches to
// the magnification filter where the level of detail is at most 0), so it can
// be drawn bilinearly, and on a rasterizer in software (llvmpipe) without the
// cost of the level-of-detail computation. The image stays the same but where
// parallax shifts a lookup across a step of the height map: there the shifted
// coordinates' derivative made trilinear pick a coarser level, and bilinear
// keeps level 0, as the reference samples.
// Context-free: the front end's half, tested without GL.
#pragma once

#include "frontend/plan.h"

#include <vector>

namespace lanterne {

// Per object and submesh (parallel to CullData's): how many texels of the
// submesh material's largest texture one meter of its surface spans at most,
// over its triangles, after the object's transform and uv_scale; 0 when the
// material has no texture.
struct TexelDensity {
    std::vector<std::vector<double>> per_submesh; // [object][submesh]
};
TexelDensity texel_density(const Scene& scene, const CullData& cull);

// A bound on the texels one pixel step spans anywhere on `cluster` (GL's rho,
// the texture's own scale folded into `texels_per_meter`), or HUGE_VAL where
// none is known (a curved cluster, one seen edge-on). For a flat cluster seen
// from `eye` at height h above its plane, a pixel step moves the point hit by
// at most z * d / (f * h): z its depth along the view axis, d its distance from
// the eye, f the focal length in pixels; z and d peak at corners of the bounds.
double texels_per_pixel_bound(const Cluster& cluster, double texels_per_meter,
                              const FramePlan& plan);

// Clears `minified` on each ambient draw and interaction of `plan` whose
// clusters are all proven magnified (the bound at most 1 texel per pixel).
void mark_magnified_draws(FramePlan& plan, const CullData& cull, const TexelDensity& density);

} // namespace lanterne

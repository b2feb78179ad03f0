// Where a scene asks more of float than it has (issue 19): the GPU interpolates
// texture coordinates and camera-relative positions in 32-bit float, so very large
// UVs step across texels and very long triangles blur their lighting near a light.
// The reference, in double, sees neither; a load-time warning says what to change.
#pragma once

#include "base/diagnostics.h"
#include "scene/scene.h"

namespace lanterne {

// A texture coordinate's float step (half an ulp: |u| * 2^-24) may reach this
// fraction of a texel of the largest texture its material samples.
constexpr double uv_step_limit_texels = 0.5;
// A triangle may be this many times longer than the radius of a point or spot light
// in the scene: camera-relative positions interpolated across it in float are off by
// up to its length times 2^-24, which at 65536 radii is 1/256 of a radius, the
// smallest change an 8-bit pixel shows in the light's falloff and direction.
constexpr double triangle_length_limit_radii = 65536.0;

// One warning per object that crosses either limit, at its "/objects/<index>".
void warn_float_precision(const Scene& scene, Diagnostics& diag);

} // namespace lanterne

// Texture sampling of the reference, as the GPU path samples: private to the
// reference (and its tests).
#pragma once

#include "assets/assets.h"

#include <glm/glm.hpp>

namespace lanterne::reference {

// GL_LINEAR with GL_REPEAT, no mipmaps, on the texture as the renderer uploads
// it: texel values are bytes / 255 and the image's rows are flipped (GL's t = 0
// is the image's last row). x = u * W - 0.5, y = v * H - 0.5 in GL rows counted
// from the bottom; the four texels around (x, y), indices wrapped, blended by
// the fractional parts. A null or empty image is the renderer's 1x1 white
// stand-in; non-finite coordinates give 0. `srgb`: the texture is
// GL_SRGB8_ALPHA8, whose texels are decoded to linear before the blend.
glm::dvec4 sample_texture(const Image* image, glm::dvec2 uv, bool srgb = false);

} // namespace lanterne::reference

// Texture sampling of the reference, as the GPU path samples: private to the
// reference (and its tests).
#pragma once

#include "scene/image.h"

#include <glm/glm.hpp>

namespace lanterne::reference {

// How the renderer uploads a texture, as far as sampling sees it.
struct TextureSampling {
    bool srgb = false;  // GL_SRGB8_ALPHA8: texels decoded to linear before the blend
    bool clamp = false; // GL_CLAMP_TO_EDGE (MTL -clamp on) instead of GL_REPEAT
};

// GL_LINEAR with GL_REPEAT or GL_CLAMP_TO_EDGE, no mipmaps, on the texture as the
// renderer uploads it: texel values are bytes / 255 (decoded from sRGB when
// `sampling.srgb`) and the image's rows are flipped (GL's t = 0 is the image's last
// row). x = u * W - 0.5, y = v * H - 0.5 in GL rows counted from the bottom; the
// four texels around (x, y), indices wrapped or clamped, blended by the fractional
// parts. A null or empty image is the renderer's 1x1 white stand-in; non-finite
// coordinates give 0.
glm::dvec4 sample_texture(const Image* image, glm::dvec2 uv, TextureSampling sampling = {});

} // namespace lanterne::reference

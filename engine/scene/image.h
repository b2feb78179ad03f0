// An image as the scene holds it (8-bit RGBA, rows top to bottom) and what the
// engine does to one in memory; reading and writing files is io's (io/image_file.h).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace lanterne {

// Always 8-bit RGBA, rows top to bottom as in the file.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba; // width * height * 4

    bool empty() const { return rgba.empty(); }
    glm::vec4 texel(int x, int y) const; // [0,1] per channel, coordinates clamped
};

// Flips the green channel (DirectX-convention normal maps to OpenGL convention).
void flip_green(Image& image);
// 255 - v in red, green and blue (a depth map, white deep, to a height map).
void invert_colors(Image& image);
// A tangent-space normal map derived from a height map (red channel as height),
// by central differences with wrap-around; `strength` scales the slopes.
Image normal_map_from_height(const Image& height, float strength = 2.0f);
// The image box-filtered by halves until neither side exceeds `max_side` (a
// GPU's GL_MAX_TEXTURE_SIZE); the image itself when it already fits.
Image downscaled_to_fit(const Image& image, int max_side);
// The mean of each channel over the image, in [0, 1]; zero for an empty image.
glm::vec4 mean_color(const Image& image);

} // namespace lanterne

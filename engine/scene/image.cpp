#include "scene/image.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace lanterne {

glm::vec4 Image::texel(int x, int y) const {
    if (width <= 0 || height <= 0 ||
        rgba.size() < static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4)
        return glm::vec4(0.0f);
    x = std::clamp(x, 0, width - 1);
    y = std::clamp(y, 0, height - 1);
    const std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
    return glm::vec4(p[0], p[1], p[2], p[3]) / 255.0f;
}

void flip_green(Image& image) {
    for (std::size_t i = 1; i < image.rgba.size(); i += 4)
        image.rgba[i] = static_cast<std::uint8_t>(255 - image.rgba[i]);
}

glm::vec4 mean_color(const Image& image) {
    if (image.empty())
        return glm::vec4(0.0f);
    // Sums in double: a 4096^2 image would lose whole texels in a float sum.
    glm::dvec4 sum(0.0);
    for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4)
        sum += glm::dvec4(image.rgba[i], image.rgba[i + 1], image.rgba[i + 2], image.rgba[i + 3]);
    return glm::vec4(sum / (255.0 * double(image.rgba.size() / 4)));
}

Image normal_map_from_height(const Image& height, float strength) {
    Image out;
    const int w = height.width;
    const int h = height.height;
    if (w <= 0 || h <= 0 ||
        height.rgba.size() < static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4)
        return out;
    out.width = w;
    out.height = h;
    out.rgba.resize(static_cast<std::size_t>(w) * h * 4);

    auto at = [&](int x, int y) {
        x = ((x % w) + w) % w; // wrap-around: the texture tiles
        y = ((y % h) + h) % h;
        return height.rgba[(static_cast<std::size_t>(y) * w + x) * 4] / 255.0f;
    };
    auto encode = [](float c) {
        float v = std::round((c * 0.5f + 0.5f) * 255.0f);
        return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 255.0f));
    };

    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            // u grows to the right, v grows upward (towards lower row indices).
            float dhdu = (at(x + 1, y) - at(x - 1, y)) * 0.5f;
            float dhdv = (at(x, y - 1) - at(x, y + 1)) * 0.5f;
            glm::vec3 n(-dhdu * strength, -dhdv * strength, 1.0f);
            float len = glm::length(n);
            n = (std::isfinite(len) && len > 0.0f) ? n / len : glm::vec3(0.0f, 0.0f, 1.0f);
            std::uint8_t* p = &out.rgba[(static_cast<std::size_t>(y) * w + x) * 4];
            p[0] = encode(n.x);
            p[1] = encode(n.y);
            p[2] = encode(n.z);
            p[3] = 255;
        }
    }
    return out;
}

void invert_colors(Image& image) {
    for (std::size_t i = 0; i < image.rgba.size(); ++i)
        if (i % 4 != 3)
            image.rgba[i] = static_cast<std::uint8_t>(255 - image.rgba[i]);
}

Image downscaled_to_fit(const Image& image, int max_side) {
    Image out = image;
    if (max_side < 1)
        return out;
    while (out.width > max_side || out.height > max_side) {
        // Halve only the axes that are too long, so a 32768x4 strip keeps its 4 rows.
        const int sx = out.width > max_side ? 2 : 1, sy = out.height > max_side ? 2 : 1;
        Image half;
        half.width = (out.width + sx - 1) / sx;
        half.height = (out.height + sy - 1) / sy;
        half.rgba.resize(static_cast<std::size_t>(half.width) * half.height * 4);
        for (int y = 0; y < half.height; ++y)
            for (int x = 0; x < half.width; ++x)
                for (int c = 0; c < 4; ++c) {
                    int sum = 0, count = 0;
                    for (int j = 0; j < sy; ++j)
                        for (int i = 0; i < sx; ++i) {
                            const int px = std::min(x * sx + i, out.width - 1);
                            const int py = std::min(y * sy + j, out.height - 1);
                            sum += out.rgba[(static_cast<std::size_t>(py) * out.width + px) * 4 +
                                            static_cast<std::size_t>(c)];
                            ++count;
                        }
                    half.rgba[(static_cast<std::size_t>(y) * half.width + x) * 4 +
                              static_cast<std::size_t>(c)] =
                        static_cast<std::uint8_t>((sum + count / 2) / count);
                }
        out = std::move(half);
    }
    return out;
}

} // namespace lanterne

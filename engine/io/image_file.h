// Image files: reading (stb_image, checked before decoding) and writing PNGs atomically.
#pragma once

#include "base/diagnostics.h"
#include "base/files.h"
#include "scene/image.h"

#include <cstdint>
#include <string>

namespace lanterne {

// Loads PNG/JPEG/TGA/BMP. On failure (missing, unreadable, unsupported, truncated,
// outside `confinement`, more than `max_pixels` pixels by its header) reports to `diag`
// under `file`/`json_path` and returns an empty image.
Image load_image(const std::string& path, const std::string& file, const std::string& json_path,
                 Diagnostics& diag, const Confinement& confinement = {},
                 long long max_pixels = kMaxImagePixels);
// Writes a PNG atomically (base/files.h: a temporary beside it, renamed over
// `path`, removed on failure; `name` says what becomes of a device or FIFO there).
// Returns false and sets `error` on failure.
bool write_png_atomic(const std::string& path, int width, int height, int channels,
                      const std::uint8_t* pixels, std::string* error,
                      OutputName name = OutputName::Made);

} // namespace lanterne

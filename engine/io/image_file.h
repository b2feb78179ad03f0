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
// The size an image file's header claims, after the checks load_image makes before
// decoding and without decoding a pixel: for a budget over many images. False, with
// `error` the message load_image would give ("cannot read image ...", "cannot decode
// image ..."), when those checks refuse the file.
bool read_image_size(const std::string& path, const Confinement& confinement, int* width,
                     int* height, std::string* error);
// Writes a PNG atomically (base/files.h: a temporary beside it, renamed over
// `path`, removed on failure; `name` says what becomes of a device or FIFO there).
// Returns false and sets `error` on failure.
bool write_png_atomic(const std::string& path, int width, int height, int channels,
                      const std::uint8_t* pixels, std::string* error,
                      OutputName name = OutputName::Made);

} // namespace lanterne

#include "io/image_file.h"

#include "base/files.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace lanterne {

namespace fs = std::filesystem;

namespace {

// Debian 12's stb_image (2.27) builds a Huffman table from a DHT segment's 16
// counts without checking they sum to at most 256, and writes past the table when
// they do (fixed upstream in 2.28). So every JPEG stream is walked here first, the
// way stb walks it, and any DHT that stb could overrun is refused. Returns why
// the stream is refused, or "" when stb may see it.
std::string jpeg_stream_problem(const unsigned char* p, std::size_t n) {
    std::size_t pos = 0;
    // stb accepts fill bytes (0xFF) before the SOI marker too.
    while (pos < n && p[pos] == 0xFF)
        ++pos;
    if (pos == 0 || pos >= n || p[pos] != 0xD8)
        return ""; // not a JPEG: stb's JPEG decoder will not run
    ++pos;
    bool in_scan = false;
    while (pos < n) {
        if (p[pos] != 0xFF) {
            // Entropy-coded data, or junk between segments that stb skips byte by byte.
            ++pos;
            continue;
        }
        while (pos < n && p[pos] == 0xFF)
            ++pos;
        if (pos >= n)
            break;
        const unsigned char marker = p[pos++];
        if (marker == 0x00 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) {
            if (!in_scan && marker != 0x01)
                return "invalid JPEG: stray marker at byte " + std::to_string(pos - 1);
            continue; // stuffed 0xFF or restart: still in the scan data
        }
        if (marker == 0xD9)
            return ""; // EOI: stb reads no further
        if (n - pos < 2)
            return "truncated JPEG: segment length missing at byte " + std::to_string(pos);
        const std::size_t length = (std::size_t(p[pos]) << 8) | p[pos + 1];
        if (length < 2)
            return "invalid JPEG: segment length " + std::to_string(length) + " at byte " +
                   std::to_string(pos);
        if (length > n - pos)
            return "truncated JPEG: segment at byte " + std::to_string(pos) + " claims " +
                   std::to_string(length) + " bytes, " + std::to_string(n - pos) + " remain";
        if (marker == 0xC4) {
            std::size_t table = pos + 2;
            const std::size_t end = pos + length;
            while (table < end) {
                if (end - table < 17)
                    return "invalid JPEG: Huffman table (DHT) at byte " + std::to_string(table) +
                           " is cut short";
                std::size_t codes = 0;
                for (int i = 1; i <= 16; ++i)
                    codes += p[table + i];
                if (codes > 256)
                    return "invalid JPEG: Huffman table (DHT) at byte " + std::to_string(table) +
                           " has " + std::to_string(codes) + " codes, at most 256 are allowed";
                if (codes > end - table - 17)
                    return "invalid JPEG: Huffman table (DHT) at byte " + std::to_string(table) +
                           " lists " + std::to_string(codes) + " values its segment does not hold";
                table += 17 + codes;
            }
        }
        in_scan = marker == 0xDA;
        pos += length;
    }
    return "";
}

// stb_image's rarer decoders (PSD, PIC, PNM, GIF, HDR) are the least exercised code of
// Debian's 2.27 and fuzzing found a heap overrun and an integer overflow in its PNM
// reader; textures come as PNG, JPEG, TGA or BMP, so the others are refused by their
// signature before stb would pick a decoder. Returns why, or "".
std::string unsupported_format(const unsigned char* p, std::size_t n) {
    auto starts = [&](const char* magic) {
        const std::size_t m = std::strlen(magic);
        return n >= m && std::memcmp(p, magic, m) == 0;
    };
    const char* format = nullptr;
    if (starts("8BPS"))
        format = "PSD";
    else if (starts("\x53\x80\xF6\x34"))
        format = "Softimage PIC";
    else if (n >= 2 && p[0] == 'P' && (p[1] == '5' || p[1] == '6'))
        format = "PNM";
    else if (starts("GIF8"))
        format = "GIF";
    else if (starts("#?RADIANCE") || starts("#?RGBE"))
        format = "Radiance HDR";
    if (!format)
        return "";
    return std::string("it is a ") + format +
           " file; textures must be PNG, JPEG, TGA or BMP (convert it, e.g. to PNG)";
}

// stb_image (2.27) grows its buffer to the length a PNG chunk claims before checking
// that the file holds that many bytes, so a 300-byte file claiming a 4 GB IDAT costs
// 4 GB. The chunks are walked here first and a length beyond the file is refused.
std::string png_stream_problem(const unsigned char* p, std::size_t n) {
    static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (n < 8 || std::memcmp(p, signature, 8) != 0)
        return ""; // not a PNG: stb's PNG decoder will not run
    std::size_t pos = 8;
    while (pos < n) {
        if (n - pos < 8)
            return "truncated PNG: chunk header cut short at byte " + std::to_string(pos);
        const std::size_t length = (std::size_t(p[pos]) << 24) | (std::size_t(p[pos + 1]) << 16) |
                                   (std::size_t(p[pos + 2]) << 8) | p[pos + 3];
        pos += 8;
        // stb stops at IEND without reading its length, so one that claims bytes is harmless.
        if (std::memcmp(p + pos - 4, "IEND", 4) == 0)
            return "";
        if (length > n - pos)
            return "truncated PNG: chunk at byte " + std::to_string(pos - 8) + " claims " +
                   std::to_string(length) + " bytes, " + std::to_string(n - pos) + " remain";
        pos += length;
        if (n - pos < 4)
            return "truncated PNG: chunk checksum cut short at byte " + std::to_string(pos);
        pos += 4; // the CRC, which stb does not check either
    }
    return "";
}

} // namespace

namespace {

// The file's bytes and the size its header claims, after every check made before
// decoding (readable, not empty, a format and a stream stb may see). "" when they
// pass, else the message: "cannot read image ..." or "cannot decode image ...".
std::string read_checked(const std::string& path, const Confinement& confinement,
                         std::string* content, int* width, int* height) {
    std::string reason;
    if (!read_regular_file(path, kMaxImageBytes, content, &reason, confinement))
        return "cannot read image " + quoted(path) + ": " + reason;
    const std::string cannot = "cannot decode image " + quoted(path) + ": ";
    if (content->empty())
        return cannot + "empty file";
    const auto* bytes = reinterpret_cast<const unsigned char*>(content->data());
    static_assert(kMaxImageBytes <= static_cast<std::size_t>(INT_MAX), "stb takes an int size");
    std::string problem = unsupported_format(bytes, content->size());
    if (problem.empty())
        problem = jpeg_stream_problem(bytes, content->size());
    if (problem.empty())
        problem = png_stream_problem(bytes, content->size());
    if (!problem.empty())
        return cannot + problem;
    // The header alone, so that a small file claiming a huge image (a decompression
    // bomb) is refused before its pixels are allocated.
    int channels = 0;
    if (!stbi_info_from_memory(bytes, static_cast<int>(content->size()), width, height,
                               &channels)) {
        const char* why = stbi_failure_reason();
        return cannot + (why && *why ? why : "unknown error");
    }
    return "";
}

} // namespace

bool read_image_size(const std::string& path, const Confinement& confinement, int* width,
                     int* height, std::string* error) {
    std::string content;
    *error = read_checked(path, confinement, &content, width, height);
    return error->empty();
}

Image load_image(const std::string& path, const std::string& file, const std::string& json_path,
                 Diagnostics& diag, const Confinement& confinement, long long max_pixels) {
    std::string content;
    int claimed_w = 0, claimed_h = 0;
    const std::string problem = read_checked(path, confinement, &content, &claimed_w, &claimed_h);
    if (!problem.empty()) {
        diag.error(file, json_path, problem);
        return {};
    }
    if (static_cast<long long>(claimed_w) * claimed_h > max_pixels) {
        diag.error(file, json_path,
                   "cannot decode image " + quoted(path) + ": it is " + std::to_string(claimed_w) +
                       "x" + std::to_string(claimed_h) + " pixels, more than the limit of " +
                       std::to_string(max_pixels) + " pixels" +
                       (max_pixels == kMaxImagePixels ? " (8192x8192; --max-image-pixels raises it)"
                                                      : ""));
        return {};
    }

    const auto* bytes = reinterpret_cast<const unsigned char*>(content.data());
    const int size = static_cast<int>(content.size());
    int w = 0, h = 0, channels = 0;
    stbi_uc* data = stbi_load_from_memory(bytes, size, &w, &h, &channels, 4);
    if (!data) {
        const char* why = stbi_failure_reason();
        diag.error(file, json_path,
                   "cannot decode image " + quoted(path) + ": " +
                       (why && *why ? why : "unknown error"));
        return {};
    }
    Image image;
    if (w > 0 && h > 0) {
        image.width = w;
        image.height = h;
        image.rgba.assign(data, data + static_cast<std::size_t>(w) * h * 4);
    }
    stbi_image_free(data);
    if (image.empty())
        diag.error(file, json_path, "cannot decode image " + quoted(path) + ": empty image");
    return image;
}

bool write_png_atomic(const std::string& path, int width, int height, int channels,
                      const std::uint8_t* pixels, std::string* error, OutputName name) {
    auto fail = [&](const std::string& message) {
        if (error)
            *error = message;
        return false;
    };
    if (width <= 0 || height <= 0 || channels < 1 || channels > 4 || !pixels)
        return fail("cannot write PNG " + quoted(path) + ": invalid image (" +
                    std::to_string(width) + "x" + std::to_string(height) + ", " +
                    std::to_string(channels) + " channels)");
    if (static_cast<long long>(width) * channels > INT_MAX)
        return fail("cannot write PNG " + quoted(path) + ": image too wide");

    // Encoded in memory, so that the one atomic writer does the file work.
    std::vector<std::uint8_t> png;
    auto append = [](void* context, void* data, int size) {
        auto* bytes = static_cast<std::vector<std::uint8_t>*>(context);
        bytes->insert(bytes->end(), static_cast<std::uint8_t*>(data),
                      static_cast<std::uint8_t*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &png, width, height, channels, pixels, width * channels))
        return fail("cannot write PNG " + quoted(path) + ": encoding failed");
    return write_file_atomic(path, png.data(), png.size(), error, name);
}

} // namespace lanterne

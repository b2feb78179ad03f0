// Large images in small files, for tests of what decoding costs: a valid 8-bit gray
// PNG, every pixel 0, whose zlib stream repeats one run (fixed Huffman codes, 13 bits
// per 258 bytes), so that 2048x2048 takes 26 KB and 8192x8192 420 KB. Header-only and
// dependency-free, so that the command-line tests, which link no engine, can use it.
#pragma once

#include <cstdint>
#include <string>

namespace lanterne::test {

namespace flat_png_detail {

inline std::uint32_t crc32(const std::string& bytes) {
    std::uint32_t crc = 0xFFFFFFFFu;
    for (unsigned char b : bytes) {
        crc ^= b;
        for (int k = 0; k < 8; ++k)
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

inline std::string big_endian(std::uint32_t v) {
    return {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
}

inline std::string chunk(const std::string& type, const std::string& data) {
    return big_endian(static_cast<std::uint32_t>(data.size())) + type + data +
           big_endian(crc32(type + data));
}

// Deflate's bit order: fields from the least significant bit, Huffman codes from
// their most significant.
class Bits {
  public:
    void field(std::uint32_t value, int count) {
        for (int i = 0; i < count; ++i)
            bit((value >> i) & 1u);
    }
    void code(std::uint32_t value, int count) {
        for (int i = count - 1; i >= 0; --i)
            bit((value >> i) & 1u);
    }
    std::string finish() {
        if (used_)
            out_ += char(current_);
        return out_;
    }

  private:
    void bit(std::uint32_t b) {
        current_ |= b << used_;
        if (++used_ == 8) {
            out_ += char(current_);
            current_ = 0;
            used_ = 0;
        }
    }
    std::string out_;
    std::uint32_t current_ = 0;
    int used_ = 0;
};

// A zlib stream of `count` zero bytes: a literal 0, runs of 258 at distance 1, literal
// zeros for the rest.
inline std::string zlib_zeros(std::uint64_t count) {
    Bits bits;
    bits.field(1, 1);                        // the last block
    bits.field(1, 2);                        // fixed Huffman codes
    const std::uint32_t literal_zero = 0x30; // 8 bits: literals 0-143 are 0x30 + value
    std::uint64_t left = count;
    if (left > 0) {
        bits.code(literal_zero, 8);
        --left;
    }
    for (; left >= 258; left -= 258) {
        bits.code(0xC5, 8); // length code 285: 258 bytes (0xC0 + 285 - 280)
        bits.code(0, 5);    // distance code 0: distance 1
    }
    for (; left > 0; --left)
        bits.code(literal_zero, 8);
    bits.code(0, 7); // end of block (256)
    // Adler-32 of zeros: a stays 1, b adds 1 per byte.
    const std::uint32_t adler = static_cast<std::uint32_t>((count % 65521u) << 16) | 1u;
    return std::string("\x78\x01", 2) + bits.finish() + big_endian(adler);
}

} // namespace flat_png_detail

inline std::string flat_png(std::uint32_t width, std::uint32_t height) {
    using namespace flat_png_detail;
    // 8-bit gray, no interlace; each row a filter byte and `width` samples.
    const std::string ihdr =
        big_endian(width) + big_endian(height) + std::string("\x08\0\0\0\0", 5);
    return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) +
           chunk("IDAT", zlib_zeros(std::uint64_t(height) * (std::uint64_t(width) + 1))) +
           chunk("IEND", "");
}

} // namespace lanterne::test

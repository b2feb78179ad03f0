// The engine's integer hashes: the pseudo-random variation of procedural content
// comes from these (never from <random>, whose distributions differ between
// standard libraries), so generated content is the same on every machine.
#pragma once

#include <cstdint>

namespace lanterne {

// lowbias32 (Chris Wellons' integer hash): the textures' and the blob's noise.
inline std::uint32_t hash32(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

// splitmix64's finalizer: the generated hall's variation.
inline std::uint64_t hash64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

} // namespace lanterne

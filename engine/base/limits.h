// Every limit Lanterne holds its inputs to, in one place: what a file may be, what it
// may ask for, and the numbers single precision can carry (README "Limits"). Each is
// refused at load with the file and JSON path that asked.
#pragma once

#include <cstddef>

namespace lanterne {

// Reading input files with bounded work. A scene names its files; a FIFO there would
// block the open forever, /dev/zero would fill memory, and a 2 GiB file would be
// read whole before anything rejected it. So: opened without blocking, regular files
// only, size checked against the limit before a byte is read.
constexpr std::size_t kMiB = std::size_t(1) << 20;
constexpr std::size_t kMaxJsonBytes = 64 * kMiB;    // scenes, capture scripts
constexpr std::size_t kMaxProgramBytes = 64 * kMiB; // custom ARB programs
constexpr std::size_t kMaxMeshBytes = 256 * kMiB;   // OBJ and MTL
constexpr std::size_t kMaxImageBytes = 256 * kMiB;  // encoded texture files

// Writing a FIFO or device the user named as an output (--report /dev/stdout): the
// longest wait, in milliseconds, for its reader to take any byte. Past it the write
// fails rather than hang the run (a reader that stopped, or never reads).
constexpr int kMaxOutputStallMs = 30000;

// Limits on what the files may ask for (README "Limits"), each refused at load with
// the file and JSON path that asked.
//
// Triangles: each costs up to 3 vertices of 48 bytes and 12 bytes of indices in the
// Mesh, as much again in the GPU's buffers, and more in the loader's temporaries.
// 2^24 per mesh (about 2.5 GiB at worst) is more than a 256 MiB OBJ of ordinary
// faces holds, so only a polygon fan ("f 1 2 3 4 ... ") reaches it; its 3 * 2^24
// indices stay far below the 2^31 - 1 of a GLsizei draw count and of the 32-bit
// index buffers. 2^25 per scene (about 5 GiB at worst, in memory and again on the
// GPU) is where a load would otherwise end in an allocation failure, not a message.
constexpr std::size_t kMaxMeshTriangles = std::size_t(1) << 24;
constexpr std::size_t kMaxSceneTriangles = std::size_t(1) << 25;
// Lights: kMaxLightPower (engine/scene) is chosen so that a float sum of a million
// light passes stays finite; more lights would void that argument.
constexpr std::size_t kMaxLights = 1000000;
// Objects: each is at least one draw a frame, and its struct a few hundred bytes; a
// million already takes minutes a frame under llvmpipe.
constexpr std::size_t kMaxObjects = 1000000;
// Decoded image pixels, checked from the header before any pixel is allocated:
// 8192x8192 RGBA is 256 MiB, the most one texture costs by default (LoadOptions
// raises it, `--max-image-pixels`).
constexpr long long kMaxImageSide = 8192;
constexpr long long kMaxImagePixels = kMaxImageSide * kMaxImageSide;
// Decoded image pixels of a whole scene: the images its drawn materials and spot
// lights name, each file once, summed from their headers before any is decoded, so
// that sixteen 8192x8192 images in 1.3 MB of PNGs are refused in milliseconds, not
// after 4.3 GiB of decoding. 2^28 pixels is 1 GiB as RGBA: four 8192x8192 images,
// sixteen of 4096x4096, 256 of 1024x1024 (LoadOptions raises it,
// `--max-total-image-pixels`).
constexpr long long kMaxSceneImagePixels = 1LL << 28;
// Frames of a capture (script and --time together): default names frame_0000 to
// frame_9999 sort in order, and the report, rewritten after each frame, grows with
// the square of the count.
constexpr std::size_t kMaxCaptureFrames = 10000;
// Nesting of a JSON file's arrays and objects: a scene nests 6 deep; each level costs
// the parser memory and lengthens every JSON pointer below it.
constexpr std::size_t kMaxJsonDepth = 256;

// Limits on what a scene may ask of the GPU. The light passes compute in single
// precision (largest float 3.4e38, smallest normal float 1.18e-38), and the fragment
// programs square lengths (attenuation (d/r)^2, normalization) and multiply a light's
// power by factors of at most 2 before a float accumulation of up to a million passes.
// A value past these limits would give inf, NaN or a silent 0 on the GPU while the
// double-precision reference still gives an answer, so it is refused at load instead.
//
// Lengths and coordinates: (1e18)^2 = 1e36 stays below FLT_MAX, with room for the sums
// and the derived values (an orbit's default radius) a few times larger.
inline constexpr double kMaxCoordinate = 1e18;
// Positive lengths (a light's radius, the near plane): (1e-18)^2 = 1e-36 stays above
// FLT_MIN, so squares and reciprocals stay normal floats.
inline constexpr double kMinLength = 1e-18;
// Color x intensity x the pulse's peak: 1e30 times factors of at most 2, summed over a
// million lights, stays below FLT_MAX.
inline constexpr double kMaxLightPower = 1e30;
// The perspective scale 1/tan(fov_y/2), so the projected coordinates stay finite.
inline constexpr double kMaxProjectionScale = 1e18;
// A camera closer to its target than this, at rest or at any time of its motion,
// relative to the magnitudes involved (max(|target|, the largest distance from the
// origin the camera reaches)), has no view direction: lookAt normalizes
// target - position, which is then rounding noise or 0.
inline constexpr double kMinViewDistance = 1e-9;

} // namespace lanterne

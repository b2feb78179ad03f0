// The fuzzed entry points of Lanterne: what a hostile file reaches. Each takes one
#include "io/image_file.h"
#include "io/io.h"
// input as bytes, runs it through the engine as the player would, and returns 0 (a
// crash, a sanitizer report or a hang is the finding; diagnostics are the expected
// answer). libFuzzer's targets (fuzz_target.cpp) and the replay test
// (replay_test.cpp) call these same functions, so a crasher committed under
// fuzz/crashers/ stays fixed in every build.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lanterne::fuzz {

// A scene file, both phases: parse_scene, then the assets it names. It is loaded
// from a private folder that also holds small real assets (kSceneAssets), so a
// mutated scene that names them reaches phase 2 cheaply.
int fuzz_scene(const std::uint8_t* data, std::size_t size);
// A capture script, against the default camera.
int fuzz_capture_script(const std::uint8_t* data, std::size_t size);
// An OBJ and its MTL in one input: the OBJ up to the first kObjMtlSeparator, the MTL
// after it, written as fuzzed.obj and fuzzed.mtl (the OBJ's `mtllib fuzzed.mtl` reaches
// it; the scene's model.obj and model.mtl beside them stay as they are).
int fuzz_obj_mtl(const std::uint8_t* data, std::size_t size);
// Any image file, through load_image (format by content: PNG, JPEG with its
// validation, TGA, BMP, GIF, PSD, HDR, PIC, PNM), then the per-pixel passes phase 2
// runs on a texture (green flip, inversion, normal map from height, downscaling).
int fuzz_image(const std::uint8_t* data, std::size_t size);
// The CPU side of a rejected ARB program: mapping the driver's answer to a line and
// column of the program's text and echoing that line. Input: 4 bytes of
// GL_PROGRAM_ERROR_POSITION_ARB (little-endian int32), the driver's message up to the
// first NUL byte, then the program text.
int fuzz_program_error(const std::uint8_t* data, std::size_t size);

// A capture report as merge-reports reads it (report::read_report: the scene's size and
// nesting limits), then merged alone and dumped as the merged report would be written.
int fuzz_report(const std::uint8_t* data, std::size_t size);

inline constexpr const char* kObjMtlSeparator = "\n#mtl\n";
// The files beside the fuzzed scene, by name (seeds and dictionary use them).
inline constexpr const char* kSceneAssets[] = {"model.obj",  "model.mtl", "diffuse.png",
                                               "height.png", "light.vp",  "light.fp"};

struct Target {
    const char* name; // the folder under fuzz/corpus and fuzz/crashers
    int (*run)(const std::uint8_t* data, std::size_t size);
};
const std::vector<Target>& targets();

} // namespace lanterne::fuzz

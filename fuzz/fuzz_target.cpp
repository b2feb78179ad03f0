// One libFuzzer target; fuzz/CMakeLists.txt builds it once per entry point, naming
// the entry in LANTERNE_FUZZ_ENTRY.
#include "entry_points.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return lanterne::fuzz::LANTERNE_FUZZ_ENTRY(data, size);
}

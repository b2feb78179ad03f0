# The fuzzed entry points (entry_points.h), over the engine with stb and tinyobjloader
# compiled in (lanterne_io_bundled), so that sanitizers see into them.
add_library(lanterne_fuzz_entries STATIC entry_points.cpp)
target_link_libraries(lanterne_fuzz_entries PUBLIC lanterne_io_bundled lanterne_gl lanterne_report)
target_include_directories(lanterne_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# libFuzzer targets, fuzz_<name>: built with clang when LANTERNE_FUZZ is on (scripts/fuzz).
if(LANTERNE_FUZZ)
  foreach(target scene capture_script obj_mtl image program_error report)
    add_executable(fuzz_${target} fuzz_target.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE LANTERNE_FUZZ_ENTRY=fuzz_${target})
    target_link_libraries(fuzz_${target} PRIVATE lanterne_fuzz_entries)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# Every corpus file and every crasher, through the same entry points, in any build
# (no clang, no GL): what fuzzing found stays fixed.
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(fuzz_replay_tests replay_test.cpp)
  target_link_libraries(fuzz_replay_tests PRIVATE lanterne_fuzz_entries GTest::gtest_main)
  target_compile_definitions(fuzz_replay_tests PRIVATE
    LANTERNE_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    LANTERNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  lanterne_discover_tests(fuzz_replay_tests unit)
endif()

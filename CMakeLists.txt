cmake_minimum_required(VERSION 3.16)
project(lanterne CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(LANTERNE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LANTERNE_WERROR "Treat warnings as errors" OFF)
option(LANTERNE_FUZZ "Build the libFuzzer targets of fuzz/ (clang; scripts/fuzz)" OFF)

add_compile_options(-Wall -Wextra)
if(LANTERNE_WERROR)
  add_compile_options(-Werror)
endif()
if(LANTERNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LANTERNE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LANTERNE_FUZZ needs clang (libFuzzer): CXX=clang++ (scripts/fuzz)")
  endif()
  # Everything instrumented for coverage and the sanitizers; only the fuzz targets
  # link libFuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# EGL (libegl-dev) gives off-screen commands a context with no X server.
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(GLEW REQUIRED)
find_package(glfw3 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(glm REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(Threads REQUIRED)

# Context-free part of the engine: diagnostics and files, animation and the camera,
# assets, the scene and its loader, the CPU reference and the error figures.
# Compiled once, archived twice: lanterne_core links Debian's libstb and
# libtinyobjloader; lanterne_core_bundled carries their header-only implementations
# compiled with the engine's flags, so that a sanitizer build sees into them (the fuzz
# targets and the replay test of fuzz/ use it).
add_library(lanterne_core_objects OBJECT
  engine/core/diagnostics.cpp
  engine/core/files.cpp
  engine/core/watch.cpp
  engine/animation/animation.cpp
  engine/animation/state.cpp
  engine/camera/camera.cpp
  engine/assets/image.cpp
  engine/assets/obj.cpp
  engine/assets/tangents.cpp
  engine/shadow/silhouette.cpp
  engine/shadow/volume.cpp
  engine/scene/scene_parse.cpp
  engine/scene/scene_assets.cpp
  engine/scene/scene_builder.cpp
  engine/scene/capture_script.cpp
  engine/scene/key_table.cpp
  engine/scene/schema.cpp
  engine/scene/framing.cpp
  engine/reference/bvh.cpp
  engine/reference/reference.cpp
  engine/reference/compare.cpp
  engine/reference/shadow.cpp
  engine/gl/program_error.cpp
)
target_include_directories(lanterne_core_objects PUBLIC engine)
target_link_libraries(lanterne_core_objects PUBLIC glm::glm nlohmann_json::nlohmann_json
  Threads::Threads PRIVATE tinyobjloader::tinyobjloader PkgConfig::STB)

add_library(lanterne_core STATIC $<TARGET_OBJECTS:lanterne_core_objects>)
target_include_directories(lanterne_core PUBLIC engine)
target_link_libraries(lanterne_core PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE tinyobjloader::tinyobjloader PkgConfig::STB)

add_library(lanterne_core_bundled STATIC $<TARGET_OBJECTS:lanterne_core_objects>
  fuzz/third_party.cpp)
target_include_directories(lanterne_core_bundled PUBLIC engine)
target_link_libraries(lanterne_core_bundled PUBLIC glm::glm nlohmann_json::nlohmann_json
  Threads::Threads)
target_include_directories(lanterne_core_bundled PRIVATE ${STB_INCLUDE_DIRS})
target_compile_definitions(lanterne_core_bundled PRIVATE
  $<TARGET_PROPERTY:tinyobjloader::tinyobjloader,INTERFACE_COMPILE_DEFINITIONS>)
# Their code, their warnings: -Wextra (and LANTERNE_WERROR) stay on for ours. Without
# the sanitizers, an index past one of their arrays still traps (no runtime needed), so
# the replay test catches an overrun like the JPEG crashers' in a plain build too.
if(LANTERNE_SANITIZE OR LANTERNE_FUZZ)
  set_source_files_properties(fuzz/third_party.cpp PROPERTIES COMPILE_OPTIONS -w)
else()
  set_source_files_properties(fuzz/third_party.cpp PROPERTIES COMPILE_OPTIONS
    "-w;-fsanitize=bounds;-fsanitize-undefined-trap-on-error")
endif()

# Procedural content, context-free: the mesh generators make_content writes into
# content/ and the generated hall of the scale benchmark.
add_library(lanterne_content STATIC
  engine/content/shapes.cpp
  engine/content/hall.cpp
)
target_include_directories(lanterne_content PUBLIC engine)
target_link_libraries(lanterne_content PUBLIC lanterne_core)

# The lighting front end, context-free: frame planning, culling, scissors, and
# the text of the ARB program variants. Unit-tested without a GL context.
add_library(lanterne_frontend STATIC
  engine/lighting/programs.cpp
  engine/lighting/frontend.cpp
  engine/lighting/status.cpp
  engine/lighting/texture_filtering.cpp
)
target_include_directories(lanterne_frontend PUBLIC engine)
target_link_libraries(lanterne_frontend PUBLIC lanterne_core)

# The GL side: RAII wrappers, ARB program loader, the headless (EGL) context, the
# back end of the lighting passes.
add_library(lanterne_gl STATIC
  engine/gl/gl.cpp
  engine/gl/headless.cpp
  engine/lighting/renderer.cpp
  engine/lighting/overlay.cpp
)
target_include_directories(lanterne_gl PUBLIC engine)
target_link_libraries(lanterne_gl PUBLIC lanterne_frontend GLEW::GLEW OpenGL::GL
  PRIVATE OpenGL::EGL PkgConfig::STB)

# Reports: frame statistics, error figures, bench statistics and charts, from
# the plain structs of lighting.h and reference.h (no GL call).
add_library(lanterne_report STATIC engine/report/report.cpp engine/report/image_diff.cpp
  engine/report/merge.cpp)
target_link_libraries(lanterne_report PUBLIC lanterne_core)

add_executable(lanterne
  programs/lanterne/main.cpp
  programs/lanterne/cli.cpp
  programs/lanterne/play.cpp
  programs/lanterne/capture.cpp
  programs/lanterne/window.cpp
  programs/lanterne/reference.cpp
  programs/lanterne/offscreen.cpp
  programs/lanterne/bench.cpp
  programs/lanterne/bench_scale.cpp
  programs/lanterne/compare.cpp
  programs/lanterne/progress.cpp
)
target_link_libraries(lanterne PRIVATE lanterne_gl lanterne_report lanterne_content glfw PkgConfig::STB)
# The binary finds its default scene and content next to itself (build/../configs)
# or in this layout (<prefix>/share/lanterne/configs), never through the source tree.
install(TARGETS lanterne RUNTIME DESTINATION bin)
install(DIRECTORY configs content DESTINATION share/lanterne)

add_executable(make_content programs/make_content/main.cpp)
target_link_libraries(make_content PRIVATE lanterne_content PkgConfig::STB)

include(CTest)
# Test binaries register through lanterne_discover_tests, so that the target
# context_free_tests (what scripts/test rebuilds under the sanitizers) holds every
# binary of the labels unit and cli, and a new one cannot be left out.
add_custom_target(context_free_tests)
function(lanterne_discover_tests target label)
  gtest_discover_tests(${target} PROPERTIES LABELS ${label} ${ARGN})
  if(NOT label STREQUAL "gl")
    add_dependencies(context_free_tests ${target})
  endif()
endfunction()
add_subdirectory(fuzz)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

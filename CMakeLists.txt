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

# The engine: one folder under engine/ a module, one static library a module. A
# module's USES are its link line and its rule: it may include the headers of those
# modules (and of theirs) and no other. tests/layout checks the rule table of
# docs/architecture.md against these lines and every #include against them.
set(LANTERNE_MODULES "")
function(lanterne_module name)
  cmake_parse_arguments(M "" "" "USES;LINKS;PRIVATE_LINKS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/${name}/*.cpp)
  add_library(lanterne_${name} STATIC ${sources})
  target_include_directories(lanterne_${name} PUBLIC ${PROJECT_SOURCE_DIR}/engine)
  set(uses "")
  foreach(u IN LISTS M_USES)
    list(APPEND uses lanterne_${u})
  endforeach()
  target_link_libraries(lanterne_${name} PUBLIC ${uses} ${M_LINKS} PRIVATE ${M_PRIVATE_LINKS})
  string(JOIN " " uses_text ${M_USES})
  set(LANTERNE_MODULES ${LANTERNE_MODULES} "${name}: ${uses_text}" PARENT_SCOPE)
endfunction()

lanterne_module(base LINKS nlohmann_json::nlohmann_json Threads::Threads)
lanterne_module(geometry USES base LINKS glm::glm)
lanterne_module(scene USES geometry base LINKS glm::glm nlohmann_json::nlohmann_json)
lanterne_module(shaders USES scene base)
lanterne_module(reference USES scene geometry base)
lanterne_module(frontend USES shaders scene geometry base)
lanterne_module(gl USES base LINKS GLEW::GLEW OpenGL::GL glfw PRIVATE_LINKS OpenGL::EGL)
lanterne_module(backend USES frontend shaders gl scene geometry base PRIVATE_LINKS PkgConfig::STB)
lanterne_module(renderer USES backend frontend shaders gl scene geometry base)
lanterne_module(report USES reference frontend scene base)

# io, compiled once and archived twice: lanterne_io links Debian's libstb and
# libtinyobjloader; lanterne_io_bundled carries their header-only implementations
# compiled with the engine's flags, so that a sanitizer build sees into them (the fuzz
# targets and the replay test of fuzz/ use it).
set(LANTERNE_IO_USES scene geometry base)
string(JOIN " " uses_text ${LANTERNE_IO_USES})
list(APPEND LANTERNE_MODULES "io: ${uses_text}")
file(GLOB LANTERNE_IO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/io/*.cpp)
add_library(lanterne_io_objects OBJECT ${LANTERNE_IO_SOURCES})
target_include_directories(lanterne_io_objects PUBLIC engine)
target_link_libraries(lanterne_io_objects PUBLIC lanterne_scene lanterne_geometry lanterne_base
  nlohmann_json::nlohmann_json PRIVATE tinyobjloader::tinyobjloader PkgConfig::STB)

add_library(lanterne_io STATIC $<TARGET_OBJECTS:lanterne_io_objects>)
target_include_directories(lanterne_io PUBLIC engine)
target_link_libraries(lanterne_io PUBLIC lanterne_scene lanterne_geometry lanterne_base
  nlohmann_json::nlohmann_json PRIVATE tinyobjloader::tinyobjloader PkgConfig::STB)

add_library(lanterne_io_bundled STATIC $<TARGET_OBJECTS:lanterne_io_objects> fuzz/third_party.cpp)
target_include_directories(lanterne_io_bundled PUBLIC engine)
target_link_libraries(lanterne_io_bundled PUBLIC lanterne_scene lanterne_geometry lanterne_base
  nlohmann_json::nlohmann_json)
target_include_directories(lanterne_io_bundled PRIVATE ${STB_INCLUDE_DIRS})
target_compile_definitions(lanterne_io_bundled PRIVATE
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

lanterne_module(content USES io scene geometry base)

# The link lines as written above, for tests/layout.
list(JOIN LANTERNE_MODULES "\n" LANTERNE_MODULE_LINES)
file(WRITE ${CMAKE_BINARY_DIR}/layout/modules.txt "${LANTERNE_MODULE_LINES}\n")

# The version, from the commit the binary is built from: the script runs at every
# build and rewrites version.cpp only when `git describe` changes.
set(LANTERNE_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(lanterne_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${LANTERNE_VERSION_CPP}
    -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${LANTERNE_VERSION_CPP}
  COMMENT "Lanterne version from git describe"
  VERBATIM)

add_executable(lanterne
  ${LANTERNE_VERSION_CPP}
  programs/lanterne/args.cpp
  programs/lanterne/background_option.cpp
  programs/lanterne/bench.cpp
  programs/lanterne/bench_scale.cpp
  programs/lanterne/bench_settings.cpp
  programs/lanterne/bench_table.cpp
  programs/lanterne/capture.cpp
  programs/lanterne/capture_setup.cpp
  programs/lanterne/check.cpp
  programs/lanterne/compare_command.cpp
  programs/lanterne/fly_camera.cpp
  programs/lanterne/frame_timing.cpp
  programs/lanterne/image_comparison.cpp
  programs/lanterne/main.cpp
  programs/lanterne/merge_reports.cpp
  programs/lanterne/options.cpp
  programs/lanterne/play.cpp
  programs/lanterne/play_input.cpp
  programs/lanterne/play_status.cpp
  programs/lanterne/player.cpp
  programs/lanterne/progress.cpp
  programs/lanterne/prologue.cpp
  programs/lanterne/reference_command.cpp
  programs/lanterne/resources.cpp
  programs/lanterne/say.cpp
  programs/lanterne/schema.cpp
  programs/lanterne/screenshot.cpp
)
add_dependencies(lanterne lanterne_version)
target_include_directories(lanterne PRIVATE ${PROJECT_SOURCE_DIR}/programs/lanterne)
target_link_libraries(lanterne PRIVATE lanterne_renderer lanterne_io lanterne_report lanterne_content
  glfw PkgConfig::STB)
# The binary finds its default scene and content in the working directory (the
# default scene only), next to itself (build/../configs), in this layout
# (<prefix>/share/lanterne/configs), and last in the source tree it was built from:
# a build folder anywhere (cmake -B /elsewhere) runs as build/ does.
target_compile_definitions(lanterne PRIVATE LANTERNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS lanterne RUNTIME DESTINATION bin)
install(DIRECTORY configs content DESTINATION share/lanterne)

add_executable(make_content programs/make_content/main.cpp)
target_link_libraries(make_content PRIVATE lanterne_content lanterne_io PkgConfig::STB)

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

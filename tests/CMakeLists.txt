find_package(GTest REQUIRED)
include(GoogleTest)

# Context-free tests: parsing, math, animation, tangents. Run anywhere, no GL.
file(GLOB UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
# The generated scale-benchmark hall (engine/content) is context-free too.
add_executable(unit_tests ${UNIT_SOURCES})
target_link_libraries(unit_tests PRIVATE lanterne_frontend lanterne_content lanterne_report
  GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE
  LANTERNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LANTERNE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
lanterne_discover_tests(unit_tests unit)

# Command-line tests: run the `lanterne` binary and check exit status and message.
# `check`, `reference` and argument errors need no GL (label cli); the commands
# that render need a context and are labelled gl with the other GL tests
# (headless: with DISPLAY unset, through EGL, and the GLX fallback under X).
foreach(kind check confine render headless)
  add_executable(cli_${kind}_tests ${CMAKE_CURRENT_SOURCE_DIR}/cli/${kind}_test.cpp)
  target_link_libraries(cli_${kind}_tests PRIVATE GTest::gtest_main Threads::Threads)
  add_dependencies(cli_${kind}_tests lanterne)
  target_compile_definitions(cli_${kind}_tests PRIVATE
    LANTERNE_BINARY="$<TARGET_FILE:lanterne>"
    LANTERNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LANTERNE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()
lanterne_discover_tests(cli_check_tests cli)
lanterne_discover_tests(cli_confine_tests cli)
lanterne_discover_tests(cli_render_tests gl)
lanterne_discover_tests(cli_headless_tests gl)

# GL tests: need an OpenGL context (a display or Xvfb). Golden images live in
# tests/golden; failures write actual and diff images to the build tree.
file(GLOB GL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gl/*.cpp)
add_executable(gl_tests ${GL_SOURCES})
target_link_libraries(gl_tests PRIVATE lanterne_gl lanterne_content glfw PkgConfig::STB
  GTest::gtest_main)
target_compile_definitions(gl_tests PRIVATE
  LANTERNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LANTERNE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  LANTERNE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  LANTERNE_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
lanterne_discover_tests(gl_tests gl DISCOVERY_MODE PRE_TEST)

# The committed JSON Schemas against a real validator (Debian's python3-jsonschema,
# installed by scripts/setup): the examples pass, the shape fixtures fail.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME schema_validation
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/schema/validate_examples.py
      ${PROJECT_SOURCE_DIR})
  set_tests_properties(schema_validation PROPERTIES LABELS unit)
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# A test mirrors its module: tests/<module>/ for engine/<module>/, tests/programs/ for
# the lanterne command, tests/support/ for the fixtures they share. A test that needs a
# GL context is named *_gl_test.cpp and runs under the label gl; every other one is
# context-free (labels unit and cli) and runs anywhere.
set(LANTERNE_TEST_MODULES layout base geometry scene io content shaders frontend gl backend renderer
  reference report)
set(UNIT_SOURCES "")
set(GL_SOURCES "")
foreach(module IN LISTS LANTERNE_TEST_MODULES)
  file(GLOB all CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  file(GLOB gl CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_gl_test.cpp)
  if(all)
    list(REMOVE_ITEM all ${gl})
  endif()
  list(APPEND UNIT_SOURCES ${all})
  list(APPEND GL_SOURCES ${gl})
endforeach()

add_executable(unit_tests ${UNIT_SOURCES})
target_include_directories(unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(unit_tests PRIVATE lanterne_frontend lanterne_backend lanterne_io lanterne_gl
  lanterne_content lanterne_report GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE
  LANTERNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LANTERNE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  LANTERNE_MODULE_LINES="${CMAKE_BINARY_DIR}/layout/modules.txt")
lanterne_discover_tests(unit_tests unit)

# Command-line tests: run the `lanterne` binary and check exit status and message.
# `check`, `reference` and argument errors need no GL (label cli); the commands
# that render need a context and are labelled gl with the other GL tests
# (headless: with DISPLAY unset, through EGL, and the GLX fallback under X).
foreach(kind check confine messages outputs errors view render_gl headless_gl outputs_gl play_gl
  bench_gl)
  add_executable(cli_${kind}_tests ${CMAKE_CURRENT_SOURCE_DIR}/programs/${kind}_test.cpp)
  target_include_directories(cli_${kind}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(cli_${kind}_tests PRIVATE GTest::gtest_main Threads::Threads
    PkgConfig::STB)
  add_dependencies(cli_${kind}_tests lanterne)
  target_compile_definitions(cli_${kind}_tests PRIVATE
    LANTERNE_BINARY="$<TARGET_FILE:lanterne>"
    LANTERNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LANTERNE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()
lanterne_discover_tests(cli_check_tests cli)
lanterne_discover_tests(cli_confine_tests cli)
lanterne_discover_tests(cli_messages_tests cli)
lanterne_discover_tests(cli_outputs_tests cli)
lanterne_discover_tests(cli_errors_tests cli)
lanterne_discover_tests(cli_view_tests cli)
lanterne_discover_tests(cli_render_gl_tests gl)
lanterne_discover_tests(cli_headless_gl_tests gl)
lanterne_discover_tests(cli_outputs_gl_tests gl)
lanterne_discover_tests(cli_play_gl_tests gl)
lanterne_discover_tests(cli_bench_gl_tests gl)

# GL tests: need an OpenGL context (a display or Xvfb). Golden images live in
# tests/golden; failures write actual and diff images to the build tree.
add_executable(gl_tests ${GL_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/support/gl_support.cpp)
target_include_directories(gl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gl_tests PRIVATE lanterne_renderer lanterne_io lanterne_content
  lanterne_report glfw PkgConfig::STB GTest::gtest_main)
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
  # The README's shape (the two commands first, at most 500 lines, a table of contents)
  # and every link of README.md and docs/*.md, to a file or a heading.
  add_test(NAME readme_links
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_test.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(readme_links PROPERTIES LABELS unit)
  # Every command of the README's walkthrough, in order, in a scratch folder: it renders.
  add_test(NAME readme_walkthrough
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/walkthrough_test.py
      ${PROJECT_SOURCE_DIR} $<TARGET_FILE:lanterne>)
  set_tests_properties(readme_walkthrough PROPERTIES LABELS gl TIMEOUT 900)
endif()

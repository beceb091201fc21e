# One GoogleTest executable per tests/ folder (mirroring the source tree), linking only the
# library it tests; *_slow_test.cpp files of a folder form a second executable labelled slow
# (whole plans, bulk mesh walks, and the few cases a sanitizer masks: scripts/test runs them in
# Release only, and the fast ones only in the sanitizer tree). Only tests/cli depends on the
# graspsim program. GoogleTest and Eigen are precompiled once and reused by every executable.
include(GoogleTest)
set(GRASPSIM_TEST_DATA_DIR ${PROJECT_SOURCE_DIR}/tests/data)

add_library(graspsim_test_pch STATIC ${CMAKE_CURRENT_SOURCE_DIR}/pch.cpp)
target_link_libraries(graspsim_test_pch PUBLIC GTest::gtest GTest::gmock Eigen3::Eigen)
# every test program inherits the glue level (the precompiled header must share its flags)
target_compile_options(graspsim_test_pch PUBLIC ${GRASPSIM_GLUE_OPTIONS} ${GRASPSIM_UNITY_OPTIONS})
target_precompile_headers(graspsim_test_pch PUBLIC
  <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core> <Eigen/Geometry> <string> <vector>)
target_compile_options(graspsim_test_pch PUBLIC ${GRASPSIM_PCH_OPTIONS})
if(GRASPSIM_TESTS_WERROR)
  target_compile_options(graspsim_test_pch PUBLIC -Werror)
endif()

# Test files compiled on their own, not in a unity batch: their file-local helpers (kScenes,
# Slurp, CliRun, Box, Pose, kPi, ...) share names with another file's of the same folder
set(GRASPSIM_UNITY_SKIP
  cli/plan_command_slow_test.cpp cli/plan_interrupt_slow_test.cpp cli/render_command_test.cpp
  cli/serve_command_slow_test.cpp planner/app/plan_scenes_slow_test.cpp
  planner/app/shake_threads_slow_test.cpp planner/app/two_hands_scenes_slow_test.cpp
  planner/plan_test.cpp planner/scene/scene_test.cpp planner/scene/scene_writer_test.cpp
  planner/scene/study_test.cpp sim/feasibility_test.cpp sim/mesh_io_test.cpp
  sim/mesh_orientation_test.cpp sim/mesh_precheck_test.cpp sim/shape_tessellation_test.cpp)
list(TRANSFORM GRASPSIM_UNITY_SKIP PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set_source_files_properties(${GRASPSIM_UNITY_SKIP} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# graspsim_tests(FOLDER NAME LIBS...): FOLDER/*_test.cpp -> NAME (fast), *_slow_test.cpp -> NAME_slow
function(graspsim_tests folder name)
  file(GLOB all CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  set(fast "")
  set(slow "")
  foreach(src ${all})
    if(src MATCHES "_slow_test\\.cpp$")
      list(APPEND slow ${src})
    else()
      list(APPEND fast ${src})
    endif()
  endforeach()
  foreach(kind fast slow)
    if(NOT ${kind} OR (kind STREQUAL "slow" AND NOT GRASPSIM_SLOW_TESTS)
       OR (kind STREQUAL "fast" AND NOT GRASPSIM_FAST_TESTS))
      continue()
    endif()
    set(target ${name})
    if(kind STREQUAL "slow")
      set(target ${name}_slow)
    endif()
    add_executable(${target} ${${kind}})
    target_link_libraries(${target} PRIVATE ${ARGN} graspsim_test_pch GTest::gtest_main)
    target_precompile_headers(${target} REUSE_FROM graspsim_test_pch)
    # a folder's test files compile a few at a time as one unit (CMake's unity build): most of
    # a test file's compile time is parsing the same library headers
    set_target_properties(${target} PROPERTIES UNITY_BUILD ${GRASPSIM_UNITY_BUILD}
      UNITY_BUILD_BATCH_SIZE 6)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_definitions(${target} PRIVATE
      GRASPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      GRASPSIM_TEST_DATA_DIR="${GRASPSIM_TEST_DATA_DIR}")
    # slow tests first on a fresh tree (ctest has no timings of its own yet): a long test
    # started last keeps one core busy after the other has run out of work
    set(cost 0)
    if(kind STREQUAL "slow")
      set(cost 10)
    endif()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
      PROPERTIES TIMEOUT 600 LABELS ${kind} COST ${cost})
  endforeach()
endfunction()

graspsim_tests(sim sim_tests graspsim::sim PkgConfig::BULLET)  # Bullet: one test checks its globals
graspsim_tests(hand hand_tests graspsim::hand)
graspsim_tests(planner/quality quality_tests graspsim::quality)
graspsim_tests(planner planner_tests graspsim::planner nlohmann_json::nlohmann_json)
graspsim_tests(planner/shake shake_tests graspsim::shake)
graspsim_tests(planner/render render_tests graspsim::render)
graspsim_tests(planner/scene scene_tests graspsim::scene)
graspsim_tests(planner/app app_tests graspsim::app TBB::tbb nlohmann_json::nlohmann_json)
graspsim_tests(planner/serve serve_tests graspsim::serve PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
graspsim_tests(cli cli_tests graspsim::app nlohmann_json::nlohmann_json PkgConfig::HTTPLIB)
foreach(target cli_tests cli_tests_slow)
  if(NOT TARGET ${target})
    continue()
  endif()
  target_compile_definitions(${target} PRIVATE GRASPSIM_BINARY="$<TARGET_FILE:graspsim>")
  add_dependencies(${target} graspsim)
endforeach()

# The serve page in Debian's chromium, headless: node's test runner with playwright-core (both
# from scripts/setup: node from Debian, playwright-core from planner/serve/web/package-lock.json).
# Labelled browser (and slow: the sanitizer run skips it, it drives the Release program).
if(NOT GRASPSIM_SLOW_TESTS)
  return()
endif()
find_program(GRASPSIM_NODE node REQUIRED)
add_test(NAME serve_page_browser
  COMMAND ${GRASPSIM_NODE} --test ${PROJECT_SOURCE_DIR}/tests/planner/serve/page_test.mjs)
# COST: its seconds, so that a fresh tree (no ctest timings yet) starts it first, not last
set_tests_properties(serve_page_browser PROPERTIES LABELS "browser;slow" TIMEOUT 600 COST 90
  ENVIRONMENT "GRASPSIM_BINARY=$<TARGET_FILE:graspsim>")

# One GoogleTest executable per tests/ folder (mirroring the source tree), linking only the
# library it tests; *_slow_test.cpp files of a folder form a second executable labelled slow
# (whole plans, bulk mesh walks, and the few cases a sanitizer masks: scripts/test runs them in
# Release only, and the fast ones only in the sanitizer tree). Only tests/cli depends on the
# graspsim program. GoogleTest and Eigen are precompiled once and reused by every executable.
include(GoogleTest)
set(GRASPSIM_TEST_DATA_DIR ${PROJECT_SOURCE_DIR}/tests/data)

# graspsim_test_pch(NAME OPTIONS...): a precompiled GoogleTest, Eigen and standard library for
# test programs compiled with OPTIONS (a program and its precompiled header share their flags)
function(graspsim_test_pch name)
  add_library(${name} STATIC ${CMAKE_CURRENT_SOURCE_DIR}/pch.cpp)
  target_link_libraries(${name} PUBLIC GTest::gtest GTest::gmock Eigen3::Eigen)
  target_compile_options(${name} PUBLIC ${ARGN} ${GRASPSIM_UNITY_OPTIONS})
  target_precompile_headers(${name} PUBLIC
    <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core> <Eigen/Geometry> <string> <vector>)
  target_compile_options(${name} PUBLIC ${GRASPSIM_PCH_OPTIONS})
  # the fuzzers' coverage instrumentation (GRASPSIM_FUZZ: the sanitizer tree) is for the
  # libraries they call; the test programs need none (6% of a test unit's compile:
  # planner_tests' first unit 24.4 -> 23.0 s with clang 14)
  if(GRASPSIM_FUZZ)
    target_compile_options(${name} PUBLIC
      -fno-sanitize-coverage=inline-8bit-counters,indirect-calls,trace-cmp,pc-table)
  endif()
  if(GRASPSIM_TESTS_WERROR)
    target_compile_options(${name} PUBLIC -Werror)
  endif()
endfunction()
# every test program compiles at the glue level (-O1 in Release, -O0 in the sanitizer trees) ...
graspsim_test_pch(graspsim_test_pch ${GRASPSIM_GLUE_OPTIONS})
# ... except, in the sanitizer trees, those marked OPTIMIZED, at the libraries' level: their test
# code does heavy work of its own (planner_tests' brute-force gap between two hands took
# 51 s instead of 0.65 s at -O0 under ASan)
if(GRASPSIM_SANITIZE OR GRASPSIM_TSAN)
  graspsim_test_pch(graspsim_test_pch_optimized)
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

# GRASPSIM_CTEST_SHARDS=ON (scripts/test's sanitizer tree): ctest runs each fast test program as
# a few shards (GoogleTest's GTEST_TOTAL_SHARDS / GTEST_SHARD_INDEX), one process each, instead
# of one process per test case. Under ASan+UBSan a process costs about 0.13 CPU s before its
# first test (the loader's 640k relocations of a 33 MB program, the sanitizers' start, LSan's
# scan at exit): the 571 fast cases took 267 CPU s one process each, 159 CPU s as the ten whole
# programs (measured at c487cad). Off by default: `ctest -R NAME` then picks single cases.
option(GRASPSIM_CTEST_SHARDS "ctest runs each fast test program as a few shards, not a process per case" OFF)

# graspsim_tests(FOLDER NAME LIBS... [SHARDS N] [OPTIMIZED]): FOLDER/*_test.cpp -> NAME (fast),
# *_slow_test.cpp -> NAME_slow; N (default 1): the fast program's shards under
# GRASPSIM_CTEST_SHARDS, about one per 10 CPU s of its run under ASan+UBSan, so that ctest -j 2
# keeps both cores busy to the end; OPTIMIZED: compiled at the libraries' level in the sanitizer
# trees too
function(graspsim_tests folder name)
  cmake_parse_arguments(PARSE_ARGV 2 arg "OPTIMIZED" "SHARDS" "TSAN_FILES")
  set(pch graspsim_test_pch)
  if(arg_OPTIMIZED AND TARGET graspsim_test_pch_optimized)
    set(pch graspsim_test_pch_optimized)
  endif()
  set(libs ${arg_UNPARSED_ARGUMENTS})
  if(NOT arg_SHARDS)
    set(arg_SHARDS 1)
  endif()
  file(GLOB all CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  set(fast "")
  set(slow "")
  # the ThreadSanitizer tree (scripts/test runs there only the tests that use threads) compiles
  # only the files that hold them (TSAN_FILES, names in FOLDER) when the folder lists them
  if(GRASPSIM_TSAN AND arg_TSAN_FILES)
    list(TRANSFORM arg_TSAN_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/)
    set(all ${arg_TSAN_FILES})
  endif()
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
    target_link_libraries(${target} PRIVATE ${libs} ${pch} GTest::gtest_main)
    target_precompile_headers(${target} REUSE_FROM ${pch})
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
    if(kind STREQUAL "fast" AND GRASPSIM_CTEST_SHARDS)
      math(EXPR last "${arg_SHARDS} - 1")
      foreach(k RANGE ${last})
        add_test(NAME ${target}/shard_${k} COMMAND ${target} --gtest_brief=1)
        # the larger programs' shards first (COST: seconds of a shard, about 10 each)
        set_tests_properties(${target}/shard_${k} PROPERTIES TIMEOUT 600 LABELS ${kind}
          COST ${arg_SHARDS} ENVIRONMENT "GTEST_TOTAL_SHARDS=${arg_SHARDS};GTEST_SHARD_INDEX=${k}")
      endforeach()
    else()
      gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
        PROPERTIES TIMEOUT 600 LABELS ${kind} COST ${cost})
    endif()
  endforeach()
endfunction()

graspsim_tests(sim sim_tests graspsim::sim PkgConfig::BULLET SHARDS 2
  TSAN_FILES collision_world_test.cpp dynamics_world_test.cpp feasibility_test.cpp
             mesh_orientation_test.cpp parallel_test.cpp)  # Bullet: one test checks its globals
graspsim_tests(hand hand_tests graspsim::hand SHARDS 2)
graspsim_tests(planner/quality quality_tests graspsim::quality)
graspsim_tests(planner planner_tests graspsim::planner nlohmann_json::nlohmann_json SHARDS 3 OPTIMIZED
  TSAN_FILES diagnosis_test.cpp plan_test.cpp sampling_test.cpp two_hands_test.cpp)
graspsim_tests(planner/shake shake_tests graspsim::shake)
graspsim_tests(planner/render render_tests graspsim::render SHARDS 2)
graspsim_tests(planner/scene scene_tests graspsim::scene)
graspsim_tests(planner/app app_tests graspsim::app TBB::tbb nlohmann_json::nlohmann_json SHARDS 3)
graspsim_tests(planner/serve serve_tests graspsim::serve PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
graspsim_tests(cli cli_tests graspsim::app nlohmann_json::nlohmann_json PkgConfig::HTTPLIB SHARDS 4)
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

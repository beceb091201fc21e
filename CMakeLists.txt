cmake_minimum_required(VERSION 3.25)
project(graspsim VERSION 0.1.0 LANGUAGES CXX)

# Release by default; GRASPSIM_SANITIZE=ON builds everything with ASan+UBSan (used by scripts/test).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(GRASPSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRASPSIM_BUILD_TESTS "Build the GoogleTest suites" ON)
# the sanitizer tree runs only the fast tests (ctest -LE slow): it need not build the slow ones
option(GRASPSIM_SLOW_TESTS "Build the tests labelled slow (whole plans, the browser page, Slurm)" ON)
# scripts/test builds the fast suite only in the sanitizer tree (it runs every test once: the fast
# ones under ASan+UBSan, the slow ones in Release); scripts/build release turns it back on
option(GRASPSIM_FAST_TESTS "Build the tests not labelled slow" ON)
option(GRASPSIM_UNITY_BUILD "Compile the libraries' and test programs' files a few at a time as one unit" ON)
option(GRASPSIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
# GRASPSIM_FUZZ=ON (clang only) builds tests/fuzz's libFuzzer targets, with every library
# instrumented for libFuzzer, ASan and UBSan. scripts/build asan turns it on with clang, so one
# sanitizer tree (build-asan/) builds both the sanitized tests and the fuzzers (scripts/fuzz).
option(GRASPSIM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
# GRASPSIM_TSAN=ON (build-tsan/, scripts/build tsan) builds everything with ThreadSanitizer;
# scripts/test runs the threaded tests there (planner, feasibility, shake).
option(GRASPSIM_TSAN "Build with ThreadSanitizer" OFF)
# the `graspsim` Python module (python/), built when Debian's Python and pybind11 are found
option(GRASPSIM_BUILD_PYTHON "Build the graspsim Python module when Python and pybind11 are found" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)
# warnings are errors in CI (and wherever GRASPSIM_WERROR=ON)
option(GRASPSIM_WERROR "Treat compiler warnings as errors" OFF)
if(GRASPSIM_WERROR)
  add_compile_options(-Werror)
endif()
# the test programs alone (tests/CMakeLists.txt): scripts/test compiles the fast suite only in
# the clang sanitizer tree, so CI holds its files to clang's warnings there
option(GRASPSIM_TESTS_WERROR "Treat compiler warnings in the test programs as errors" OFF)
# ccache, when installed, lets build trees and worktrees share compiled objects
find_program(GRASPSIM_CCACHE ccache)
if(GRASPSIM_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${GRASPSIM_CCACHE})
endif()
# lld, when installed (scripts/setup installs it), links the test programs several times faster
# than GNU ld, most of all the sanitizer trees' with their debug information
find_program(GRASPSIM_LLD ld.lld)
if(GRASPSIM_LLD)
  add_link_options(-fuse-ld=lld)
endif()
# Glue code (the test programs, the CLI's option parsing) is compiled at -O1 in Release: it
# spends its time in the libraries, which keep -O3, and -O1 compiles a test file in about
# three quarters of the time (measured on results_test.cpp 18.2 -> 14.9 s, two_hands_test.cpp
# 13.6 -> 9.7 s)
# g++ 12 at -O1 reports false bounds errors inside std::string's inlined copies there (GCC bugs
# 105329, 105651: "forming offset [32, 33] is out of the bounds [0, 32]"), so that family is off
# for glue code; the ASan tree checks the same code's bounds at run time
set(GRASPSIM_GLUE_OPTIONS $<$<CONFIG:Release>:-O1>)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND GRASPSIM_GLUE_OPTIONS -Wno-array-bounds -Wno-restrict -Wno-stringop-overflow)
endif()
# clang stamps a precompiled header with its build time unless told not to; without the stamp
# ccache can serve it (ccache manual, "Precompiled headers")
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(GRASPSIM_PCH_OPTIONS -Xclang -fno-pch-timestamp)
endif()
# the sanitizer trees' reports need file:line only: clang's line tables cost far less build time
# than full debug information
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(GRASPSIM_SANITIZER_DEBUG -gline-tables-only)
else()
  set(GRASPSIM_SANITIZER_DEBUG -g1)
endif()
# UBSan's object-size check (accesses beyond the object size the compiler can prove) is left to
# ASan, which checks every heap, stack and global access at run time: it cost 13% of the
# sanitizer tree's compile time (the shake library's unit: 31.1 -> 26.9 s with clang 14)
# So are three checks that clang puts at nearly every memory access and pointer step, which in
# Eigen's and Bullet's inlined code is most of a unit: null (ASan reports any load or store
# through a null pointer, as a SEGV with its stack), alignment and pointer-overflow. They cost
# 30% of that unit's compile (25.9 -> 18.1 s, clang 14, -O2). The mesh pre-check, the one file
# that walks the bytes of untrusted files, keeps all three (GRASPSIM_UBSAN_FULL_FILES); the
# rest of UBSan (integer overflow, shifts, float-to-int casts, bounds of fixed arrays, enums,
# bools, vptr, missing returns, division by zero) stays on everywhere.
set(GRASPSIM_UBSAN_OPTIONS -fno-sanitize-recover=undefined
    -fno-sanitize=object-size,null,alignment,pointer-overflow)
set(GRASPSIM_UBSAN_FULL_FILES sim/mesh_precheck.cpp)
if(GRASPSIM_SANITIZE)
  # -O2 (ASan wants -O1 or more): at -O1 clang leaves Eigen's small evaluator functions out of
  # line, and the instrumented tests spend their time in calls; -O2 ran planner_tests in 32.8
  # instead of 42.4 CPU s (Plan.KeepsOnlyThreeExamplesOf100000... 15.7 -> 9.6 s) for 6% more
  # compile time of its libraries and tests (228 -> 243 s). Assertions stay on (a Debug build,
  # NDEBUG unset); line tables only
  string(REPLACE "-g" "" CMAKE_CXX_FLAGS_DEBUG "${CMAKE_CXX_FLAGS_DEBUG}")
  add_compile_options(-O2 ${GRASPSIM_SANITIZER_DEBUG} -fsanitize=address,undefined
                      -fno-omit-frame-pointer ${GRASPSIM_UBSAN_OPTIONS})
  add_link_options(-fsanitize=address,undefined)
  # Glue code (the test programs, the CLI) at -O0 here: its run time is spent in the libraries,
  # which keep -O2, and -O0 about halves its compile (the test programs' units 164 -> 94 s, the
  # CLI's 43 -> 18 s; the nine fast programs other than planner_tests ran in 83.9 instead of
  # 78.4 s, clang 14). The sanitizers check -O0 code at least as
  # closely: no access is optimised away. Test programs whose own code does heavy work (a
  # brute-force oracle) ask for the libraries' level: OPTIMIZED in tests/CMakeLists.txt. The
  # same in the ThreadSanitizer tree (below).
  list(APPEND GRASPSIM_GLUE_OPTIONS -O0)
endif()

if(GRASPSIM_TSAN)
  if(GRASPSIM_SANITIZE OR GRASPSIM_FUZZ)
    message(FATAL_ERROR "GRASPSIM_TSAN cannot be combined with GRASPSIM_SANITIZE or GRASPSIM_FUZZ")
  endif()
  add_compile_options(-O1 -fsanitize=thread -fno-omit-frame-pointer ${GRASPSIM_SANITIZER_DEBUG})
  list(APPEND GRASPSIM_GLUE_OPTIONS -O0)
  # sim/parallel.h runs its workers on std::threads (TSan cannot see into the uninstrumented libtbb)
  add_compile_definitions(GRASPSIM_TSAN)
  add_link_options(-fsanitize=thread)
endif()
if(GRASPSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GRASPSIM_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++), was ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # coverage instrumentation for libFuzzer; a plain main (the GoogleTest executables) links too
  add_compile_options(-fsanitize=fuzzer-no-link)
  if(NOT GRASPSIM_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                        ${GRASPSIM_UBSAN_OPTIONS} ${GRASPSIM_SANITIZER_DEBUG})
    add_link_options(-fsanitize=address,undefined)
  endif()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(YAMLCPP REQUIRED IMPORTED_TARGET yaml-cpp)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(Qhull REQUIRED)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Threads REQUIRED)

# Where the installed data (built-in hands) lives; the build tree uses the source copy.
set(GRASPSIM_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/hand/data" CACHE PATH "Built-in hand files")

add_subdirectory(sim)
add_subdirectory(hand)
add_subdirectory(planner)
# Eigen and the standard headers every library file uses, parsed once per library instead of
# once per file, in the clang trees (sanitizers): parsing is a large part of a file's compile time
# (plan.cpp: 5.2 s of 8.6 s). Not with g++ 12: behind a precompiled header it reports false
# -Warray-bounds errors inside std::string (mesh_report.cpp, app/render.cpp), which -Werror fails.
# Each library (and the CLI) compiles its files a few at a time as one unit (CMake's unity
# build): the same headers are then parsed once per batch, not once per file. Files whose
# file-local helpers share a name with another file's of the same library compile alone.
set(GRASPSIM_UNITY_SKIP_LIBS
  planner/app/color.cpp planner/scene/scene_writer.cpp planner/scene/study.cpp
  sim/mesh_precheck.cpp sim/shape_tessellation.cpp)
foreach(f ${GRASPSIM_UNITY_SKIP_LIBS})
  get_filename_component(d ${f} DIRECTORY)
  set_source_files_properties(${f} DIRECTORY ${d} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endforeach()
if(GRASPSIM_SANITIZE OR GRASPSIM_FUZZ)
  foreach(f ${GRASPSIM_UBSAN_FULL_FILES})
    get_filename_component(d ${f} DIRECTORY)
    set_source_files_properties(${f} DIRECTORY ${d} PROPERTIES
      COMPILE_OPTIONS "-fsanitize=null,alignment,pointer-overflow")
  endforeach()
endif()
# g++'s -Wsubobject-linkage flags a class with a member of a file-local type when the file is
# #included, which in a unity batch every file is: no ODR hazard there (one unit, one class).
if(GRASPSIM_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(GRASPSIM_UNITY_OPTIONS -Wno-subobject-linkage)
endif()
foreach(lib graspsim_sim graspsim_hand graspsim_planner graspsim_quality graspsim_shake
            graspsim_render graspsim_scene graspsim_app graspsim_serve graspsim)
  set_target_properties(${lib} PROPERTIES UNITY_BUILD ${GRASPSIM_UNITY_BUILD}
    UNITY_BUILD_BATCH_SIZE 6)
  target_compile_options(${lib} PRIVATE ${GRASPSIM_UNITY_OPTIONS})
endforeach()
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  foreach(lib graspsim_sim graspsim_hand graspsim_planner graspsim_quality graspsim_shake
              graspsim_render graspsim_scene graspsim_app graspsim_serve)
    target_precompile_headers(${lib} PRIVATE <Eigen/Core> <Eigen/Geometry> <algorithm>
      <functional> <map> <memory> <optional> <sstream> <string> <vector>)
    target_compile_options(${lib} PRIVATE ${GRASPSIM_PCH_OPTIONS})
  endforeach()
endif()

if(GRASPSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GRASPSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(GRASPSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
# after tests/: its pytest suite is registered with ctest when the tests are built
if(GRASPSIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

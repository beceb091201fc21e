# The `graspsim` Python module (pybind11): one binding per app:: library call (graspsim.cpp), its
# type stubs (graspsim.pyi) and the pytest suite (tests/). Built against Debian's /usr/bin/python3
# (pass -DPython3_EXECUTABLE=... for another); skipped with a message when Python's headers or
# pybind11 are missing, and in the sanitizer build (an ASan module cannot be loaded into an
# uninstrumented interpreter); likewise in the TSan and fuzz trees.
if(GRASPSIM_SANITIZE OR GRASPSIM_TSAN OR GRASPSIM_FUZZ)
  message(STATUS "graspsim Python module: skipped in the sanitizer build")
  return()
endif()
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "graspsim Python module: skipped (needs python3-dev and pybind11-dev; scripts/setup installs them)")
  return()
endif()
message(STATUS "graspsim Python module: for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

# a shared module links the static libraries: they need position-independent code
set_property(TARGET graspsim_sim graspsim_hand graspsim_quality graspsim_planner graspsim_shake
  graspsim_render graspsim_scene graspsim_app PROPERTY POSITION_INDEPENDENT_CODE ON)

# NO_EXTRAS: no link-time optimisation (the libraries are not built for it) and no stripping
pybind11_add_module(graspsim_python MODULE NO_EXTRAS graspsim.cpp)
target_link_libraries(graspsim_python PRIVATE graspsim::app)
target_compile_definitions(graspsim_python PRIVATE GRASPSIM_VERSION="${PROJECT_VERSION}")
set_target_properties(graspsim_python PROPERTIES
  OUTPUT_NAME graspsim
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
# the stubs sit beside the module, in the build tree and installed
configure_file(graspsim.pyi ${CMAKE_BINARY_DIR}/python/graspsim.pyi COPYONLY)

# installed where Debian's python3 looks: /usr/lib/python3/dist-packages under /usr, else
# <prefix>/lib/python3.X/dist-packages (/usr/local/lib/python3.11/dist-packages by default)
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(default_dir lib/python3/dist-packages)
else()
  set(default_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(GRASPSIM_PYTHON_INSTALL_DIR ${default_dir} CACHE PATH
  "Where `cmake --install` puts the graspsim module (relative to the prefix)")
install(TARGETS graspsim_python LIBRARY DESTINATION ${GRASPSIM_PYTHON_INSTALL_DIR})
install(FILES graspsim.pyi DESTINATION ${GRASPSIM_PYTHON_INSTALL_DIR})

# the pytest suite, run by ctest (and so by scripts/test): pytest fails (exit 5) when it collects
# nothing, and a skipped test fails the run too, so the suite cannot pass without running
if(GRASPSIM_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -p no:cacheprovider -rs -v ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRASPSIM_BINARY=$<TARGET_FILE:graspsim>;GRASPSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    FAIL_REGULAR_EXPRESSION "[0-9]+ skipped"
    LABELS "python;slow"
    COST 40  # seconds: started among the first on a fresh tree (no ctest timings yet), not last
    TIMEOUT 900)
endif()

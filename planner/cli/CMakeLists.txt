# The graspsim program: one file per subcommand; each parses, calls one app function, prints.
file(GLOB GRASPSIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(graspsim ${GRASPSIM_CLI_SOURCES})
target_link_libraries(graspsim PRIVATE graspsim::app graspsim::serve CLI11::CLI11 nlohmann_json::nlohmann_json)
# CLI11 is header-only and heavy: parse it once for all subcommand files
target_precompile_headers(graspsim PRIVATE <CLI/CLI.hpp>)
target_compile_options(graspsim PRIVATE ${GRASPSIM_GLUE_OPTIONS} ${GRASPSIM_PCH_OPTIONS})
set_target_properties(graspsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/planner)
install(TARGETS graspsim RUNTIME DESTINATION bin)

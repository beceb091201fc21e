# libFuzzer targets (GRASPSIM_FUZZ=ON, clang, a build tree of their own: scripts/fuzz). Every
# library they reach is built with -fsanitize=fuzzer-no-link,address,undefined by the top level.
function(graspsim_fuzzer name)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE GRASPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

graspsim_fuzzer(mesh_fuzz graspsim::sim)
graspsim_fuzzer(precheck_fuzz graspsim::sim)
graspsim_fuzzer(scene_fuzz graspsim::scene)
graspsim_fuzzer(hand_fuzz graspsim::hand)
graspsim_fuzzer(study_fuzz graspsim::scene)
graspsim_fuzzer(grasps_fuzz graspsim::planner)
graspsim_fuzzer(quality_fuzz graspsim::planner)
graspsim_fuzzer(api_fuzz graspsim::serve)
add_custom_target(fuzzers DEPENDS mesh_fuzz precheck_fuzz scene_fuzz study_fuzz hand_fuzz grasps_fuzz quality_fuzz api_fuzz)

# graspsim::scene — the scene file: YAML -> plain values, each stage's own parameter structs.
# Every translation from the file to parameters is here (yaml-cpp stays private).
file(GLOB GRASPSIM_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(graspsim_scene STATIC ${GRASPSIM_SCENE_SOURCES})
add_library(graspsim::scene ALIAS graspsim_scene)
target_link_libraries(graspsim_scene PUBLIC graspsim::planner graspsim::shake graspsim::render
  PRIVATE PkgConfig::YAMLCPP)

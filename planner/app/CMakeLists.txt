# graspsim::app — one library call per command, shared by every front end (CLI, serve, batch,
# Python): prepare a scene's meshes, check, colour, render, plan, shake.
file(GLOB GRASPSIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(graspsim_app STATIC ${GRASPSIM_APP_SOURCES})
add_library(graspsim::app ALIAS graspsim_app)
target_link_libraries(graspsim_app PUBLIC graspsim::scene
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb)

# graspsim::shake — the dynamic shake test of planned grasps (drives sim's dynamics world).
file(GLOB GRASPSIM_SHAKE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(graspsim_shake STATIC ${GRASPSIM_SHAKE_SOURCES})
add_library(graspsim::shake ALIAS graspsim_shake)
target_link_libraries(graspsim_shake PUBLIC graspsim::planner)

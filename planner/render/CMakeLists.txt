# graspsim::render — pictures: hands, grips, grasps, contact sheets (sim's offscreen renderer).
file(GLOB GRASPSIM_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(graspsim_render STATIC ${GRASPSIM_RENDER_SOURCES})
add_library(graspsim::render ALIAS graspsim_render)
target_link_libraries(graspsim_render PUBLIC graspsim::planner)

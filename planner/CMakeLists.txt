# The planner's stages, one library per folder, in the order of the data flow (README "Where
# things are"):
#   quality/  contacts, friction pyramids, wrench hull (Eigen, Qhull)
#   .         the pipeline: approach, closing, contacts, obstacle checks, sampling, ranking, results
#   shake/    the dynamic shake test (sim's dynamics world with the hand)
#   render/   pictures of hands and grasps
#   scene/    the scene file: YAML -> each stage's own parameter structs
#   app/      one library call per command (check, color, render, plan, shake), used by every
#             front end
#   serve/    `graspsim serve`: the JSON API and the browser page over app:: calls
#   cli/      the graspsim program: parse options, call one app function, print
add_subdirectory(quality)

file(GLOB GRASPSIM_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(graspsim_planner STATIC ${GRASPSIM_PLANNER_SOURCES})
add_library(graspsim::planner ALIAS graspsim_planner)
target_include_directories(graspsim_planner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graspsim_planner
  PUBLIC graspsim::hand graspsim::sim graspsim::quality
  PRIVATE nlohmann_json::nlohmann_json)

add_subdirectory(shake)
add_subdirectory(render)
add_subdirectory(scene)
add_subdirectory(app)
add_subdirectory(serve)
add_subdirectory(cli)

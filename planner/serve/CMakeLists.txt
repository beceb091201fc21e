# graspsim::serve — `graspsim serve`: the JSON API over app:: calls, the HTTP server
# (cpp-httplib from Debian, private) and the page's files (web/page; three.js and playwright-core
# from the npm registry in web/node_modules, installed by scripts/setup from web/package-lock.json).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
file(GLOB GRASPSIM_SERVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(graspsim_serve STATIC ${GRASPSIM_SERVE_SOURCES})
add_library(graspsim::serve ALIAS graspsim_serve)
target_link_libraries(graspsim_serve PUBLIC graspsim::app
  PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(graspsim_serve PRIVATE
  GRASPSIM_SERVE_ASSETS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/web")

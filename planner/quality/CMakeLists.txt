# graspsim::quality — contacts, friction pyramids, the 6D wrench hull, epsilon, volume, gravity
# load. Eigen and Qhull only: no Bullet, no meshes, no scene types (sim/error.h is header-only).
file(GLOB GRASPSIM_QUALITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(graspsim_quality STATIC ${GRASPSIM_QUALITY_SOURCES})
add_library(graspsim::quality ALIAS graspsim_quality)
target_include_directories(graspsim_quality PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graspsim_quality PUBLIC Eigen3::Eigen PRIVATE Qhull::qhull_r Qhull::qhullcpp)

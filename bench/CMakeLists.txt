# Google Benchmark programs; scripts/bench runs them.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${benches})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE graspsim::app benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE GRASPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

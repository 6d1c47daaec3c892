# Benchmarks: each bench_<area>*.cpp is an executable printing the figures an
# issue asks for. Not run by ctest: speed is measured here, not asserted.
#   bench_plugin_<x>*.cpp links snowfx_plugin_<x>; bench_<x>*.cpp links every renderer library.
find_package(benchmark REQUIRED)
get_property(SNOWFX_ALL_AREAS GLOBAL PROPERTY SNOWFX_AREAS)
file(GLOB SNOWFX_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${SNOWFX_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(name MATCHES "^bench_plugin_([a-z]+)")
    target_link_libraries(${name} PRIVATE snowfx_plugin_${CMAKE_MATCH_1})
  else()
    foreach(a ${SNOWFX_ALL_AREAS})
      target_link_libraries(${name} PRIVATE snowfx_${a})
    endforeach()
  endif()
  target_link_libraries(${name} PRIVATE benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/plugin/include)
  target_compile_definitions(${name} PRIVATE
    SNOWFX_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets"
    SNOWFX_BIN="${CMAKE_BINARY_DIR}/bin/snowfx"
    SNOWFX_PLUGIN_PATH="${CMAKE_BINARY_DIR}/plugins/snowfx_snow.so"
    SNOWFX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()

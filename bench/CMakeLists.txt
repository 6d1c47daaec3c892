# Benchmarks and surveys: each bench_<area>*.cpp (speed) and surveys/survey_*.cpp
# (calibration tables) is one program printing the figures an issue asks for.
# Not run by ctest: speed is measured here, not asserted. Every program runs in
# the one harness (harness/: main(), declared options, --help, --json).
#   bench_plugin_<x>*.cpp / survey_plugin_<x>*.cpp link snowfx_plugin_<x> (and the
#   renderer's scene library for its PLY reader); the others link every renderer library.
get_property(SNOWFX_ALL_AREAS GLOBAL PROPERTY SNOWFX_AREAS)
add_library(snowfx_bench_harness STATIC harness/harness.cpp)
target_include_directories(snowfx_bench_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(snowfx_bench_harness PRIVATE ${SNOWFX_WARNINGS})
target_compile_definitions(snowfx_bench_harness PRIVATE
  SNOWFX_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets" SNOWFX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  SNOWFX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
set(SNOWFX_HARNESS_PROGRAMS "")
set(SNOWFX_HARNESS_TARGETS "")

file(GLOB SNOWFX_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/surveys/survey_*.cpp)
foreach(src ${SNOWFX_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(name MATCHES "^(bench|survey)_plugin_([a-z]+)")
    target_link_libraries(${name} PRIVATE snowfx_plugin_${CMAKE_MATCH_2} snowfx_scene)
  else()
    foreach(a ${SNOWFX_ALL_AREAS})
      target_link_libraries(${name} PRIVATE snowfx_${a})
    endforeach()
  endif()
  target_link_libraries(${name} PRIVATE snowfx_common snowfx_bench_harness)  # main() and the declared options
  list(APPEND SNOWFX_HARNESS_PROGRAMS $<TARGET_FILE:${name}>)
  list(APPEND SNOWFX_HARNESS_TARGETS ${name})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/plugin/include ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SNOWFX_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets"
    SNOWFX_BIN="${CMAKE_BINARY_DIR}/bin/snowfx"
    SNOWFX_PLUGIN_PATH="${CMAKE_BINARY_DIR}/plugins/snowfx_snow.so"
    SNOWFX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()

# docs/benchmarks/reference.md is what the programs' declarations print
# (--markdown): rewrite it with the target docs_benchmarks; the test
# docs.benchmarks_current fails when the committed page is stale.
list(JOIN SNOWFX_HARNESS_PROGRAMS "|" programs)
add_custom_target(docs_benchmarks
  COMMAND ${CMAKE_COMMAND} "-DPROGRAMS=${programs}" -DPAGE=${CMAKE_SOURCE_DIR}/docs/benchmarks/reference.md -DMODE=write
          -P ${CMAKE_SOURCE_DIR}/cmake/BenchmarkDocs.cmake
  COMMENT "Writing docs/benchmarks/reference.md from the benchmarks' declarations" VERBATIM)
add_dependencies(docs_benchmarks ${SNOWFX_HARNESS_TARGETS})
if(SNOWFX_BUILD_TESTS)
  add_test(NAME docs.benchmarks_current
           COMMAND ${CMAKE_COMMAND} "-DPROGRAMS=${programs}" -DPAGE=${CMAKE_SOURCE_DIR}/docs/benchmarks/reference.md
                   -DMODE=check -DWORK_DIR=${CMAKE_BINARY_DIR}/test_tmp/docs/benchmarks
                   -P ${CMAKE_SOURCE_DIR}/cmake/BenchmarkDocs.cmake)
  set_tests_properties(docs.benchmarks_current PROPERTIES LABELS docs TIMEOUT 120)
endif()

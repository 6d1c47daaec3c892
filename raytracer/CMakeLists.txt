# The path tracer and the snowfx command. Each folder under src/ is one idea
# and one static library (snowfx_<folder>), declared in its own
# CMakeLists.txt with  snowfx_area(<name> [DEPS <areas>] [LIBS <targets>]).
# src/cli/ is the executable: its files are linked whole, so a command
# file registers itself without a central list.
set_property(GLOBAL PROPERTY SNOWFX_AREAS "")
function(snowfx_area name)
  cmake_parse_arguments(A "" "" "DEPS;LIBS" ${ARGN})
  # A large area keeps its rooms in subfolders (render/materials, ...).
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  set(lib snowfx_${name})
  if(NOT sources)  # a folder not written yet: an empty interface library
    add_library(${lib} INTERFACE)
    return()
  endif()
  add_library(${lib} STATIC ${sources})
  target_include_directories(${lib} PUBLIC ${CMAKE_SOURCE_DIR}/raytracer/src ${CMAKE_SOURCE_DIR}/plugin/include)
  target_link_libraries(${lib} PUBLIC ${SNOWFX_GLM} TBB::tbb Threads::Threads ${A_LIBS})
  foreach(d ${A_DEPS})
    target_link_libraries(${lib} PUBLIC snowfx_${d})
  endforeach()
  target_compile_options(${lib} PRIVATE ${SNOWFX_WARNINGS})
  set_property(GLOBAL APPEND PROPERTY SNOWFX_AREAS ${name})
endfunction()

file(GLOB SNOWFX_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
foreach(dir ${SNOWFX_DIRS})
  get_filename_component(n ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT n STREQUAL "cli")
    add_subdirectory(${dir})
  endif()
endforeach()

file(GLOB SNOWFX_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(snowfx ${SNOWFX_CLI_SOURCES})
get_property(areas GLOBAL PROPERTY SNOWFX_AREAS)
foreach(a ${areas})
  target_link_libraries(snowfx PRIVATE snowfx_${a})
endforeach()
target_include_directories(snowfx PRIVATE ${CMAKE_SOURCE_DIR}/raytracer/src)
target_compile_options(snowfx PRIVATE ${SNOWFX_WARNINGS})
set_target_properties(snowfx PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(snowfx snowfx_snow)

# docs/parameters/*.md from the parameter tables (cmake/ParameterDocs.cmake;
# the test docs.parameters_current fails while they differ).
add_custom_target(docs_parameters
  COMMAND ${CMAKE_COMMAND} -DSNOWFX=$<TARGET_FILE:snowfx> -DDOCS_DIR=${CMAKE_SOURCE_DIR}/docs/parameters -DMODE=write
          -P ${CMAKE_SOURCE_DIR}/cmake/ParameterDocs.cmake
  DEPENDS snowfx snowfx_snow
  COMMENT "Writing docs/parameters/*.md from the parameter tables"
  VERBATIM)

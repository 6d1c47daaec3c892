# The snow plugin. Each folder under src/ is one idea and one static library
# (snowfx_plugin_<folder>, unit-testable on its own); the shared module
# snowfx_snow links them all whole (generators register themselves) and
# exports exactly one symbol, snowfx_plugin_entry.
#
# A folder declares itself in its own CMakeLists.txt with
#   snowfx_plugin_area(<name> [DEPS <other areas>] [LIBS <imported targets>])
set(SNOWFX_PLUGIN_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_property(GLOBAL PROPERTY SNOWFX_PLUGIN_AREAS "")

function(snowfx_plugin_area name)
  cmake_parse_arguments(A "" "" "DEPS;LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  set(lib snowfx_plugin_${name})
  if(NOT sources)  # a folder not written yet: an empty interface library
    add_library(${lib} INTERFACE)
    return()
  endif()
  add_library(${lib} STATIC ${sources})
  target_include_directories(${lib} PUBLIC ${SNOWFX_PLUGIN_INCLUDE} ${CMAKE_SOURCE_DIR}/plugin/src)
  target_link_libraries(${lib} PUBLIC TBB::tbb ${SNOWFX_GLM} Threads::Threads ${A_LIBS})
  foreach(d ${A_DEPS})
    target_link_libraries(${lib} PUBLIC snowfx_plugin_${d})
  endforeach()
  target_compile_options(${lib} PRIVATE ${SNOWFX_WARNINGS})
  set_target_properties(${lib} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  set_property(GLOBAL APPEND PROPERTY SNOWFX_PLUGIN_AREAS ${name})
endfunction()

file(GLOB SNOWFX_PLUGIN_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
foreach(dir ${SNOWFX_PLUGIN_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Every area inside one --whole-archive group, each exactly once (so the
# generators' static Registrars are kept); their transitive dependencies
# follow as usual. ($<LINK_LIBRARY:WHOLE_ARCHIVE> cannot be used: areas also
# link each other normally, and CMake refuses one item with two features.)
get_property(areas GLOBAL PROPERTY SNOWFX_PLUGIN_AREAS)
set(whole "")
foreach(a ${areas})
  list(APPEND whole snowfx_plugin_${a})
endforeach()

add_library(snowfx_snow MODULE ${CMAKE_CURRENT_SOURCE_DIR}/entry.cpp)
target_include_directories(snowfx_snow PRIVATE ${SNOWFX_PLUGIN_INCLUDE} ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(snowfx_snow PRIVATE "-Wl,--whole-archive" ${whole} "-Wl,--no-whole-archive")
target_compile_options(snowfx_snow PRIVATE ${SNOWFX_WARNINGS})
set_target_properties(snowfx_snow PROPERTIES
  PREFIX "" OUTPUT_NAME "snowfx_snow"
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Keep the dependencies' symbols out of the dynamic table too.
target_link_options(snowfx_snow PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)

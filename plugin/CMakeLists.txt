# The snow plugin. Each folder under src/ is one idea and one static library
# (snowfx_plugin_<folder>, unit-testable on its own). Two shared modules,
# each linking its areas whole (generators register themselves):
#   snowfx_snow      the plugin: every area that needs no OpenVDB; exports
#                    exactly one symbol, snowfx_plugin_entry.
#   snowfx_snow_vdb  the areas that link OpenVDB (mold, grains); opened by
#                    snowfx_snow on the first run of one of their generators
#                    (vdb_library.cpp), so a flake never pays for OpenVDB's
#                    loading (docs/flakes.md). Exports one symbol too.
# snowfx_snow publishes the vdb generators' descriptions from a manifest
# generated at build time from snowfx_snow_vdb itself (tools/vdb_manifest.cpp),
# so the host sees one plugin with every generator, as before.
#
# A folder declares itself in its own CMakeLists.txt with
#   snowfx_plugin_area(<name> [DEPS <other areas>] [LIBS <imported targets>])
set(SNOWFX_PLUGIN_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The utilities the plugin and the renderer share (include/snowfx/common/:
# hash, RNG, constants, noise, snow types): header-only, so linking it adds
# only the include folder (docs/architecture.md, "Shared code").
add_library(snowfx_common INTERFACE)
target_include_directories(snowfx_common INTERFACE ${SNOWFX_PLUGIN_INCLUDE})
target_compile_features(snowfx_common INTERFACE cxx_std_17)
set_property(GLOBAL PROPERTY SNOWFX_PLUGIN_AREAS "")
set_property(GLOBAL PROPERTY SNOWFX_PLUGIN_VDB_AREAS "")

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
  target_link_libraries(${lib} PUBLIC snowfx_common TBB::tbb ${SNOWFX_GLM} Threads::Threads ${A_LIBS})
  foreach(d ${A_DEPS})
    target_link_libraries(${lib} PUBLIC snowfx_plugin_${d})
  endforeach()
  target_compile_options(${lib} PRIVATE ${SNOWFX_WARNINGS})
  set_target_properties(${lib} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if("OpenVDB::openvdb" IN_LIST A_LIBS)
    set_property(GLOBAL APPEND PROPERTY SNOWFX_PLUGIN_VDB_AREAS ${name})
  else()
    set_property(GLOBAL APPEND PROPERTY SNOWFX_PLUGIN_AREAS ${name})
  endif()
endfunction()

file(GLOB SNOWFX_PLUGIN_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
foreach(dir ${SNOWFX_PLUGIN_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Each module's areas inside one --whole-archive group, each exactly once (so
# the generators' static Registrars are kept); their transitive dependencies
# follow as usual. ($<LINK_LIBRARY:WHOLE_ARCHIVE> cannot be used: areas also
# link each other normally, and CMake refuses one item with two features.)
function(snowfx_plugin_module target property)
  get_property(areas GLOBAL PROPERTY ${property})
  set(whole "")
  foreach(a ${areas})
    list(APPEND whole snowfx_plugin_${a})
  endforeach()
  add_library(${target} MODULE ${ARGN})
  target_include_directories(${target} PRIVATE ${SNOWFX_PLUGIN_INCLUDE} ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${target} PRIVATE "-Wl,--whole-archive" ${whole} "-Wl,--no-whole-archive" ${CMAKE_DL_LIBS})
  target_compile_options(${target} PRIVATE ${SNOWFX_WARNINGS})
  set_target_properties(${target} PROPERTIES
    PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  # Keep the dependencies' symbols out of the dynamic table too.
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
endfunction()

snowfx_plugin_module(snowfx_snow_vdb SNOWFX_PLUGIN_VDB_AREAS ${CMAKE_CURRENT_SOURCE_DIR}/vdb_entry.cpp)

# The vdb generators' descriptions (id, doc, flags, parameter table), read
# from the built snowfx_snow_vdb: regenerated, and snowfx_snow rebuilt, when
# it changes (so the host's cache salt, the plugin file's size and time
# stamp, changes with it).
add_executable(snowfx_vdb_manifest ${CMAKE_CURRENT_SOURCE_DIR}/tools/vdb_manifest.cpp)
target_include_directories(snowfx_vdb_manifest PRIVATE ${SNOWFX_PLUGIN_INCLUDE} ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(snowfx_vdb_manifest PRIVATE ${SNOWFX_GLM} ${CMAKE_DL_LIBS})
target_compile_options(snowfx_vdb_manifest PRIVATE ${SNOWFX_WARNINGS})
set(SNOWFX_VDB_MANIFEST ${CMAKE_CURRENT_BINARY_DIR}/vdb_manifest.cpp)
add_custom_command(
  OUTPUT ${SNOWFX_VDB_MANIFEST}
  # (Under -DSNOWFX_SANITIZE the tool is instrumented too: OpenVDB's process-lifetime singletons are not leaks.)
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
          $<TARGET_FILE:snowfx_vdb_manifest> $<TARGET_FILE:snowfx_snow_vdb> ${SNOWFX_VDB_MANIFEST}
  DEPENDS snowfx_vdb_manifest snowfx_snow_vdb $<TARGET_FILE:snowfx_snow_vdb>
  COMMENT "Describing the generators of snowfx_snow_vdb"
  VERBATIM)

# snowfx_snow's side of the split, a static library so that --exclude-libs
# keeps its (template) symbols out of the plugin's dynamic table.
add_library(snowfx_plugin_vdb_library STATIC ${CMAKE_CURRENT_SOURCE_DIR}/vdb_library.cpp ${SNOWFX_VDB_MANIFEST})
target_include_directories(snowfx_plugin_vdb_library PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(snowfx_plugin_vdb_library PUBLIC snowfx_plugin_abi ${CMAKE_DL_LIBS})
target_compile_definitions(snowfx_plugin_vdb_library PRIVATE SNOWFX_VDB_LIBRARY="$<TARGET_FILE_NAME:snowfx_snow_vdb>")
target_compile_options(snowfx_plugin_vdb_library PRIVATE ${SNOWFX_WARNINGS})
set_target_properties(snowfx_plugin_vdb_library PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

snowfx_plugin_module(snowfx_snow SNOWFX_PLUGIN_AREAS ${CMAKE_CURRENT_SOURCE_DIR}/entry.cpp)
target_link_libraries(snowfx_snow PRIVATE snowfx_plugin_vdb_library)

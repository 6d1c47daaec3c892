# The path tracer and the snowfx command. Each folder under src/ is one idea
# and one static library (snowfx_<folder>), declared in its own
# CMakeLists.txt with  snowfx_area(<name> [DEPS <areas>] [LIBS <targets>]).
# src/cli/ is the snowfx executable and its command module (below): their
# files are linked whole, so a command file registers itself without a
# central list.
find_package(PNG REQUIRED)  # io/png_output.cpp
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
  target_link_libraries(${lib} PUBLIC snowfx_common ${SNOWFX_GLM} TBB::tbb Threads::Threads ${A_LIBS})
  foreach(d ${A_DEPS})
    target_link_libraries(${lib} PUBLIC snowfx_${d})
  endforeach()
  target_compile_options(${lib} PRIVATE ${SNOWFX_WARNINGS})
  # Position-independent for the command module; hidden symbols so that code
  # is compiled as in an executable (direct calls, inlining, no PLT).
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  set_property(GLOBAL APPEND PROPERTY SNOWFX_AREAS ${name})
endfunction()

file(GLOB SNOWFX_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
foreach(dir ${SNOWFX_DIRS})
  get_filename_component(n ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT n STREQUAL "cli")
    add_subdirectory(${dir})
  endif()
endforeach()

# The executable holds only what must start fast and never needs
# OpenImageIO, OpenColorIO or the renderer: dispatch, help, `snowfx flake`.
# Every other command is in snowfx_commands.so beside it, loaded on first use
# (src/cli/command_module.h): OIIO's ~260 shared libraries cost ~0.3 s of
# dynamic loading per process. command.cpp and support.cpp are in both.
set(SNOWFX_CLI_EXE_ONLY main.cpp command_module.cpp cmd_flake.cpp)
set(SNOWFX_CLI_BOTH command.cpp support.cpp)
file(GLOB SNOWFX_CLI_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/src/cli ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
set(SNOWFX_CLI_MODULE_SOURCES ${SNOWFX_CLI_SOURCES})
list(REMOVE_ITEM SNOWFX_CLI_MODULE_SOURCES ${SNOWFX_CLI_EXE_ONLY})
list(TRANSFORM SNOWFX_CLI_MODULE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/)
set(SNOWFX_CLI_EXE_SOURCES ${SNOWFX_CLI_EXE_ONLY} ${SNOWFX_CLI_BOTH})
list(TRANSFORM SNOWFX_CLI_EXE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/)

add_library(snowfx_commands MODULE ${SNOWFX_CLI_MODULE_SOURCES})
get_property(areas GLOBAL PROPERTY SNOWFX_AREAS)
foreach(a ${areas})
  target_link_libraries(snowfx_commands PRIVATE snowfx_${a})
endforeach()
target_include_directories(snowfx_commands PRIVATE ${CMAKE_SOURCE_DIR}/raytracer/src)
target_compile_options(snowfx_commands PRIVATE ${SNOWFX_WARNINGS})
set_target_properties(snowfx_commands PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
if(NOT SNOWFX_SANITIZE)  # a symbol missing from the module fails the build, not its first use
  target_link_options(snowfx_commands PRIVATE "LINKER:-z,defs")
endif()

add_executable(snowfx ${SNOWFX_CLI_EXE_SOURCES})
# The io area links OIIO for its other writers: as-needed drops it, since
# no object the executable uses refers to it (tests/cli checks what loads).
target_link_options(snowfx PRIVATE "LINKER:--as-needed")
target_link_libraries(snowfx PRIVATE snowfx_host snowfx_scene snowfx_io snowfx_frames ${CMAKE_DL_LIBS})
target_include_directories(snowfx PRIVATE ${CMAKE_SOURCE_DIR}/raytracer/src)
target_compile_options(snowfx PRIVATE ${SNOWFX_WARNINGS})
set_target_properties(snowfx PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(snowfx snowfx_snow snowfx_commands)

# docs/parameters/*.md from the parameter tables (cmake/ParameterDocs.cmake;
# the test docs.parameters_current fails while they differ).
add_custom_target(docs_parameters
  COMMAND ${CMAKE_COMMAND} -DSNOWFX=$<TARGET_FILE:snowfx> -DDOCS_DIR=${CMAKE_SOURCE_DIR}/docs/parameters -DMODE=write
          -P ${CMAKE_SOURCE_DIR}/cmake/ParameterDocs.cmake
  DEPENDS snowfx snowfx_snow
  COMMENT "Writing docs/parameters/*.md from the parameter tables"
  VERBATIM)

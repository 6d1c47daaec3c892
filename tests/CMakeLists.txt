# One GoogleTest executable per folder under tests/ (one folder per area);
# each test_*.cpp in it is part of that executable.
#   tests/plugin_<x>/  links snowfx_plugin_<x>;  tests/<x>/ links snowfx_<x>
#   (or, when there is no such library, every renderer library).
# A folder's extra.cmake may add libraries (target ${exe}) or script tests.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB SNOWFX_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
get_property(SNOWFX_ALL_AREAS GLOBAL PROPERTY SNOWFX_AREAS)
foreach(dir ${SNOWFX_TEST_DIRS})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(area ${dir} NAME)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/test_*.cpp)
  if(sources)
    set(exe test_${area})
    add_executable(${exe} ${sources})
    if(TARGET snowfx_${area})
      target_link_libraries(${exe} PRIVATE snowfx_${area})
    elseif(NOT area MATCHES "^plugin_")
      foreach(a ${SNOWFX_ALL_AREAS})
        target_link_libraries(${exe} PRIVATE snowfx_${a})
      endforeach()
    endif()
    target_link_libraries(${exe} PRIVATE snowfx_common GTest::gtest_main GTest::gmock)
    target_include_directories(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/plugin/include ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(${exe} PRIVATE ${SNOWFX_WARNINGS})
    target_compile_definitions(${exe} PRIVATE
      SNOWFX_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
      SNOWFX_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets"
      SNOWFX_BIN="${CMAKE_BINARY_DIR}/bin/snowfx"
      SNOWFX_PLUGIN_PATH="${CMAKE_BINARY_DIR}/plugins/snowfx_snow.so"
      SNOWFX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      SNOWFX_TEST_TMP="${CMAKE_BINARY_DIR}/test_tmp/${area}")
    add_dependencies(${exe} snowfx_snow snowfx)
    file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test_tmp/${area})
    gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${area})
  endif()
  if(EXISTS ${dir}/extra.cmake)
    include(${dir}/extra.cmake)
  endif()
endforeach()

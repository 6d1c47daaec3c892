# Reliability tests (issue 27): helpers they run against the built snowfx.
# A broken plugin (NULL functions; its constructor leaves a marker file) in a
# plugin folder of its own, as snowfx_nullfn.so.
add_library(snowfx_test_nullfn MODULE ${CMAKE_CURRENT_LIST_DIR}/test_plugin.c)
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/test_plugin.c PROPERTIES LANGUAGE C)
target_include_directories(snowfx_test_nullfn PRIVATE ${CMAKE_SOURCE_DIR}/plugin/include)
set_target_properties(snowfx_test_nullfn PROPERTIES PREFIX "" OUTPUT_NAME "snowfx_nullfn"
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_plugins C_VISIBILITY_PRESET hidden)
# The injected full disk (LD_PRELOAD) where no tmpfs can be mounted.
add_library(snowfx_enospc_shim MODULE ${CMAKE_CURRENT_LIST_DIR}/enospc_shim.c)
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/enospc_shim.c PROPERTIES LANGUAGE C)
target_link_libraries(snowfx_enospc_shim PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(snowfx_enospc_shim PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_plugins)
if(SNOWFX_SANITIZE)  # a preloaded library must not carry ASan's runtime (it must come first)
  target_compile_options(snowfx_enospc_shim PRIVATE -fno-sanitize=all)
  target_link_options(snowfx_enospc_shim PRIVATE -fno-sanitize=all)
endif()
add_dependencies(test_reliability snowfx_test_nullfn snowfx_enospc_shim)
target_compile_definitions(test_reliability PRIVATE
  SNOWFX_TEST_NULLFN="$<TARGET_FILE:snowfx_test_nullfn>"
  SNOWFX_ENOSPC_SHIM="$<TARGET_FILE:snowfx_enospc_shim>"
  SNOWFX_SANITIZED=$<BOOL:${SNOWFX_SANITIZE}>)

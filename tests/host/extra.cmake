# A plugin that counts the host's calls (one trip per generator).
add_library(snowfx_test_counting MODULE ${CMAKE_CURRENT_LIST_DIR}/counting_plugin.c)
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/counting_plugin.c PROPERTIES LANGUAGE C)
target_include_directories(snowfx_test_counting PRIVATE ${CMAKE_SOURCE_DIR}/plugin/include)
set_target_properties(snowfx_test_counting PROPERTIES PREFIX "" OUTPUT_NAME "snowfx_counting"
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_plugins C_VISIBILITY_PRESET hidden)
add_dependencies(test_host snowfx_test_counting)
target_compile_definitions(test_host PRIVATE SNOWFX_TEST_COUNTING="$<TARGET_FILE:snowfx_test_counting>")

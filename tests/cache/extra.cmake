# test_cache opens the plugin with dlopen (the real output_hash).
target_link_libraries(${exe} PRIVATE ${CMAKE_DL_LIBS})

target_link_libraries(test_plugin_mold PRIVATE TBB::tbb)

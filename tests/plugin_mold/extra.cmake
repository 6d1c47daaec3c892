target_link_libraries(test_plugin_mold PRIVATE TBB::tbb OpenVDB::openvdb)
# test_mold_vdb.cpp reads the written file with OpenVDB: default visibility, as in plugin/src/mold.
set_target_properties(test_plugin_mold PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF)

snowfx_plugin_area(grains DEPS abi core mold LIBS OpenVDB::openvdb)

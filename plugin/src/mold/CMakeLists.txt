snowfx_plugin_area(mold DEPS abi core cover LIBS OpenVDB::openvdb)

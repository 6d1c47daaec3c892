snowfx_plugin_area(mold DEPS abi core cover LIBS OpenVDB::openvdb)
# OpenVDB's headers break under -fvisibility=hidden (openvdb::initialize()
# crashes in RegisterGrid when the caller's OpenVDB instantiations are
# hidden). Default visibility here is safe: the module links with
# --exclude-libs,ALL, so nothing from this archive is exported anyway.
set_target_properties(snowfx_plugin_mold PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF)

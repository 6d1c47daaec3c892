snowfx_plugin_area(grains DEPS abi core cover mold LIBS OpenVDB::openvdb)
# OpenVDB's headers break under -fvisibility=hidden (openvdb::initialize()
# crashes); see mold/CMakeLists.txt. The module's --exclude-libs,ALL keeps
# these symbols out of its dynamic table anyway.
set_target_properties(snowfx_plugin_grains PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF)

# OpenVDB's inline statics (Tree::treeType()'s once flags and type names) are
# GNU-unique symbols: instantiated in our static library and exported by the
# executable, they interpose libopenvdb's own and openvdb::initialize()
# crashes. Keep the archives' symbols local, as the plugin module does.
target_link_options(${exe} PRIVATE -Wl,--exclude-libs,ALL)

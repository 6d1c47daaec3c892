snowfx_plugin_area(cover DEPS abi core)

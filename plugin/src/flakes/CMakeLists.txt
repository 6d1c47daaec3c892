snowfx_plugin_area(flakes DEPS abi core)

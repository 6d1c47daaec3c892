snowfx_plugin_area(accumulation DEPS abi core flakes)

snowfx_plugin_area(snowfall DEPS abi core flakes)

snowfx_plugin_area(abi DEPS core)

snowfx_plugin_area(core LIBS embree)

snowfx_area(render DEPS scene color media LIBS embree PkgConfig::OIIO)

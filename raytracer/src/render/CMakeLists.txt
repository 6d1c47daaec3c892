snowfx_area(render DEPS scene color LIBS embree PkgConfig::OIIO)

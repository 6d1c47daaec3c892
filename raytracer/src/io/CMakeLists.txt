snowfx_area(io LIBS PkgConfig::OIIO PNG::PNG)

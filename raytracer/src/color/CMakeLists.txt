snowfx_area(color LIBS PkgConfig::OCIO PkgConfig::OIIO)

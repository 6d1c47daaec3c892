snowfx_area(stats LIBS PkgConfig::OIIO nlohmann_json::nlohmann_json)

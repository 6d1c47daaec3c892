snowfx_area(stats DEPS io LIBS PkgConfig::OIIO nlohmann_json::nlohmann_json)

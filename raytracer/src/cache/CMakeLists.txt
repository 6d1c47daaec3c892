snowfx_area(cache DEPS scene LIBS nlohmann_json::nlohmann_json)

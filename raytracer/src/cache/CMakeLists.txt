snowfx_area(cache DEPS scene io LIBS nlohmann_json::nlohmann_json)

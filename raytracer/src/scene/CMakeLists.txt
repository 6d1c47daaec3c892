snowfx_area(scene LIBS nlohmann_json::nlohmann_json)

snowfx_area(scene DEPS io LIBS nlohmann_json::nlohmann_json)

// The dragon of scenes/dragon.json as the plugin's tests build it: the
// Stanford scan (assets/, fetched by scripts/fetch-assets.sh), scaled and
// placed as the scene does, finished as target 2.
#pragma once

#include "ascii_ply.h"
#include "cover_scenes.h"

#include <filesystem>
#include <string>

namespace snowfx::test {

// False with `why` set when the scan is missing or unreadable.
inline bool scene_dragon(plugin::InputMesh& out, std::string& why) {
    const std::string path = std::string(SNOWFX_ASSETS_DIR) + "/stanford-dragon/dragon_vrip.ply";
    if (!std::filesystem::exists(path)) return why = path + " is missing: run scripts/fetch-assets.sh", false;
    plugin::InputMesh m;
    if (!read_ascii_ply(path, m, why)) return false;
    for (auto& p : m.positions) p = p * 10.0f + glm::vec3(0.06f, -0.52f, 0.04f);
    out = finish(std::move(m), "dragon", 2);
    return true;
}

}  // namespace snowfx::test

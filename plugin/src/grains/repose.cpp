// Repose presets (see repose.h). The cohesions come from the calibration
// survey in docs/grains.md ("Repose presets"), interpolated for each angle.
#include "grains/repose.h"

#include "abi/generator.h"

namespace snowfx::plugin::grains {

const std::vector<ReposePreset>& repose_presets() {
    static const std::vector<ReposePreset> presets = {
        {"coarse", 39.0f, 0.7f, 0.6f, 0.1f, 0.015f},
        {"granular", 42.0f, 0.7f, 0.6f, 0.1f, 0.02f},
        {"fine", 48.5f, 0.7f, 0.6f, 0.1f, 0.04f},
    };
    return presets;
}

const ReposePreset& repose_preset(const std::string& name) {
    std::string names;
    for (auto& p : repose_presets()) {
        if (p.name == name) return p;
        names += (names.empty() ? "" : ", ") + p.name;
    }
    throw plugin::InvalidArgument("repose: expected custom, " + names + "; got '" + name + "'");
}

void apply(const ReposePreset& preset, SolverSettings& s) {
    s.static_friction = preset.static_friction;
    s.kinetic_friction = preset.kinetic_friction;
    s.rolling_resistance = preset.rolling_resistance;
    s.cohesion = preset.cohesion;
}

}  // namespace snowfx::plugin::grains

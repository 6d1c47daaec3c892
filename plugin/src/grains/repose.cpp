// Repose presets (see repose.h). The cohesions come from the calibration
// survey in docs/grains.md ("Repose presets"), interpolated for each angle.
#include "grains/repose.h"

#include "abi/generator.h"
#include "snowfx/common/snow_types.h"

namespace snowfx::plugin::grains {
namespace {

// The angle of the shared snow-type table (snowfx/common/snow_types.h).
float repose_deg(const char* snow_type) { return float(common::find_snow_type(snow_type)->repose_deg); }

}  // namespace

const std::vector<ReposePreset>& repose_presets() {
    static const std::vector<ReposePreset> presets = {
        {"coarse", repose_deg("coarse"), 0.7f, 0.6f, 0.1f, 0.015f},
        {"granular", repose_deg("granular"), 0.7f, 0.6f, 0.1f, 0.02f},
        {"fine", repose_deg("fine"), 0.7f, 0.6f, 0.1f, 0.04f},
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

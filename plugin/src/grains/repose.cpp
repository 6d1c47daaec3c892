// Repose presets (see repose.h).
//
// Calibration survey (bench_plugin_grains_pile, seeds 100-105, 1000 grains
// of 1 cm, μs 0.7, μk 0.6, μr 0.1, 8 Gauss–Seidel iterations, stacking 0.3;
// mean ± SE over seeds; 0.01 and 0.02 over seeds 100-103):
//   cohesion  0         0.01      0.02      0.03      0.04      0.06      0.1
//   angle     39.0±4.5  33.3±4.2  42.4±4.2  50.0±1.0  48.1±0.5  48.3±4.6  29.5±2.6
// Below 0.03 the pour builds towers under the hopper in some seeds (peaks of
// 0.4-0.74 m where a 42° cone of these grains is about 0.2 m high), so those
// angles scatter by seed; above 0.04 cohesion sticks grains where they land
// (arches and caves, which the flank fit reads as flat). The presets take
// the cohesion interpolated for their angle: coarse 0.015, granular 0.02,
// fine 0.04; test_repose.cpp checks coarse and fine on fresh seeds 11-15
// (coarse 42.7±3.6, fine 51.6±3.0; 37.8±2.1 and 45.2±2.1 before a change
// of rounding only: the piles are chaotic, so the scatter is real). "fluffy" (50°) is not
// offered: no cohesion holds it reliably. The Jacobi solver's calibration
// (0.08, 0.1, 0.2) gave 21° for "fine" under Gauss–Seidel: cohesion pulls
// are no longer averaged over a grain's contacts.
#include "grains/repose.h"

#include "abi/generator.h"

namespace snowfx::grains {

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

}  // namespace snowfx::grains

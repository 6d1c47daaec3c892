// Repose presets (see repose.h).
//
// Calibration survey (bench_plugin_grains_pile, seeds 100-103, 1000 grains
// of 1 cm, μs 0.7, μk 0.6, μr 0.1, 4 iterations; mean ± SE over seeds):
//   cohesion  0         0.05      0.07      0.1       0.15      0.2       0.4
//   angle     27.5±1.8  32.5±1.5  36.9±1.8  41.9±1.6  44.8±2.6  45.6±2.1  39.3±2.1
// (0 at μk = μs = 0.7; 0.05, 0.1, 0.2 and 0.4 over three seeds), and a
// first run of test_repose.cpp on seeds 1-4: cohesion 0.08 38.9±1.4,
// 0.2 51.0±0.7. So cohesion 0.2 stands at 48.7±1.4 over those seven seeds:
// its piles are lumpy and scatter more from seed to seed than three seeds
// show. Other knobs do worse: μs 1.0 (μk 0.6) with cohesion 0.1, 0.2, 0.3:
// 41.2±2.2, 46.3±2.4, 40.4±5.9 (30° or 50° by seed); cohesion 0.2 with
// μr 0.2: 38.8±3.6; with 8 iterations: 36.8±4.8. Above 0.2 cohesion sticks
// grains where they land and the flank angle stops following it, so
// "fluffy" (50°, range 48-53) is not offered: "fine" (48.5°, range 47-52) is
// the steepest the solver's piles hold reliably. The presets take the
// cohesion interpolated for their angle; test_repose.cpp checks coarse and
// fine on fresh seeds.
#include "grains/repose.h"

#include "abi/generator.h"

namespace snowfx::grains {

const std::vector<ReposePreset>& repose_presets() {
    static const std::vector<ReposePreset> presets = {
        {"coarse", 39.0f, 0.7f, 0.6f, 0.1f, 0.08f},
        {"granular", 42.0f, 0.7f, 0.6f, 0.1f, 0.1f},
        {"fine", 48.5f, 0.7f, 0.6f, 0.1f, 0.2f},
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

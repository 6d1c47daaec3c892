// Repose presets: grain settings whose poured pile stands at the angle of
// repose of a kind of dry snow (snow-physics.md: coarse 39°, granular 42°,
// fine 48.5°; fluffy 50° is beyond what the solver's piles hold, see
// repose.cpp).
//
// Friction alone cannot get there: the pile angle follows tan θ = μ only up
// to μ ≈ 0.4 and then saturates near 30° (grains resting on one contact roll
// off, pbd_solver.h), and raising the rolling resistance instead builds
// towers of balanced grains under the pour rather than steeper flanks.
// Snow's steep piles come from its grains sticking (irregular, sintering
// crystals), which the solver's cohesion stands for: the presets keep the
// friction (μs 0.7, μk 0.6, μr 0.1) and set the cohesion (0.08-0.2). The table is
// measured, not derived: piles of 1000 grains poured on a point
// (tests/plugin_grains/grain_scenes.h pour_pile; survey command in
// bench/bench_plugin_grains_pile.cpp), flank angle per pile = mean over 8
// azimuthal sectors; tests/plugin_grains/test_repose.cpp checks it.
#pragma once

#include "grains/pbd_solver.h"

#include <string>
#include <vector>

namespace snowfx::grains {

struct ReposePreset {
    std::string name;     // the parameter's value
    float angle_deg;      // target pile angle (snow-physics.md mean)
    float static_friction, kinetic_friction, rolling_resistance, cohesion;
};

// All presets, from the shallowest to the steepest.
const std::vector<ReposePreset>& repose_presets();

// The preset called `name`; throws plugin::InvalidArgument naming the
// parameter "repose" and the valid names otherwise.
const ReposePreset& repose_preset(const std::string& name);

// Writes the preset's friction and cohesion into `s`.
void apply(const ReposePreset& preset, SolverSettings& s);

}  // namespace snowfx::grains

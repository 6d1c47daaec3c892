// Repose presets: grain settings whose poured pile stands at the angle of
// repose of a kind of dry snow (snow-physics.md: coarse 39°, granular 42°,
// fine 48.5°; fluffy 50° is beyond what the solver's piles hold, see
// repose.cpp).
//
// Friction alone (μs 0.7) pours piles of 39±4.5° whose scatter comes from
// towers of balanced grains under the pour, and raising the rolling
// resistance builds more of them. Snow's steep piles come from its grains
// sticking (irregular, sintering crystals), which the solver's cohesion
// stands for: the presets keep the friction (μs 0.7, μk 0.6, μr 0.1) and
// set a small cohesion (0.015-0.04). The table is measured, not derived:
// piles of 1000 grains poured on a point (tests/plugin_grains/grain_scenes.h
// pour_pile; survey command in bench/bench_plugin_grains_pile.cpp), flank
// angle per pile = mean over 8 azimuthal sectors; repose.cpp has the survey
// and tests/plugin_grains/test_repose.cpp checks it.
#pragma once

#include "grains/pbd_solver.h"

#include <string>
#include <vector>

namespace snowfx::grains {

// The generator's default preset.
constexpr const char* kDefaultRepose = "granular";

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

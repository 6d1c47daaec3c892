// Repose presets: grain settings whose poured pile stands at the angle of
// repose of a kind of dry snow (the angles: snowfx/common/snow_types.h; every
// type but fluffy, whose angle is beyond what the solver's piles hold).
//
// Friction alone pours piles whose scatter comes from towers of balanced
// grains under the pour. Snow's steep piles come from its grains sticking
// (irregular, sintering crystals), which the solver's cohesion stands for:
// the presets keep the friction (μs 0.7, μk 0.6, μr 0.1) and set a small
// cohesion. The values are measured, not derived: the survey that chose
// them (bench/bench_plugin_grains_pile.cpp) is in docs/grains.md, and
// tests/plugin_grains/test_repose.cpp checks them on fresh seeds. Packed
// piles of these grains hold much steeper slopes than a pour builds; the
// solver's slope limit (pbd_slope_limit.cpp, off by default: it makes a
// 30° layer creep) erodes them to the angle.
#pragma once

#include "grains/pbd_solver.h"

#include <string>
#include <vector>

namespace snowfx::plugin::grains {

// The generator's default preset.
constexpr const char* kDefaultRepose = "granular";

struct ReposePreset {
    std::string name;     // the parameter's value
    float angle_deg;      // target pile angle (snowfx/common/snow_types.h)
    float static_friction, kinetic_friction, rolling_resistance, cohesion;
};

// All presets, from the shallowest to the steepest.
const std::vector<ReposePreset>& repose_presets();

// The preset called `name`; throws plugin::InvalidArgument naming the
// parameter "repose" and the valid names otherwise.
const ReposePreset& repose_preset(const std::string& name);

// Writes the preset's friction and cohesion into `s`.
void apply(const ReposePreset& preset, SolverSettings& s);

}  // namespace snowfx::plugin::grains

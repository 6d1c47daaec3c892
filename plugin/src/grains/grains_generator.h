// The "grains" generator (documented in grains_generator.cpp). It registers
// itself; the factory is public so tests can reach it from the static library.
#pragma once

#include "abi/generator.h"
#include "grains/pbd_solver.h"

namespace snowfx::plugin::grains {

plugin::Generator make_grains_generator();

// The solver settings of the generator at its defaults (its parameter
// table's defaults are read from here, the default repose preset applied):
// what tests mean by "default settings".
SolverSettings default_settings();

// The generator's time step at its defaults: 20 substeps of a 24 fps frame.
constexpr float kDefaultDt = 1.0f / 480;

}  // namespace snowfx::plugin::grains

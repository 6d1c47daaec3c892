// The "grains" generator (documented in grains_generator.cpp). It registers
// itself; the factory is public so tests can reach it from the static library.
#pragma once

#include "abi/generator.h"

namespace snowfx::grains {
plugin::Generator make_grains_generator();
}

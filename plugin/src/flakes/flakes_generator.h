// The "flakes" generator (documented in flakes_generator.cpp). It registers
// itself; tests and benchmarks that link the static library call
// make_flakes() directly (which also pulls the registration in).
#pragma once

#include "abi/generator.h"

namespace snowfx::plugin::flakes {
Generator make_flakes();
}

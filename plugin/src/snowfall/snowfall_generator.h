// The "snowfall" generator (documented in snowfall_generator.cpp). It
// registers itself; tests and benchmarks that link the static library call
// make_snowfall() directly (which also pulls the registration in).
#pragma once

#include "abi/generator.h"

namespace snowfx::plugin::snowfall {
Generator make_snowfall();
}

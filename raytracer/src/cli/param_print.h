// Prints a parameter table (name, type, default, range, unit, doc) as text.
#pragma once

#include "scene/param_table.h"

#include <cstdio>

namespace snowfx::cli {

void print_param_table(FILE* out, const ParamTable& table);

}  // namespace snowfx::cli

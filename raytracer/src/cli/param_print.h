// Prints a parameter table (name, type, default, range, unit, doc) as text
// (`snowfx schema`, `snowfx generators`) or as a Markdown table (their
// --markdown pages: docs/parameters/*.md are generated from these tables).
#pragma once

#include "scene/param_table.h"

#include <cstdio>
#include <string>

namespace snowfx::cli {

void print_param_table(FILE* out, const ParamTable& table);

// One Markdown table, a row per parameter; '|' in a cell is escaped.
void print_param_markdown(FILE* out, const ParamTable& table);

// The comment that opens every generated page: the command that made it and
// how to rewrite it (the test docs.parameters_current compares the two).
std::string generated_page_note(const std::string& command);

}  // namespace snowfx::cli

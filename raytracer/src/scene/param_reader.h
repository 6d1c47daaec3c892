// The one validator every typed parameter goes through: material, light and
// primitive parameters and the plugin's generator schema (converted to a
// ParamTable by the host) are all read from scene JSON by read_params().
#pragma once

#include "scene/json_reader.h"
#include "scene/param_table.h"

#include <string>

namespace snowfx {

// Reads every spec of `table` from the object `r` (marking the keys known;
// call r.finish() afterwards to reject unknown keys). Missing values take the
// spec's default, or fail when the spec is required. Path and image
// texture values are resolved against `base_dir`.
ParamSet read_params(ObjectReader& r, const ParamTable& table, const std::string& base_dir);

// The ParamSet of a table's defaults only (what read_params gives for {}).
ParamSet default_params(const ParamTable& table);

std::string param_type_name(ParamType t);
// "0.5", "[1, 1, 1]", "\"sRGB\"" ...
std::string default_text(const ParamSpec& spec);
std::string range_text(const ParamSpec& spec);  // "[0, 1]", ">= 0", "" when unbounded

// Resolves a relative path against a folder ("" = current directory).
std::string resolve_path(const std::string& base_dir, const std::string& path);

}  // namespace snowfx

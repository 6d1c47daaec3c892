// Command-line overrides of scene values: -D path=value. The path is
// JSON-pointer-like ("render/spp" or "/objects/0/transform/scale"); the
// value is parsed as JSON, falling back to a plain string ("-D
// render/output=out/x_####.exr"). Overrides are applied to the parsed JSON
// before validation, so an override is checked exactly like the file.
#pragma once

#include "scene/json_reader.h"

#include <string>
#include <vector>

namespace snowfx {

struct Override {
    std::string path;  // normalised: leading '/'
    json value;
    std::string text;  // as given, for messages
};

// Parses "path=value". Throws InputError when there is no '=' or no path.
Override parse_override(const std::string& arg);

// Sets each value in order; objects gain a key when it is missing, arrays
// take an index up to their size (or "-") to append. Every parent must exist.
// Throws InputError naming the override.
void apply_overrides(json& doc, const std::vector<Override>& overrides);

}  // namespace snowfx

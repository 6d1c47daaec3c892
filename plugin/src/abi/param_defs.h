// Builders for parameter-table rows (generator.h ParamDef), shared by every
// generator so a table reads as one line per parameter.
#pragma once

#include "abi/generator.h"

namespace snowfx::plugin {

// A BOOL/INT/FLOAT parameter with its inclusive range.
inline ParamDef number_param(const char* name, snowfx_param_type type, double def, double lo, double hi,
                             const char* unit, const char* doc) {
    ParamDef d;
    d.name = name;
    d.type = type;
    d.default_number[0] = def;
    d.min_value = lo;
    d.max_value = hi;
    d.unit = unit;
    d.doc = doc;
    return d;
}

inline ParamDef vec3_param(const char* name, glm::dvec3 def, const char* unit, const char* doc) {
    ParamDef d;
    d.name = name;
    d.type = SNOWFX_PARAM_VEC3;
    d.default_number[0] = def.x;
    d.default_number[1] = def.y;
    d.default_number[2] = def.z;
    d.unit = unit;
    d.doc = doc;
    return d;
}

// An ENUM parameter: `values` is "a|b|c".
inline ParamDef enum_param(const char* name, const char* def, const char* values, const char* doc) {
    ParamDef d;
    d.name = name;
    d.type = SNOWFX_PARAM_ENUM;
    d.default_string = def;
    d.enum_values = values;
    d.doc = doc;
    return d;
}

// A STRING parameter (free text, e.g. the name of an input mesh).
inline ParamDef string_param(const char* name, const char* def, const char* doc) {
    ParamDef d;
    d.name = name;
    d.type = SNOWFX_PARAM_STRING;
    d.default_string = def;
    d.doc = doc;
    return d;
}

}  // namespace snowfx::plugin

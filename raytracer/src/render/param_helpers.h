// Small builders for ParamSpec tables, so each material/light file lists its
// parameters in a few readable lines.
#pragma once

#include "scene/param_table.h"

#include <string>

namespace snowfx::render {

inline ParamSpec param_float(const std::string& name, double def, double lo, double hi, const std::string& unit,
                             const std::string& doc) {
    ParamSpec s;
    s.name = name;
    s.type = ParamType::Float;
    s.default_number[0] = def;
    s.min_value = lo;
    s.max_value = hi;
    s.unit = unit;
    s.doc = doc;
    return s;
}

inline ParamSpec param_vec(const std::string& name, ParamType type, glm::dvec3 def, double lo, double hi,
                           const std::string& unit, const std::string& doc) {
    ParamSpec s;
    s.name = name;
    s.type = type;
    s.default_number[0] = def.x;
    s.default_number[1] = def.y;
    s.default_number[2] = def.z;
    s.min_value = lo;
    s.max_value = hi;
    s.unit = unit;
    s.doc = doc;
    return s;
}

inline ParamSpec param_string(const std::string& name, ParamType type, const std::string& def,
                              const std::string& doc, bool required = false) {
    ParamSpec s;
    s.name = name;
    s.type = type;
    s.default_string = def;
    s.doc = doc;
    s.required = required;
    return s;
}

inline ParamSpec param_bool(const std::string& name, bool def, const std::string& doc) {
    ParamSpec s;
    s.name = name;
    s.type = ParamType::Bool;
    s.default_number[0] = def ? 1 : 0;
    s.doc = doc;
    return s;
}

}  // namespace snowfx::render

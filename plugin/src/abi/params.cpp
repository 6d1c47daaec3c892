// Params: validation of the host's parameter values against a generator's
// table. Every message names the parameter and says what was expected.
#include "abi/generator.h"

#include <cmath>
#include <sstream>

namespace snowfx::plugin {
namespace {

const char* type_name(snowfx_param_type t) {
    switch (t) {
        case SNOWFX_PARAM_BOOL: return "bool";
        case SNOWFX_PARAM_INT: return "int";
        case SNOWFX_PARAM_FLOAT: return "float";
        case SNOWFX_PARAM_VEC3: return "vec3";
        case SNOWFX_PARAM_ENUM: return "enum";
        case SNOWFX_PARAM_STRING: return "string";
    }
    return "unknown type";
}

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

bool enum_contains(const std::string& choices, const std::string& v) {
    size_t start = 0;
    while (start <= choices.size()) {
        size_t bar = choices.find('|', start);
        if (bar == std::string::npos) bar = choices.size();
        if (choices.compare(start, bar - start, v) == 0 && bar - start == v.size()) return true;
        start = bar + 1;
    }
    return false;
}

// Which host types a parameter of type `want` accepts (numbers are lenient
// between int and float, since JSON hosts do not distinguish them).
bool type_compatible(snowfx_param_type want, snowfx_param_type got) {
    if (want == got) return true;
    if (want == SNOWFX_PARAM_FLOAT && got == SNOWFX_PARAM_INT) return true;
    if (want == SNOWFX_PARAM_INT && got == SNOWFX_PARAM_FLOAT) return true;
    if (want == SNOWFX_PARAM_ENUM && got == SNOWFX_PARAM_STRING) return true;
    if (want == SNOWFX_PARAM_STRING && got == SNOWFX_PARAM_ENUM) return true;
    return false;
}

Params::Value default_value(const ParamDef& d) {
    Params::Value v{d.type, {d.default_number[0], d.default_number[1], d.default_number[2]}, d.default_string};
    return v;
}

Params::Value checked_value(const ParamDef& d, const snowfx_param_value& in) {
    const std::string& n = d.name;
    if (!type_compatible(d.type, in.type))
        throw InvalidArgument(n + ": expected " + type_name(d.type) + ", got " + type_name(in.type));
    Params::Value v{d.type, {0, 0, 0}, ""};
    if (d.type == SNOWFX_PARAM_ENUM || d.type == SNOWFX_PARAM_STRING) {
        if (!in.string) throw InvalidArgument(n + ": expected a string, got NULL");
        v.string = in.string;
        if (d.type == SNOWFX_PARAM_ENUM && !enum_contains(d.enum_values, v.string))
            throw InvalidArgument(n + ": expected one of " + d.enum_values + ", got '" + v.string + "'");
        return v;
    }
    const int comps = d.type == SNOWFX_PARAM_VEC3 ? 3 : 1;
    for (int i = 0; i < comps; ++i) {
        double x = in.number[i];
        if (!std::isfinite(x)) throw InvalidArgument(n + ": expected a finite number, got " + fmt(x));
        if (d.type == SNOWFX_PARAM_BOOL && x != 0 && x != 1)
            throw InvalidArgument(n + ": expected a bool (0 or 1), got " + fmt(x));
        if (d.type == SNOWFX_PARAM_INT && x != std::floor(x))
            throw InvalidArgument(n + ": expected an integer, got " + fmt(x));
        if (x < d.min_value || x > d.max_value)
            throw InvalidArgument(n + ": expected a value in [" + fmt(d.min_value) + ", " + fmt(d.max_value) +
                                  "], got " + fmt(x));
        v.number[i] = x;
    }
    return v;
}

}  // namespace

Params Params::from_input(const std::vector<ParamDef>& table, const snowfx_generate_input& in) {
    if (in.param_count > 0 && !in.params) throw InvalidArgument("params: param_count > 0 but params is NULL");
    std::vector<bool> given(table.size(), false);
    Params p;
    for (const auto& d : table) p.values_.emplace_back(d.name, default_value(d));
    for (uint32_t i = 0; i < in.param_count; ++i) {
        const snowfx_param_value& pv = in.params[i];
        if (!pv.name) throw InvalidArgument("params[" + std::to_string(i) + "]: name is NULL");
        size_t k = 0;
        while (k < table.size() && table[k].name != pv.name) ++k;
        if (k == table.size()) {
            std::string known;
            for (const auto& d : table) known += (known.empty() ? "" : ", ") + d.name;
            throw InvalidArgument(std::string(pv.name) + ": unknown parameter (known: " + known + ")");
        }
        if (given[k]) throw InvalidArgument(std::string(pv.name) + ": given twice");
        given[k] = true;
        p.values_[k].second = checked_value(table[k], pv);
    }
    return p;
}

const Params::Value& Params::find(const std::string& name, snowfx_param_type type) const {
    for (const auto& [n, v] : values_)
        if (n == name) {
            bool ok = v.type == type || ((type == SNOWFX_PARAM_STRING) && v.type == SNOWFX_PARAM_ENUM);
            if (!ok)
                throw std::logic_error("parameter '" + name + "' read as " + type_name(type) + " but declared " +
                                       type_name(v.type));
            return v;
        }
    throw std::logic_error("parameter '" + name + "' is not in the generator's table");
}

bool Params::get_bool(const std::string& name) const { return find(name, SNOWFX_PARAM_BOOL).number[0] != 0; }
int64_t Params::get_int(const std::string& name) const {
    return static_cast<int64_t>(find(name, SNOWFX_PARAM_INT).number[0]);
}
double Params::get_float(const std::string& name) const { return find(name, SNOWFX_PARAM_FLOAT).number[0]; }
glm::dvec3 Params::get_vec3(const std::string& name) const {
    const auto& v = find(name, SNOWFX_PARAM_VEC3);
    return {v.number[0], v.number[1], v.number[2]};
}
const std::string& Params::get_string(const std::string& name) const {
    return find(name, SNOWFX_PARAM_STRING).string;
}

}  // namespace snowfx::plugin

#include "scene/param_reader.h"

#include "io/input_file.h"

#include <filesystem>
#include <stdexcept>

namespace snowfx {

// ---- ParamSet getters: a wrong name or type is a programming error ---------

namespace {
template <typename T>
const T& get_as(const std::map<std::string, ParamSet::Value>& values, const std::string& name, const char* type) {
    auto it = values.find(name);
    if (it == values.end()) throw std::logic_error("ParamSet: no parameter \"" + name + "\"");
    if (auto* v = std::get_if<T>(&it->second)) return *v;
    throw std::logic_error("ParamSet: parameter \"" + name + "\" is not " + type);
}
}  // namespace

bool ParamSet::get_bool(const std::string& name) const { return get_as<bool>(values_, name, "a bool"); }
int64_t ParamSet::get_int(const std::string& name) const { return get_as<int64_t>(values_, name, "an int"); }
double ParamSet::get_float(const std::string& name) const {
    auto it = values_.find(name);
    if (it != values_.end())
        if (auto* i = std::get_if<int64_t>(&it->second)) return double(*i);
    return get_as<double>(values_, name, "a float");
}
glm::dvec3 ParamSet::get_vec3(const std::string& name) const { return get_as<glm::dvec3>(values_, name, "a vec3"); }
const std::string& ParamSet::get_string(const std::string& name) const {
    return get_as<std::string>(values_, name, "a string");
}
const TextureDesc& ParamSet::get_texture(const std::string& name) const {
    return get_as<TextureDesc>(values_, name, "a texture");
}

// ---- validation ---------------------------------------------------------------

std::string resolve_path(const std::string& base_dir, const std::string& path) {
    if (path.empty() || base_dir.empty() || std::filesystem::path(path).is_absolute()) return path;
    return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

std::string param_type_name(ParamType t) {
    switch (t) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Float: return "float";
    case ParamType::Vec3: return "vec3";
    case ParamType::Color: return "color";
    case ParamType::Enum: return "enum";
    case ParamType::String: return "string";
    case ParamType::Path: return "path";
    case ParamType::Texture: return "texture";
    }
    return "?";
}

std::string range_text(const ParamSpec& s) {
    bool lo = s.min_value > -1e299, hi = s.max_value < 1e299;
    if (s.type == ParamType::Bool) return "";
    if (s.type == ParamType::Enum) {
        std::string r;
        for (size_t i = 0; i < s.enum_values.size(); ++i) r += (i ? "|" : "") + s.enum_values[i];
        return r;
    }
    if (lo && hi) return "[" + format_number(s.min_value) + ", " + format_number(s.max_value) + "]";
    if (lo) return ">= " + format_number(s.min_value);
    if (hi) return "<= " + format_number(s.max_value);
    return "";
}

std::string default_text(const ParamSpec& s) {
    if (s.required) return "(required)";
    const double* d = s.default_number;
    switch (s.type) {
    case ParamType::Bool: return d[0] != 0 ? "true" : "false";
    case ParamType::Int:
    case ParamType::Float: return format_number(d[0]);
    case ParamType::Vec3:
    case ParamType::Color:
    case ParamType::Texture:
        if (s.type == ParamType::Texture && d[0] == d[1] && d[1] == d[2]) return format_number(d[0]);
        return "[" + format_number(d[0]) + ", " + format_number(d[1]) + ", " + format_number(d[2]) + "]";
    default: return "\"" + s.default_string + "\"";
    }
}

namespace {

ParamSet::Value default_value(const ParamSpec& s) {
    const double* d = s.default_number;
    switch (s.type) {
    case ParamType::Bool: return d[0] != 0;
    case ParamType::Int: return int64_t(d[0]);
    case ParamType::Float: return d[0];
    case ParamType::Vec3:
    case ParamType::Color: return glm::dvec3(d[0], d[1], d[2]);
    case ParamType::Texture: {
        TextureDesc t;
        t.value = glm::dvec3(d[0], d[1], d[2]);
        return t;
    }
    default: return s.default_string;
    }
}

std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s;
}

// An input file named by the scene: it must exist and be a regular file now,
// not when the first frame needs it (a missing texture would fail every
// frame after the scene loaded; /dev/zero or a FIFO would hang the reader).
void check_input_file(const JsonSource& src, const std::string& json_path, const std::string& file, const char* what) {
    const std::string kind = io::file_kind(file);
    if (kind == "missing") src.fail(json_path, std::string("no such ") + what + ": " + file);
    if (!kind.empty()) src.fail(json_path, std::string("expected a regular ") + what + ", got " + kind + ": " + file);
}

TextureDesc read_texture(const JsonSource& src, const json& j, const std::string& path, const ParamSpec& s,
                         const std::string& base_dir) {
    TextureDesc t;
    if (j.is_number()) {
        t.value = glm::dvec3(json_number(src, j, path, s.min_value, s.max_value));
        return t;
    }
    if (j.is_array()) {
        t.value = json_vec3(src, j, path, s.min_value, s.max_value);
        return t;
    }
    if (!j.is_object())
        src.fail(path, "expected a texture (a number, [r, g, b], {\"image\": ...}, {\"noise\": {...}} or "
                       "{\"attribute\": ...}), got " + describe_json(j));
    ObjectReader r(src, j, path);
    if (int(r.has("image")) + int(r.has("noise")) + int(r.has("attribute")) != 1)
        src.fail(path, "expected a texture object with exactly one of \"image\", \"noise\" or \"attribute\"");
    if (r.has("image")) {
        t.kind = "image";
        t.path = resolve_path(base_dir, r.string("image", ""));
        if (t.path.empty()) src.fail(r.path_of("image"), "expected a file name, got an empty string");
        check_input_file(src, r.path_of("image"), t.path, "image");
        t.colorspace = r.string("colorspace", t.colorspace);
    } else if (r.has("attribute")) {
        // Per-vertex mesh attribute; "fallback" (default: the parameter's default)
        // is used on meshes that lack it.
        t.kind = "attribute";
        t.attribute = r.string("attribute", "");
        if (t.attribute.empty()) src.fail(r.path_of("attribute"), "expected an attribute name, got an empty string");
        t.value = glm::dvec3(s.default_number[0], s.default_number[1], s.default_number[2]);
        if (const json* f = r.child("fallback")) {
            const std::string fp = r.path_of("fallback");
            t.value = f->is_number() ? glm::dvec3(json_number(src, *f, fp, s.min_value, s.max_value))
                                     : json_vec3(src, *f, fp, s.min_value, s.max_value);
        }
    } else {
        t.kind = "noise";
        ObjectReader n(src, *r.child("noise"), r.path_of("noise"));
        t.color_a = n.vec3("color_a", t.color_a);
        t.color_b = n.vec3("color_b", t.color_b);
        for (auto key : {"color_a", "color_b"}) {
            if (n.has(key)) json_vec3(src, *n.child(key), n.path_of(key), s.min_value, s.max_value);
        }
        t.frequency = n.number("frequency", t.frequency, 1e-9, 1e9);
        t.octaves = int(n.integer("octaves", t.octaves, 1, 16));
        t.seed = uint64_t(n.integer("seed", 0, 0, INT64_MAX));
        n.finish();
    }
    r.finish();
    return t;
}

}  // namespace

ParamSet default_params(const ParamTable& table) {
    ParamSet p;
    for (auto& s : table) p.set(s.name, default_value(s));
    return p;
}

ParamSet read_params(ObjectReader& r, const ParamTable& table, const std::string& base_dir) {
    ParamSet p;
    const JsonSource& src = r.source();
    for (const ParamSpec& s : table) {
        std::string path = r.path_of(s.name);
        const json* j = r.child(s.name);
        if (!j) {
            if (s.required)
                src.fail(path, "required value missing (expected " + param_type_name(s.type) + ")");
            p.set(s.name, default_value(s));
            continue;
        }
        p.explicit_names.push_back(s.name);
        switch (s.type) {
        case ParamType::Bool:
            if (!j->is_boolean()) src.fail(path, "expected true or false, got " + describe_json(*j));
            p.set(s.name, j->get<bool>());
            break;
        case ParamType::Int: {
            double lo = std::max(s.min_value, -9e18), hi = std::min(s.max_value, 9e18);
            p.set(s.name, json_integer(src, *j, path, int64_t(lo), int64_t(hi)));
            break;
        }
        case ParamType::Float: p.set(s.name, json_number(src, *j, path, s.min_value, s.max_value)); break;
        case ParamType::Vec3:
        case ParamType::Color: p.set(s.name, json_vec3(src, *j, path, s.min_value, s.max_value)); break;
        case ParamType::Enum: {
            std::string v = j->is_string() ? j->get<std::string>() : std::string();
            bool ok = false;
            for (auto& e : s.enum_values) ok = ok || (j->is_string() && e == v);
            if (!ok)
                src.fail(path, "expected one of " + join(s.enum_values) + ", got " +
                                   (j->is_string() ? "\"" + v + "\"" : describe_json(*j)));
            p.set(s.name, v);
            break;
        }
        case ParamType::String:
        case ParamType::Path: {
            if (!j->is_string()) src.fail(path, "expected a string, got " + describe_json(*j));
            std::string v = j->get<std::string>();
            if (s.type == ParamType::Path) {  // an input file (outputs are String parameters)
                v = resolve_path(base_dir, v);
                check_input_file(src, path, v, "file");
            }
            p.set(s.name, v);
            break;
        }
        case ParamType::Texture: p.set(s.name, read_texture(src, *j, path, s, base_dir)); break;
        }
    }
    return p;
}

}  // namespace snowfx

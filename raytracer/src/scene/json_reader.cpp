#include "scene/json_reader.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace snowfx {

namespace {

std::string escape_pointer(const std::string& key) {
    std::string out;
    for (char c : key) {
        if (c == '~') out += "~0";
        else if (c == '/') out += "~1";
        else out += c;
    }
    return out;
}

}  // namespace

std::string join_path(const std::string& parent, const std::string& key) {
    return parent + "/" + escape_pointer(key);
}
std::string join_path(const std::string& parent, size_t index) {
    return parent + "/" + std::to_string(index);
}

namespace {

// Builds the document from nlohmann's SAX events, so that a duplicate key is
// seen (nlohmann would silently keep the last one) and an error knows its
// JSON path. Linear in the text: nlohmann's callback parser rescans an
// object's members each time one of them ends (quadratic: a scene with
// 200k materials took minutes).
struct StrictDomBuilder {
    json root;
    std::vector<json*> open;          // containers being filled, innermost last
    std::vector<std::string> keys;    // per open container: its current key (objects)
    json* slot = nullptr;             // where an object's next value goes
    std::string duplicate, error;     // set when the parse stops
    bool overflow = false;

    std::string path() const {
        std::string p;
        for (size_t i = 0; i < open.size(); ++i)
            p += open[i]->is_array() ? join_path("", open[i]->size()) : join_path("", keys[i]);
        return p.empty() ? "/" : p;
    }
    json* put(json&& v) {
        if (open.empty()) {
            root = std::move(v);
            return &root;
        }
        json& top = *open.back();
        if (top.is_array()) {
            top.push_back(std::move(v));
            return &top.back();  // stays valid: nothing is appended to `top` until this value is closed
        }
        *slot = std::move(v);
        return slot;
    }
    bool null() { return put(nullptr), true; }
    bool boolean(bool v) { return put(v), true; }
    bool number_integer(json::number_integer_t v) { return put(v), true; }
    bool number_unsigned(json::number_unsigned_t v) { return put(v), true; }
    bool number_float(json::number_float_t v, const json::string_t&) { return put(v), true; }
    bool string(json::string_t& v) { return put(std::move(v)), true; }
    bool binary(json::binary_t& v) { return put(json::binary(std::move(v))), true; }
    bool start_object(size_t) {
        open.push_back(put(json::object()));
        keys.emplace_back();
        return true;
    }
    bool key(json::string_t& k) {
        json& obj = *open.back();
        keys.back() = k;
        if (obj.contains(k)) {
            duplicate = path();
            return false;
        }
        slot = &obj[k];
        return true;
    }
    bool end_object() { return open.pop_back(), keys.pop_back(), true; }
    bool start_array(size_t) {
        open.push_back(put(json::array()));
        keys.emplace_back();
        return true;
    }
    bool end_array() { return open.pop_back(), keys.pop_back(), true; }
    bool parse_error(size_t, const std::string& token, const nlohmann::detail::exception& e) {
        overflow = e.id == 406;  // out_of_range: "number overflow parsing '1e400'"
        error = overflow ? token : e.what();
        return false;
    }
};

}  // namespace

json parse_json_strict(const std::string& text, const std::string& file) {
    StrictDomBuilder b;
    if (json::sax_parse(text, &b)) return std::move(b.root);
    if (!b.duplicate.empty()) throw InputError(file + ": " + b.duplicate + ": duplicate key");
    if (b.overflow)
        throw InputError(file + ": " + b.path() + ": the number " + b.error +
                         " is out of range (expected a finite number, at most 1.7e308 in magnitude)");
    std::string what = b.error;
    const auto p = what.find("] ");
    if (p != std::string::npos) what = what.substr(p + 2);
    throw InputError(file + ": invalid JSON: " + what);
}

std::string format_number(double v) {
    if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) {
        return std::to_string(static_cast<long long>(v));
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

std::string describe_json(const json& j) {
    switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return j.get<bool>() ? "true" : "false";
    case json::value_t::string: return "a string";
    case json::value_t::object: return "an object";
    case json::value_t::array:
        return j.size() == 1 ? "an array of 1 element" : "an array of " + std::to_string(j.size()) + " elements";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "the number " + format_number(j.get<double>());
    default: return "an unsupported value";
    }
}

void JsonSource::fail(const std::string& path, const std::string& message) const {
    throw InputError(file + ": " + (path.empty() ? "/" : path) + ": " + message);
}

namespace {
std::string range_text(double lo, double hi, bool integer) {
    std::string kind = integer ? "an integer" : "a number";
    bool has_lo = lo > -1e299, has_hi = hi < 1e299;
    if (has_lo && has_hi) return kind + " in [" + format_number(lo) + ", " + format_number(hi) + "]";
    if (has_lo) return kind + " >= " + format_number(lo);
    if (has_hi) return kind + " <= " + format_number(hi);
    return kind;
}
}  // namespace

double json_number(const JsonSource& src, const json& j, const std::string& path, double lo, double hi) {
    if (!j.is_number()) src.fail(path, "expected " + range_text(lo, hi, false) + ", got " + describe_json(j));
    double v = j.get<double>();
    if (!(v >= lo && v <= hi)) {
        // Past an unprinted bound (|bound| >= 1e299) the short text ("a number >= 0") would not say why.
        const bool hidden = (v > hi && hi >= 1e299) || (v < lo && lo <= -1e299);
        const std::string want = hidden ? "a number in [" + format_number(lo) + ", " + format_number(hi) + "]"
                                        : range_text(lo, hi, false);
        src.fail(path, "expected " + want + ", got " + format_number(v));
    }
    return v;
}

int64_t json_integer(const JsonSource& src, const json& j, const std::string& path, int64_t lo, int64_t hi) {
    std::string want = range_text(double(lo), double(hi), true);
    if (!j.is_number()) src.fail(path, "expected " + want + ", got " + describe_json(j));
    if (!j.is_number_integer()) {
        double d = j.get<double>();
        if (d != std::floor(d) || std::fabs(d) > 9e15) src.fail(path, "expected " + want + ", got " + format_number(d));
        int64_t v = static_cast<int64_t>(d);
        if (v < lo || v > hi) src.fail(path, "expected " + want + ", got " + format_number(d));
        return v;
    }
    if (j.is_number_unsigned() && j.get<uint64_t>() > uint64_t(INT64_MAX))
        src.fail(path, "expected " + want + ", got " + j.dump());
    int64_t v = j.get<int64_t>();
    if (v < lo || v > hi) src.fail(path, "expected " + want + ", got " + std::to_string(v));
    return v;
}

glm::dvec3 json_vec3(const JsonSource& src, const json& j, const std::string& path, double lo, double hi) {
    if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
        src.fail(path, "expected an array of 3 numbers, got " + describe_json(j));
    glm::dvec3 v;
    for (int i = 0; i < 3; ++i) v[i] = json_number(src, j[size_t(i)], join_path(path, size_t(i)), lo, hi);
    return v;
}

ObjectReader::ObjectReader(const JsonSource& src, const json& j, std::string path)
    : src_(src), j_(j), path_(std::move(path)) {
    if (!j.is_object()) src.fail(path_, "expected an object, got " + describe_json(j));
}

bool ObjectReader::has(const std::string& key) const { return j_.contains(key); }

const json* ObjectReader::get(const std::string& key) {
    known_.insert(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
}

const json* ObjectReader::child(const std::string& key) { return get(key); }

std::vector<std::string> ObjectReader::keys() const {
    std::vector<std::string> k;
    for (auto it = j_.begin(); it != j_.end(); ++it) k.push_back(it.key());
    return k;
}

bool ObjectReader::boolean(const std::string& key, bool def) {
    const json* v = get(key);
    if (!v) return def;
    if (!v->is_boolean()) src_.fail(path_of(key), "expected true or false, got " + describe_json(*v));
    return v->get<bool>();
}

int64_t ObjectReader::integer(const std::string& key, int64_t def, int64_t lo, int64_t hi) {
    const json* v = get(key);
    return v ? json_integer(src_, *v, path_of(key), lo, hi) : def;
}

double ObjectReader::number(const std::string& key, double def, double lo, double hi) {
    const json* v = get(key);
    return v ? json_number(src_, *v, path_of(key), lo, hi) : def;
}

std::string ObjectReader::string(const std::string& key, const std::string& def) {
    const json* v = get(key);
    if (!v) return def;
    if (!v->is_string()) src_.fail(path_of(key), "expected a string, got " + describe_json(*v));
    return v->get<std::string>();
}

std::string ObjectReader::required_string(const std::string& key) {
    if (!has(key)) src_.fail(path_of(key), "required value missing (expected a string)");
    return string(key, "");
}

static std::string join_names(const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s;
}

std::string ObjectReader::choice(const std::string& key, const std::string& def,
                                 const std::vector<std::string>& values) {
    const json* v = get(key);
    if (!v) return def;
    if (!v->is_string())
        src_.fail(path_of(key), "expected one of " + join_names(values) + ", got " + describe_json(*v));
    std::string s = v->get<std::string>();
    for (auto& c : values) if (c == s) return s;
    src_.fail(path_of(key), "expected one of " + join_names(values) + ", got \"" + s + "\"");
}

glm::dvec3 ObjectReader::vec3(const std::string& key, glm::dvec3 def) {
    const json* v = get(key);
    return v ? json_vec3(src_, *v, path_of(key)) : def;
}

std::vector<std::string> ObjectReader::strings(const std::string& key) {
    const json* v = get(key);
    std::vector<std::string> out;
    if (!v) return out;
    if (v->is_string()) return {v->get<std::string>()};
    if (!v->is_array()) src_.fail(path_of(key), "expected a string or an array of strings, got " + describe_json(*v));
    for (size_t i = 0; i < v->size(); ++i) {
        if (!(*v)[i].is_string())
            src_.fail(join_path(path_of(key), i), "expected a string, got " + describe_json((*v)[i]));
        out.push_back((*v)[i].get<std::string>());
    }
    return out;
}

void ObjectReader::finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
        if (!known_.count(it.key())) {
            std::vector<std::string> names(known_.begin(), known_.end());
            src_.fail(path_of(it.key()), "unknown key (expected one of: " + join_names(names) + ")");
        }
    }
}

}  // namespace snowfx

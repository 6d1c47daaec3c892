// Strict reading of JSON scene data: parse with duplicate-key detection and
// line/column errors, and an ObjectReader that checks types and ranges and
// rejects keys nobody asked for. Every error names the file and JSON path.
#pragma once

#include "scene/errors.h"

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

namespace snowfx {

using json = nlohmann::json;

// Parses `text`; `file` names it in errors ("x.json:3:14: ..."). Duplicate
// keys are errors (nlohmann would silently keep the last one).
json parse_json_strict(const std::string& text, const std::string& file);

// "a string", "an array of 2 elements", "the number 3" ... for messages.
std::string describe_json(const json& j);
std::string join_path(const std::string& parent, const std::string& key);
std::string join_path(const std::string& parent, size_t index);

// Where values come from, for messages: "FILE: PATH: message".
struct JsonSource {
    std::string file;
    [[noreturn]] void fail(const std::string& path, const std::string& message) const;
};

class ObjectReader {
public:
    // Fails unless `j` is an object.
    ObjectReader(const JsonSource& src, const json& j, std::string path);

    bool has(const std::string& key) const;
    const std::string& path() const { return path_; }
    std::string path_of(const std::string& key) const { return join_path(path_, key); }
    const JsonSource& source() const { return src_; }

    // Each getter marks the key as known; absent keys give the default
    // (or fail when `required`).
    bool boolean(const std::string& key, bool def);
    int64_t integer(const std::string& key, int64_t def, int64_t lo, int64_t hi);
    double number(const std::string& key, double def, double lo, double hi);
    std::string string(const std::string& key, const std::string& def);
    std::string required_string(const std::string& key);
    std::string choice(const std::string& key, const std::string& def, const std::vector<std::string>& values);
    glm::dvec3 vec3(const std::string& key, glm::dvec3 def);
    std::vector<std::string> strings(const std::string& key);
    // Marks the key known and returns it (nullptr when absent).
    const json* child(const std::string& key);
    // Marks keys that someone else validates (e.g. a parameter table).
    void accept(const std::string& key) { known_.insert(key); }
    std::vector<std::string> keys() const;

    // Fails on the first key never asked for, listing the known ones.
    void finish() const;

private:
    const json* get(const std::string& key);
    const JsonSource& src_;
    const json& j_;
    std::string path_;
    std::set<std::string> known_;
};

// Element readers usable on any value (arrays of vec3, etc.).
double json_number(const JsonSource& src, const json& j, const std::string& path, double lo, double hi);
int64_t json_integer(const JsonSource& src, const json& j, const std::string& path, int64_t lo, int64_t hi);
glm::dvec3 json_vec3(const JsonSource& src, const json& j, const std::string& path, double lo = -1e300,
                     double hi = 1e300);
std::string format_number(double v);

}  // namespace snowfx

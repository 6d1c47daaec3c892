#include "scene/overrides.h"

#include <charconv>

namespace snowfx {

Override parse_override(const std::string& arg) {
    auto eq = arg.find('=');
    if (eq == std::string::npos || eq == 0)
        throw InputError("-D " + arg + ": expected path=value (e.g. -D render/spp=64)");
    Override o;
    o.text = arg;
    o.path = arg.substr(0, eq);
    if (o.path[0] != '/') o.path = "/" + o.path;
    std::string value = arg.substr(eq + 1);
    try {
        o.value = json::parse(value);
    } catch (const json::parse_error&) {
        o.value = value;  // not JSON: a plain string
    } catch (const json::out_of_range& e) {  // "1e400": a number, but no double holds it
        const std::string what = e.what();       // "... number overflow parsing '1e400'"
        const size_t q = what.find('\'');
        const std::string number = q == std::string::npos ? value : what.substr(q + 1, what.rfind('\'') - q - 1);
        throw InputError("-D " + arg + ": the number " + number +
                         " is out of range (expected a finite number, at most 1.7e308 in magnitude)");
    }
    return o;
}

namespace {

std::vector<std::string> split_pointer(const std::string& path) {
    std::vector<std::string> parts;
    size_t i = 1;
    while (i <= path.size()) {
        size_t j = path.find('/', i);
        if (j == std::string::npos) j = path.size();
        std::string raw = path.substr(i, j - i), key;
        for (size_t k = 0; k < raw.size(); ++k) {
            if (raw[k] == '~' && k + 1 < raw.size() && (raw[k + 1] == '0' || raw[k + 1] == '1')) {
                key += raw[k + 1] == '0' ? '~' : '/';
                ++k;
            } else {
                key += raw[k];
            }
        }
        parts.push_back(key);
        i = j + 1;
    }
    return parts;
}

bool parse_index(const std::string& s, size_t& out) {
    if (s.empty()) return false;
    auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

void apply_overrides(json& doc, const std::vector<Override>& overrides) {
    for (const Override& o : overrides) {
        auto fail = [&](const std::string& what) { throw InputError("-D " + o.text + ": " + what); };
        std::vector<std::string> parts = split_pointer(o.path);
        if (parts.empty() || (parts.size() == 1 && parts[0].empty())) fail("empty path");
        json* node = &doc;
        std::string walked;
        for (size_t p = 0; p < parts.size(); ++p) {
            const std::string& key = parts[p];
            bool last = p + 1 == parts.size();
            if (node->is_object()) {
                if (last) {
                    (*node)[key] = o.value;
                    break;
                }
                auto it = node->find(key);
                if (it == node->end()) fail(join_path(walked, key) + " does not exist");
                node = &*it;
            } else if (node->is_array()) {
                size_t index = 0;
                bool append = key == "-";
                if (!append && !parse_index(key, index))
                    fail((walked.empty() ? "/" : walked) + " is an array: \"" + key + "\" is not an index");
                if (last && (append || index == node->size())) {
                    node->push_back(o.value);
                    break;
                }
                if (append || index >= node->size())
                    fail(join_path(walked, key) + " does not exist (the array has " + std::to_string(node->size()) +
                         " elements)");
                if (last) {
                    (*node)[index] = o.value;
                    break;
                }
                node = &(*node)[index];
            } else {
                fail((walked.empty() ? "/" : walked) + " is " + describe_json(*node) + ", not an object or array");
            }
            walked = join_path(walked, key);
        }
    }
}

}  // namespace snowfx

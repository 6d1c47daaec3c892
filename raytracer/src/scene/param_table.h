// Typed parameter tables: one description (name, type, default, range, doc)
// drives parsing, validation, --help and docs. Used for material, light and
// texture types here, and filled from the plugin's published schema for
// generators, so every parameter in a scene file is checked the same way.
#pragma once

#include "snowfx/common/param_rows.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace snowfx {

// Texture: a number, an [r,g,b] colour, or an object
//   {"image": "file.exr", "colorspace": "sRGB"}, {"noise": {...}} or
//   {"attribute": "color", "fallback": 0.8} (see TextureDesc).
// Path: an input file (must exist and be a regular file when the scene loads);
// an output path is a String.
enum class ParamType { Bool, Int, Float, Vec3, Color, Enum, String, Path, Texture };

struct TextureDesc {
    std::string kind = "constant";   // constant | image | noise | attribute
    glm::dvec3 value{0.8};           // constant colour; attribute: used where the mesh lacks it
    std::string path;                // image: resolved against the scene folder
    std::string colorspace = "sRGB"; // image: OCIO colour space of the file
    // noise (the seed's Perlin colour): lerp(color_a, color_b, fbm(p * frequency))
    glm::dvec3 color_a{0.25, 0.22, 0.2}, color_b{0.45, 0.42, 0.38};
    double frequency = 1.0;
    int octaves = 4;
    uint64_t seed = 0;
    // attribute: per-vertex mesh attribute interpolated over the hit triangle
    // (1 component -> grey, 3 -> RGB; meshes without it, with another component
    // count, or non-mesh hits give `value`).
    std::string attribute;
};

struct ParamSpec {
    std::string name;
    ParamType type = ParamType::Float;
    double default_number[3] = {0, 0, 0};
    std::string default_string;
    double min_value = -1e300;  // inclusive, each component
    double max_value = 1e300;
    std::vector<std::string> enum_values;
    std::string unit;
    std::string doc;
    bool required = false;
};

using ParamTable = std::vector<ParamSpec>;

}  // namespace snowfx

namespace snowfx::common {
template <>
struct ParamRowTypes<ParamSpec> {
    using Type = ParamType;
    static constexpr Type Bool = ParamType::Bool, Float = ParamType::Float, Vec3 = ParamType::Vec3,
                          Enum = ParamType::Enum;
};
}  // namespace snowfx::common

namespace snowfx {

// The row builders of the tables: ParamRow::real("ior", 1.5, 1, 3, "", "..."),
// ParamRow::bounded_vec3(...) (snowfx/common/param_rows.h).
using ParamRow = common::ParamRows<ParamSpec>;

// A validated set of values: every spec in its table has a value (given or default).
class ParamSet {
public:
    using Value = std::variant<bool, int64_t, double, glm::dvec3, std::string, TextureDesc>;

    void set(const std::string& name, Value v) { values_[name] = std::move(v); }
    bool has(const std::string& name) const { return values_.count(name) != 0; }
    bool get_bool(const std::string& name) const;
    int64_t get_int(const std::string& name) const;
    double get_float(const std::string& name) const;
    glm::dvec3 get_vec3(const std::string& name) const;  // Vec3 and Color
    const std::string& get_string(const std::string& name) const;  // Enum, String, Path
    const TextureDesc& get_texture(const std::string& name) const;
    const std::map<std::string, Value>& values() const { return values_; }
    // Names given explicitly in the scene (not defaulted), for caching/hashing.
    std::vector<std::string> explicit_names;

private:
    std::map<std::string, Value> values_;
};

}  // namespace snowfx

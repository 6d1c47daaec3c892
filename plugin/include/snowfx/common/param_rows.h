// Builders for parameter-table rows, one set for both sides.
//
// The plugin describes a generator parameter as a ParamDef (abi/generator.h),
// the renderer a material, light or primitive parameter as a ParamSpec
// (scene/param_table.h). Both rows hold the same description (name, type,
// default, inclusive range, unit, doc); the builders below fill one in a single
// readable line, so a table is one line per parameter. They are templates over
// the row type, so this header knows neither side: each side names its row's
// types once by specialising ParamRowTypes next to its row struct, and calls
// the builders through `ParamRow::number(...)`, `ParamRow::choice(...)`, ....
// Header-only, no state.
#pragma once

#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace snowfx::common {

// What a row type calls its parameter types. A side specialises it:
//   template <> struct ParamRowTypes<MyRow> {
//       using Type = MyType;
//       static constexpr Type Bool = ..., Float = ..., Vec3 = ..., Enum = ...;
//   };
template <class Row>
struct ParamRowTypes;

// A three-component default: `{x, y, z}`, one value for all three, or any
// vector indexable by 0..2 (glm::dvec3).
struct ParamTriple {
    double v[3];
    ParamTriple(double x, double y, double z) : v{x, y, z} {}
    ParamTriple(double all) : v{all, all, all} {}  // NOLINT: implicit on purpose
    template <class V, class = std::enable_if_t<!std::is_arithmetic_v<V>>>
    ParamTriple(const V& vec) : v{double(vec[0]), double(vec[1]), double(vec[2])} {}  // NOLINT
};

// Splits "a|b|c" into {"a", "b", "c"}.
inline std::vector<std::string> split_choices(const std::string& values) {
    std::vector<std::string> out(1);
    for (char c : values) {
        if (c == '|') out.emplace_back();
        else out.back() += c;
    }
    return out;
}

template <class Row>
struct ParamRows {
    using Types = ParamRowTypes<Row>;
    using Type = typename Types::Type;

    // A scalar (bool, int or float) with its inclusive range.
    static Row number(std::string name, Type type, double def, double lo, double hi, std::string unit,
                      std::string doc) {
        Row r = named(std::move(name), type, std::move(doc));
        r.default_number[0] = def;
        r.min_value = lo;
        r.max_value = hi;
        r.unit = std::move(unit);
        return r;
    }

    // A float: number(name, Float, ...).
    static Row real(std::string name, double def, double lo, double hi, std::string unit, std::string doc) {
        return number(std::move(name), Types::Float, def, lo, hi, std::move(unit), std::move(doc));
    }

    // A bool, without a range.
    static Row flag(std::string name, bool def, std::string doc) {
        Row r = named(std::move(name), Types::Bool, std::move(doc));
        r.default_number[0] = def ? 1 : 0;
        return r;
    }

    // A three-component vector, without a range.
    static Row vec3(std::string name, ParamTriple def, std::string unit, std::string doc) {
        Row r = named(std::move(name), Types::Vec3, std::move(doc));
        set_triple(r, def);
        r.unit = std::move(unit);
        return r;
    }

    // A three-component value of `type` (a vector, or the renderer's colour or
    // texture), each component in [lo, hi].
    static Row bounded_vec3(std::string name, Type type, ParamTriple def, double lo, double hi, std::string unit,
                            std::string doc) {
        Row r = named(std::move(name), type, std::move(doc));
        set_triple(r, def);
        r.min_value = lo;
        r.max_value = hi;
        r.unit = std::move(unit);
        return r;
    }

    // One of the names in `values` ("a|b|c").
    static Row choice(std::string name, std::string def, const std::string& values, std::string doc) {
        Row r = named(std::move(name), Types::Enum, std::move(doc));
        r.default_string = std::move(def);
        if constexpr (std::is_same_v<decltype(r.enum_values), std::string>) r.enum_values = values;
        else r.enum_values = split_choices(values);
        return r;
    }

    // Free text of `type` (a string, or the renderer's path); `required`: the
    // row has no default (only rows that can say so).
    static Row text(std::string name, Type type, std::string def, std::string doc, bool required = false) {
        Row r = named(std::move(name), type, std::move(doc));
        r.default_string = std::move(def);
        if constexpr (has_required<Row>::value) r.required = required;
        else if (required) throw std::logic_error(r.name + ": this row type cannot be required");
        return r;
    }

private:
    template <class R, class = void>
    struct has_required : std::false_type {};
    template <class R>
    struct has_required<R, std::void_t<decltype(std::declval<R&>().required)>> : std::true_type {};

    static Row named(std::string name, Type type, std::string doc) {
        Row r;
        r.name = std::move(name);
        r.type = type;
        r.doc = std::move(doc);
        return r;
    }
    static void set_triple(Row& r, const ParamTriple& t) {
        for (int i = 0; i < 3; ++i) r.default_number[i] = t.v[i];
    }
};

}  // namespace snowfx::common

// The kinds of dry snow a user names (`snow_type`, the grains' `repose`
// presets) and the angle of repose each stands at.
//
// Shared by the cover and grains generators (and any tool that lists snow
// types): one table, so the two can never disagree on an angle. Header-only,
// no dependency on plugin internals. Means of the measured ranges for loose dry
// snow (docs/cover.md, after Fearing 2000); the grains' presets are calibrated
// to stand at these angles (docs/grains.md).
#pragma once

#include <sstream>
#include <string>
#include <string_view>

namespace snowfx::common {

struct SnowType {
    const char* name;   // the parameter value
    double repose_deg;  // angle of repose, degrees from horizontal
};

// From the shallowest to the steepest.
inline constexpr SnowType kSnowTypes[] = {
    {"coarse", 39.0},
    {"granular", 42.0},
    {"fine", 48.5},
    {"fluffy", 50.0},
};

// The entry called `name`, or nullptr.
constexpr const SnowType* find_snow_type(std::string_view name) {
    for (const SnowType& t : kSnowTypes)
        if (name == t.name) return &t;
    return nullptr;
}

// The types and their angles for a parameter's doc string, steepest first:
// "fluffy 50, fine 48.5, granular 42, coarse 39" (degrees). `keep` picks the
// types listed (e.g. only those a generator has presets for).
template <class Keep>
std::string snow_type_angles(Keep keep) {
    std::ostringstream s;
    const char* sep = "";
    for (auto t = std::rbegin(kSnowTypes); t != std::rend(kSnowTypes); ++t)
        if (keep(*t)) {
            s << sep << t->name << ' ' << t->repose_deg;
            sep = ", ";
        }
    return s.str();
}
inline std::string snow_type_angles() {
    return snow_type_angles([](const SnowType&) { return true; });
}

}  // namespace snowfx::common

// How settled loose snow came to rest where it lies (settle.cpp): the last
// move that brought it onto the patch it ends on. Issue 25's rule is about
// that move: snow never comes to rest on an upward-facing surface whose fall
// cone is blocked "unless it got there by falling from directly above it".
// The settler keeps this per patch under a blocked sky and hands it out per
// sample (CoveredSurface::dark_routes), so a measure can tell the allowed
// route from the others (tests/plugin_cover/blocked_sky_measure.h).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace snowfx::plugin::cover {

enum class SnowRoute : uint8_t {
    stayed,            // loose deposit that never left its patch
    fell_from_sky,     // a fall from a start with open sky straight above it (the allowed route)
    fell_from_shelter, // a fall from under a blocked sky or with the host above its start (it slid in first)
    slid,              // slid down from a steeper neighbour (routing)
    spread,            // piling: a neighbour's excess over the repose line (edge or triangle)
    excess,            // a full patch's excess above its clearance, to a neighbour with room
    count
};
constexpr size_t kSnowRoutes = size_t(SnowRoute::count);

inline const char* route_name(SnowRoute r) {
    static const char* const names[kSnowRoutes] = {"stayed", "fell from open sky", "fell from under a shelter",
                                                   "slid", "pile spread", "full-patch excess"};
    return names[size_t(r)];
}

// The settled loose snow (kg) on one sample with exposure 0, by route.
struct RoutedSnow {
    uint32_t vertex = 0;  // index within its surface
    std::array<double, kSnowRoutes> kg{};
};

}  // namespace snowfx::plugin::cover

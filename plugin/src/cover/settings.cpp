// Parameters of the cover pipeline ("cover" generator; "mold" extends them).
// cover_params() below is their one description (name, type, default, range,
// unit, doc): `snowfx generators --markdown` prints it as
// docs/parameters/generators.md#cover; docs/cover.md explains the model.
#include "cover/settings.h"
#include "abi/generator.h"
#include "snowfx/common/snow_types.h"

#include <cmath>
#include <iterator>

namespace snowfx::plugin::cover {
namespace {

constexpr auto& num = ParamRow::number;

// A direction: each component in [-1e6, 1e6], no unit.
ParamDef direction(const char* name, glm::dvec3 def, const char* doc) {
    return ParamRow::bounded_vec3(name, SNOWFX_PARAM_VEC3, def, -1e6, 1e6, "", doc);
}

glm::dvec3 unit_vector(const Params& p, const char* name, bool horizontal) {
    const glm::dvec3 given = p.get_vec3(name);
    glm::dvec3 v = given;
    if (horizontal) v.y = 0;
    double len = glm::length(v);
    if (!(len > 1e-12) || !std::isfinite(len))
        throw InvalidArgument(std::string(name) + (horizontal ? ": expected a vector with a non-zero horizontal part"
                                                              : ": expected a non-zero vector") + ", got (" +
                              std::to_string(given.x) + ", " + std::to_string(given.y) + ", " +
                              std::to_string(given.z) + ")");
    return v / len;
}

// The snow types of the shared table, steepest first (the parameter's order):
// "fluffy|fine|granular|coarse".
std::string snow_type_names() {
    std::string names;
    for (auto t = std::rbegin(common::kSnowTypes); t != std::rend(common::kSnowTypes); ++t)
        names += (names.empty() ? "" : "|") + std::string(t->name);
    return names;
}

// snow_type's doc: the presets and their angles, steepest first.
std::string snow_type_doc() {
    return "Repose angle preset: " + common::snow_type_angles() + " degrees.";
}

}  // namespace

double repose_preset(const std::string& t) {
    if (const common::SnowType* type = common::find_snow_type(t)) return type->repose_deg;
    throw InvalidArgument("snow_type: expected " + snow_type_names() + ", got '" + t + "'");
}

std::vector<ParamDef> cover_params() {
    using P = std::vector<ParamDef>;
    P t;
    t.push_back(num("depth", SNOWFX_PARAM_FLOAT, 0.1, 0, 1000, "m",
                    "Snow depth on an open surface facing the fall (flat ground for a vertical fall); "
                    "slope-normal thickness is depth*cos(tilt)."));
    t.push_back(direction("fall_direction", {0, -1, 0}, "Direction the snow falls in (normalised; must not be zero)."));
    t.push_back(num("spread", SNOWFX_PARAM_FLOAT, 5, 0, 90, "deg",
                    "Half-angle of the cone of fall directions; occluders cast a penumbra about H*tan(spread) wide."));
    t.push_back(num("rays", SNOWFX_PARAM_INT, 64, 1, 4096, "",
                    "Stratified occlusion rays per surface sample inside the fall cone."));
    t.push_back(num("sample_spacing", SNOWFX_PARAM_FLOAT, 0, 0, 1e6, "m",
                    "Longest edge of the resampled covered surface; 0 = 1/256 of the targets' bounding-box diagonal."));
    t.push_back(num("max_samples", SNOWFX_PARAM_INT, 4000000, 3, 1e9, "",
                    "Cap on the number of covered-surface vertices (the spacing grows to respect it)."));
    t.push_back(num("far_spacing", SNOWFX_PARAM_FLOAT, 0, 0, 1e6, "m",
                    "Longest edge on a target away from every other target's footprint (the ground around a "
                    "statue), reached gradually; 0 = 16 x sample_spacing; <= sample_spacing: uniform."));
    t.push_back(num("occlusion", SNOWFX_PARAM_BOOL, 1, 0, 1, "",
                    "Cast rays against every occluder (targets included): no snow where the sky is hidden."));
    t.push_back(num("mask_feather", SNOWFX_PARAM_FLOAT, 0, 0, 1e6, "m",
                    "Blur radius of the per-vertex 'mask' attribute (0 = no snow .. 1; 3 components: black = no snow)."));
    t.push_back(num("stability", SNOWFX_PARAM_BOOL, 1, 0, 1, "",
                    "Angle-of-repose step: snow on faces steeper than repose slides down and falls onto what "
                    "lies below (mass reported as mass_retained_kg + mass_landed_kg + mass_left_kg)."));
    t.push_back(ParamRow::choice("snow_type", "fluffy", snow_type_names(), snow_type_doc()));
    t.push_back(num("repose_angle", SNOWFX_PARAM_FLOAT, 0, 0, 90, "deg", "Overrides the snow_type preset when > 0."));
    t.push_back(num("dusting", SNOWFX_PARAM_FLOAT, 0.1, 0, 1, "",
                    "Fraction of the deposit kept on faces steeper than the repose angle."));
    t.push_back(num("wind_bias", SNOWFX_PARAM_FLOAT, 0, 0, 1, "",
                    "Wind drift strength: windward faces and exposed ground get less, leeward and sheltered more "
                    "(mass conserved); 0 = no wind."));
    t.push_back(direction("wind_direction", {1, 0, 0}, "Direction the wind blows toward (horizontal part used)."));
    t.push_back(num("wind_fetch", SNOWFX_PARAM_FLOAT, 0, 0, 1e6, "m",
                    "Distance upwind within which an obstacle shelters the snow; 0 = 10*depth."));
    t.push_back(num("density", SNOWFX_PARAM_FLOAT, 100, 1, 917, "kg/m^3",
                    "Snow density, for the reported snow_mass_kg and swe_mm (fresh snow 50-150)."));
    t.push_back(num("top_smoothing", SNOWFX_PARAM_FLOAT, 0.5, 0, 4, "",
                    "Smoothing length of the snow's top as a fraction of depth: relief finer than the snow "
                    "is bridged (mass conserved); 0 = the top follows every detail of the host."));
    t.push_back(num("patch_thickness", SNOWFX_PARAM_FLOAT, 0.01, 0, 1000, "m",
                    "Layers thinner than this (too thin to hide the host) gather into patches this thick "
                    "(at most depth/2; mass conserved); 0 = keep thin layers as they are."));
    return t;
}

CoverSettings cover_settings(const Params& p, uint64_t seed) {
    CoverSettings s;
    s.depth = p.get_float("depth");
    s.fall_direction = unit_vector(p, "fall_direction", false);
    s.spread_deg = p.get_float("spread");
    s.rays = static_cast<int>(p.get_int("rays"));
    s.sample_spacing = p.get_float("sample_spacing");
    s.far_spacing = p.get_float("far_spacing");
    s.max_samples = p.get_int("max_samples");
    s.occlusion = p.get_bool("occlusion");
    s.mask_feather = p.get_float("mask_feather");
    s.stability = p.get_bool("stability");
    s.repose_deg = repose_preset(p.get_string("snow_type"));
    if (p.get_float("repose_angle") > 0) s.repose_deg = p.get_float("repose_angle");
    s.dusting = p.get_float("dusting");
    s.wind_bias = p.get_float("wind_bias");
    if (s.wind_bias > 0) s.wind_direction = unit_vector(p, "wind_direction", true);
    s.wind_fetch = p.get_float("wind_fetch");
    s.density = p.get_float("density");
    s.cohesion = p.get_float("top_smoothing");
    s.patch_thickness = p.get_float("patch_thickness");
    s.seed = seed;
    return s;
}

}  // namespace snowfx::plugin::cover

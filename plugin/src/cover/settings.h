// Settings of the cover pipeline (deployment, occlusion, depth model,
// stability), their published parameter table and their validation.
// Shared by the "cover" generator and by mold/ (which extends the table).
#pragma once

#include "abi/generator.h"

namespace snowfx::plugin::cover {

// Stability keeps the full deposit on faces up to repose_deg minus this and
// tapers it to the dusting at repose_deg (stability.cpp).
inline constexpr double kReposeTaperDeg = 5.0;

struct CoverSettings {
    double depth = 0.1;                    // h0: depth on an open surface facing the fall (m)
    glm::dvec3 fall_direction{0, -1, 0};   // unit, the direction snow falls in
    double spread_deg = 5;                 // half-angle of the fall cone
    int rays = 64;                         // occlusion rays per sample
    double sample_spacing = 0;             // max edge of the covered surface; 0 = auto
    double far_spacing = 0;                // max edge far from the other targets; 0 = auto (16 x spacing)
    int64_t max_samples = 4000000;         // cap on covered-surface vertices
    bool occlusion = true;
    double mask_feather = 0;               // m
    bool stability = true;
    double repose_deg = 50;                // resolved from snow_type / repose_angle
    double dusting = 0.1;                  // fraction of the deposit kept on faces steeper than repose
    glm::dvec3 wind_direction{1, 0, 0};    // unit, horizontal
    double wind_bias = 0;                  // 0 = no wind
    double wind_fetch = 0;                 // shelter distance (m); 0 = auto
    double density = 100;                  // kg/m^3
    double cohesion = 0.5;                 // smoothing length of the snow top, as a fraction of depth; 0 = off
    double patch_thickness = 0.01;         // m: thinner layers gather into patches this thick; 0 = off
    uint64_t seed = 0;
};

// Repose angle (degrees) of a snow type preset: fluffy, fine, granular, coarse.
double repose_preset(const std::string& snow_type);

// The parameter table of the cover pipeline (documented in settings.cpp).
std::vector<ParamDef> cover_params();

// Reads and checks the settings; throws InvalidArgument naming the parameter.
CoverSettings cover_settings(const Params& p, uint64_t seed);

}  // namespace snowfx::plugin::cover

// The air velocity the falling snow follows: a constant wind plus gusts.
//
// Gusts are fBm Perlin noise advected with the mean wind, so a gust front
// travels downwind; they modulate the along-wind speed by +-gust and add a
// crosswind component of half that size. Wind off gives still air.
#pragma once

#include "accumulation/noise.h"

#include <glm/glm.hpp>
#include <cstdint>

namespace snowfx::accumulation {

struct WindSettings {
    bool enabled = false;
    glm::dvec2 direction{1.0, 0.0};  // x-z, normalised by the field
    double speed = 2.0;              // m/s
    double gust = 0.3;               // relative gust amplitude, 0 = steady
    double gust_scale = 4.0;         // m, size of a gust
    double gust_period = 3.0;        // s, how fast gusts change shape
};

class WindField {
public:
    WindField(const WindSettings& settings, uint64_t seed);
    glm::vec3 velocity(float x, float y, float z, float t) const;
    bool enabled() const { return enabled_; }
    glm::vec2 mean() const { return enabled_ ? dir_ * speed_ : glm::vec2(0.0f); }
private:
    bool enabled_;
    glm::vec2 dir_;
    float speed_, gust_, inv_scale_, inv_period_;
    PerlinNoise noise_;
};

}  // namespace snowfx::accumulation

// The air velocity the falling snow follows: a constant wind plus gusts.
//
// Gusts are fBm Perlin noise advected with the mean wind, so a gust front
// travels downwind; they modulate the along-wind speed by +-gust and add a
// crosswind component of half that size. Wind off gives still air.
#pragma once

#include "snowfx/common/perlin.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::accumulation {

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
    bool gusty() const { return enabled_ && gust_ > 0; }
    float gust_scale() const { return 1.0f / inv_scale_; }
    glm::vec2 mean() const { return enabled_ ? dir_ * speed_ : glm::vec2(0.0f); }
private:
    bool enabled_;
    glm::vec2 dir_;
    float speed_, gust_, inv_scale_, inv_period_;
    common::Perlin<float> noise_;
};

// The wind of one instant sampled on a regular lattice over a box and
// interpolated trilinearly: gusts are smooth at the gust scale, so a lattice
// at a quarter of it replaces several noise evaluations per particle by one
// cheap lookup. Points outside the box take the value at the nearest face.
class WindLattice {
public:
    WindLattice(const WindField& wind, float t, glm::vec3 lo, glm::vec3 hi);
    glm::vec3 at(glm::vec3 p) const;
private:
    bool gusty_;
    glm::vec2 mean_;
    glm::vec3 lo_, inv_h_;
    int nx_ = 0, ny_ = 0, nz_ = 0;
    std::vector<glm::vec2> v_;  // x-z velocity per node
};

}  // namespace snowfx::plugin::accumulation

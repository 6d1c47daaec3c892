// A host with a concave corner, in any frame, for the seeding tests
// (test_seed_hold.cpp, test_grain_count.cpp): the frames with up along each
// axis at the origin and 1e4 m away, the corner's host distance, and the
// layer of snow over it.
#pragma once

#include "grains/host_collision.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace snowfx::plugin::grains::corner_host {

// A frame: up, one horizontal axis e ("across", the way the faces tilt), w,
// and the corner's position.
struct Frame {
    glm::vec3 up, e, w, at;
};

// Up along x, y and z, each at the origin and 1e4 m out along x, y and -z.
inline std::vector<Frame> corner_frames() {
    std::vector<Frame> out;
    const glm::vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    for (const glm::vec3 at : {glm::vec3(0.0f), glm::vec3(1e4f, 0, 0), glm::vec3(0, 1e4f, 0), glm::vec3(0, 0, -1e4f)}) {
        out.push_back({x, y, z, at});
        out.push_back({y, x, -z, at});
        out.push_back({z, x, y, at});
    }
    return out;
}

// The host: the floor h < 0 (h along up) for s < 0 (s along e), and for
// s > 0 a face rising at `wall` (rad) from the corner at s = 0 (a concave
// corner); with only_wall, the face's plane alone (one tilted face).
// Distances exact for the half-spaces.
struct Corner final : HostSdf {
    Frame f;
    glm::vec3 n;  // the face's outward normal
    bool only_wall;
    Corner(const Frame& fr, float wall, bool only = false)
        : f(fr), n(std::cos(wall) * fr.up - std::sin(wall) * fr.e), only_wall(only) {}
    float distance(const glm::vec3& p) const override {
        const glm::vec3 q = p - f.at;
        const float face = glm::dot(n, q);
        return only_wall ? face : std::min(glm::dot(f.up, q), face);
    }
    glm::vec3 normal(const glm::vec3& p) const override {
        const glm::vec3 q = p - f.at;
        if (only_wall || glm::dot(n, q) < glm::dot(f.up, q)) return n;
        return f.up;
    }
};

// The snow: within `depth` of the host, |s|, |w| < half. A lower bound of
// the distance (the max of the half-spaces'), enough for sphere tracing.
struct Layer final : HostSdf {
    const Corner& host;
    float depth, half;
    Layer(const Corner& h, float depth_m, float half_m) : host(h), depth(depth_m), half(half_m) {}
    float distance(const glm::vec3& p) const override {
        const float hd = host.distance(p);
        const glm::vec3 q = p - host.f.at;
        return std::max({-hd, hd - depth, std::abs(glm::dot(host.f.e, q)) - half,
                         std::abs(glm::dot(host.f.w, q)) - half});
    }
    glm::vec3 normal(const glm::vec3&) const override { return glm::vec3(0.0f); }
};

}  // namespace snowfx::plugin::grains::corner_host

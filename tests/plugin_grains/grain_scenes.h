// Test helpers: small grain scenes (a poured pile) and their measurements.
#pragma once

#include "grains/host_collision.h"
#include "grains/pbd_solver.h"
#include "snowfx/common/constants.h"
#include "snowfx/common/hash.h"

#include <glm/glm.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace grains_test {

// The slab 0 < h < thickness above a plane (h along n), |u|, |z| < half: a
// tilted host of finite size with an exact distance and normal.
class SlabSdf final : public snowfx::plugin::grains::HostSdf {
public:
    SlabSdf(const glm::vec3& n, const glm::vec3& u, float thickness, float half)
        : n_(n), u_(u), t_(thickness), half_(half) {}
    float distance(const glm::vec3& p) const override {
        const float h = glm::dot(p, n_);
        return std::max({-h, h - t_, std::abs(glm::dot(p, u_)) - half_, std::abs(p.z) - half_});
    }
    glm::vec3 normal(const glm::vec3&) const override { return n_; }

private:
    glm::vec3 n_, u_;
    float t_, half_;
};


inline float unit(uint64_t h) { return snowfx::common::unit_float(snowfx::common::mix64(h)); }

// n points uniform in the cube of side `extent` centred on `offset`.
inline std::vector<glm::vec3> cloud(size_t n, float extent, uint64_t seed, glm::vec3 offset = glm::vec3(0.0f)) {
    std::vector<glm::vec3> p;
    for (size_t i = 0; i < n; ++i)
        p.push_back(offset + extent * glm::vec3(unit(seed + 3 * i), unit(seed + 3 * i + 1), unit(seed + 3 * i + 2)) -
                    0.5f * extent);
    return p;
}

// Pours `count` grains of radius r, one at a time, onto the point (0, 0) of
// the ground plane y = 0 from just above the pile's top, then lets the pile
// settle. Pouring (not collapsing a column) is how a repose angle is
// measured (docs/cover.md check 6: "deposited on a point until steady").
inline void pour_pile(snowfx::plugin::grains::GrainSolver& solver, int count, float r, float dt, float settle_s,
                      uint64_t seed = 1) {
    int poured = 0;
    float top = 0;
    for (int step = 0; poured < count; ++step) {
        // A small hopper: seven spots (a centre and a ring of six) just
        // above the pile's top; a spot emits when it is free.
        for (int spot = 0; spot < 7 && poured < count; ++spot) {
            float a = float(spot) * float(snowfx::common::kPi) / 3, ring = spot == 0 ? 0.0f : 2.3f * r;
            uint64_t key = seed * 1000003ull + uint64_t(step) * 7 + uint64_t(spot);
            glm::vec3 spout(ring * std::cos(a) + 0.3f * r * (unit(key * 3) - 0.5f), top + 4 * r,
                            ring * std::sin(a) + 0.3f * r * (unit(key * 3 + 1) - 0.5f));
            bool free = true;
            for (auto& p : solver.positions())
                if (glm::length(p - spout) < 2.2f * r) free = false;
            if (free) solver.add_grain(spout, r, glm::vec3(0, -0.5f, 0)), ++poured;
        }
        solver.substep(dt);
        if (step % 20 == 0) {
            top = 0;
            for (size_t i = 0; i < solver.size(); ++i) {  // resting grains under the hopper
                const glm::vec3 p = solver.positions()[i];
                if (std::hypot(p.x, p.z) < 4 * r && glm::length(solver.velocities()[i]) < 0.1f)
                    top = std::max(top, p.y + r);
            }
        }
    }
    for (int k = 0; k < int(settle_s / dt); ++k) solver.substep(dt);
}

struct PileAngle {
    double mean_deg = 0, stderr_deg = 0, peak = 0;
    int sectors = 0;
};

// Flank angle of a pile around the y axis: in each of `sectors` azimuthal
// sectors, the top surface (highest grain top per radial bin one diameter
// wide) is fitted by a least-squares line over the flank (where the surface
// is between 20 % and 80 % of the peak height, which leaves out the rounded
// apex and the toe). Returns the mean over sectors and its standard error.
inline PileAngle pile_angle(const std::vector<glm::vec3>& pos, float r, int sectors = 8) {
    PileAngle out;
    double peak = 0, reach = 0;
    for (auto& p : pos) peak = std::max(peak, double(p.y + r)), reach = std::max(reach, double(std::hypot(p.x, p.z)));
    out.peak = peak;
    const double bin = 2 * r;
    const int bins = int(reach / bin) + 1;
    std::vector<double> angles;
    for (int s = 0; s < sectors; ++s) {
        std::vector<double> top(size_t(bins), 0.0);
        for (auto& p : pos) {
            double a = std::atan2(double(p.z), double(p.x)) + snowfx::common::kPi;
            int sec = std::min(sectors - 1, int(a / (2 * snowfx::common::kPi) * sectors));
            if (sec != s) continue;
            int b = std::min(bins - 1, int(std::hypot(p.x, p.z) / bin));
            top[size_t(b)] = std::max(top[size_t(b)], double(p.y + r));
        }
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        int n = 0;
        for (int b = 0; b < bins; ++b) {
            double h = top[size_t(b)];
            if (h < 0.2 * peak || h > 0.8 * peak) continue;
            double x = (b + 0.5) * bin;
            sx += x, sy += h, sxx += x * x, sxy += x * h, ++n;
        }
        if (n < 3) {
            angles.push_back(0.0);  // no flank: flat
            continue;
        }
        double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
        angles.push_back(std::atan(std::max(0.0, -slope)) * 180 / snowfx::common::kPi);
    }
    double m = 0;
    for (double a : angles) m += a;
    m /= double(angles.size());
    double v = 0;
    for (double a : angles) v += (a - m) * (a - m);
    v /= double(angles.size() - 1);
    out.mean_deg = m;
    out.stderr_deg = std::sqrt(v / double(angles.size()));
    out.sectors = sectors;
    return out;
}

// An icosphere of radius R (subdivided `levels` times), outward winding.
inline void icosphere(float R, int levels, std::vector<glm::vec3>& pos, std::vector<uint32_t>& idx) {
    const float t = (1 + std::sqrt(5.0f)) / 2;
    pos = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    idx = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
           3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (auto& p : pos) p = glm::normalize(p);
    for (int l = 0; l < levels; ++l) {
        std::vector<uint32_t> next;
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            pos.push_back(glm::normalize(pos[a] + pos[b]));
            return mid[key] = uint32_t(pos.size() - 1);
        };
        for (size_t i = 0; i < idx.size(); i += 3) {
            uint32_t a = idx[i], b = idx[i + 1], c = idx[i + 2];
            uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        idx = next;
    }
    for (auto& p : pos) p *= R;
}

// Smallest centre distance over the sum of radii, minus one (negative: the
// worst overlap as a fraction of the contact distance). Brute force: small
// test scenes only.
inline double worst_overlap_fraction(const std::vector<glm::vec3>& pos, const std::vector<float>& rad) {
    double worst = 0;
    for (size_t i = 0; i < pos.size(); ++i)
        for (size_t j = i + 1; j < pos.size(); ++j) {
            double d = glm::length(pos[i] - pos[j]), rest = rad[i] + rad[j];
            worst = std::max(worst, (rest - d) / rest);
        }
    return worst;
}

// A closed box mesh of centre c and half-extents h (12 triangles, outward winding).
inline void box_mesh(const glm::vec3& c, const glm::vec3& h, std::vector<glm::vec3>& pos, std::vector<uint32_t>& idx) {
    pos.clear();
    for (int i = 0; i < 8; ++i) pos.push_back(c + h * glm::vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
    idx = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
}

}  // namespace grains_test

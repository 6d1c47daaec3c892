// Test helpers: grain piles from several initial shapes on the ground y = 0
// (a steep cone, a collapsing column, a poured stream), settled until the
// grains sleep, and the measurements the repose tests make on them: the
// flank angle (grain_scenes.h pile_angle) and the grains asleep on a slope
// steeper than a given angle.
#pragma once

#include "grain_scenes.h"
#include "grains/grain_emitter.h"
#include "grains/grain_seeding.h"
#include "snowfx/common/constants.h"

#include <glm/glm.hpp>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace grains_test {

// A solid cone standing on y = 0, apex up: base radius R, flank angle θ.
// The distance is exact inside (what seeding reads) and a bound outside.
class ConeSdf final : public snowfx::plugin::grains::HostSdf {
public:
    ConeSdf(float base_radius, float angle_rad)
        : s_(std::sin(angle_rad)), c_(std::cos(angle_rad)), h_(base_radius * std::tan(angle_rad)) {}
    float distance(const glm::vec3& p) const override {
        const float q = std::hypot(p.x, p.z);
        return std::max(q * s_ + (p.y - h_) * c_, -p.y);
    }
    glm::vec3 normal(const glm::vec3&) const override { return glm::vec3(0, 1, 0); }  // unused by seeding

private:
    float s_, c_, h_;
};

// A solid upright cylinder on y = 0 (radius R, height H).
class CylinderSdf final : public snowfx::plugin::grains::HostSdf {
public:
    CylinderSdf(float radius, float height) : r_(radius), h_(height) {}
    float distance(const glm::vec3& p) const override {
        return std::max({std::hypot(p.x, p.z) - r_, -p.y, p.y - h_});
    }
    glm::vec3 normal(const glm::vec3&) const override { return glm::vec3(0, 1, 0); }

private:
    float r_, h_;
};

// The inside of a cup: the ground y = 0 and an upright cylindrical wall of
// radius R around the y axis (a container grains settle in).
class CupSdf final : public snowfx::plugin::grains::HostSdf {
public:
    explicit CupSdf(float radius) : r_(radius) {}
    float distance(const glm::vec3& p) const override { return std::min(p.y, r_ - std::hypot(p.x, p.z)); }
    glm::vec3 normal(const glm::vec3& p) const override {
        const float q = std::hypot(p.x, p.z);
        if (p.y < r_ - q || q == 0) return glm::vec3(0, 1, 0);
        return glm::vec3(-p.x / q, 0, -p.z / q);
    }

private:
    float r_;
};

// How a pile starts.
struct PileShape {
    enum Kind { Pour, Emit, Cone, Column } kind = Pour;
    float value = 0;     // cone: flank angle (degrees); column: height / radius
    bool loose = false;  // cone, column: seeded loose (the generator's fill), not packed
    std::string name() const {
        if (kind == Pour) return "pour";
        if (kind == Emit) return "emit";
        const std::string l = loose ? "loose" : "";
        if (kind == Cone) return l + "cone" + std::to_string(int(std::lround(value)));
        return l + "column" + std::to_string(int(std::lround(value * 10)));
    }
};

// Parses "pour" (the hopper of grain_scenes.h pour_pile, just above the
// pile), "emit" (a fixed pour source, grains/grain_emitter.h), "cone68", "column10" (height / radius 1.0), "loosecone68",
// "loosecolumn10"; false otherwise.
inline bool parse_shape(std::string s, PileShape& out) {
    auto tail = [&](const char* head, float& v) {
        const size_t n = std::char_traits<char>::length(head);
        if (s.compare(0, n, head) != 0 || s.size() == n) return false;
        v = std::stof(s.substr(n));
        return true;
    };
    if (s == "pour") return out = {PileShape::Pour, 0}, true;
    if (s == "emit") return out = {PileShape::Emit, 0}, true;
    const bool loose = s.compare(0, 5, "loose") == 0;
    if (loose) s = s.substr(5);
    float v;
    if (tail("cone", v)) return out = {PileShape::Cone, v, loose}, true;
    if (tail("column", v)) return out = {PileShape::Column, v / 10, loose}, true;
    return false;
}

// The shape's solid, sized to hold about `count` grains of radius r at the
// seeding lattice's density (one grain per (2.2 r)³).
inline std::unique_ptr<snowfx::plugin::grains::HostSdf> shape_region(const PileShape& shape, int count, float r, float& extent) {
    const float cell = snowfx::plugin::grains::kSeedSpacing * r;
    const float volume = float(count) * cell * cell * cell;
    if (shape.kind == PileShape::Cone) {
        const float a = glm::radians(shape.value);
        // V = π R² (R tan θ) / 3 for the cone shrunk by r (seeding keeps
        // centres a radius inside): about one radius added back.
        const float R = std::cbrt(3 * volume / (float(snowfx::common::kPi) * std::tan(a))) + r;
        extent = std::max(R, R * std::tan(a));
        return std::make_unique<ConeSdf>(R, a);
    }
    // Column: V = π R² (a R).
    const float R = std::cbrt(volume / (float(snowfx::common::kPi) * shape.value)) + r;
    extent = std::max(R, shape.value * R) + r;
    return std::make_unique<CylinderSdf>(R, shape.value * R + r);
}

// Seeds the shape with grains of radius r as the generator seeds a mold
// (grain_seeding.h, then the overlap relaxation), all at rest: a loose fill
// (packing 0.39) that first collapses under its own weight.
inline void seed_shape(snowfx::plugin::grains::GrainSolver& solver, const PileShape& shape, int count, float r, uint64_t seed) {
    float extent = 0;
    auto region = shape_region(shape, count, r, extent);
    for (auto& g : snowfx::plugin::grains::seed_grains(*region, glm::vec3(-extent, 0, -extent),
                                               glm::vec3(extent, 2 * extent, extent), r, seed))
        solver.add_grain(glm::vec3(g), g.w);
    solver.relax_overlaps(64, 8);
}

// A packed pile of about `count` grains in the shape, at rest: grains
// settled in a cup as wide as the shape's base (1.5 s with little friction
// and no sleeping, so the fill compacts), then those whose centre lies
// outside the shape removed, as sand is carved into a cone or a tube is
// lifted off a column. Packing of the settled fill: about 0.6.
inline std::vector<glm::vec3> packed_shape(const PileShape& shape, int count, float r, uint64_t seed) {
    using namespace snowfx::plugin::grains;
    const double grain = 4.0 / 3.0 * snowfx::common::kPi * double(r) * r * r, bulk = double(count) * grain / 0.6;
    float R, H;  // base radius, height of the shape
    std::unique_ptr<HostSdf> region;
    if (shape.kind == PileShape::Cone) {
        const float a = glm::radians(shape.value);
        R = float(std::cbrt(3 * bulk / (snowfx::common::kPi * std::tan(a))));
        H = R * std::tan(a);
        region = std::make_unique<ConeSdf>(R, a);
    } else {
        R = float(std::cbrt(bulk / (snowfx::common::kPi * shape.value)));
        H = shape.value * R;
        region = std::make_unique<CylinderSdf>(R, H);
    }
    // A loose fill of the cup, tall enough to settle above H (it shrinks to
    // about 0.39 / 0.6 of its height), plus two grain layers.
    const float fill = H * 0.6f / 0.39f + 8 * r;
    SolverSettings s;
    s.static_friction = s.kinetic_friction = 0.2f;
    s.damping = 2.0f;
    auto cup = std::make_shared<CupSdf>(R);
    GrainSolver fillup(s, cup);
    CylinderSdf column(R - r, fill);
    for (auto& g : seed_grains(column, glm::vec3(-R, 0, -R), glm::vec3(R, fill, R), r, seed))
        fillup.add_grain(glm::vec3(g), g.w);
    fillup.relax_overlaps(64, 8);
    for (int k = 0; k < 720; ++k) fillup.substep(1.0f / 480);
    std::vector<glm::vec3> out;
    for (auto& p : fillup.positions())
        if (region->distance(p) <= 0) out.push_back(p);
    return out;
}

// Local slope (degrees) of a pile's top surface around each grain: the
// surface is the highest grain top per square column of side 2 r; the slope
// at a grain is that of the least-squares plane through the column tops
// within `window` (m, horizontal) of it. Grains more than a diameter below
// their column's top are inside the pile: -1.
inline std::vector<double> surface_slopes(const std::vector<glm::vec3>& pos, float r, float window) {
    const float cell = 2 * r;
    glm::vec2 lo(1e30f), hi(-1e30f);
    for (auto& p : pos) lo = glm::min(lo, glm::vec2(p.x, p.z)), hi = glm::max(hi, glm::vec2(p.x, p.z));
    const int nx = int((hi.x - lo.x) / cell) + 1, nz = int((hi.y - lo.y) / cell) + 1;
    std::vector<float> top(size_t(nx) * nz, -1e30f);
    auto at = [&](const glm::vec3& p) {
        const int ix = std::min(nx - 1, int((p.x - lo.x) / cell)), iz = std::min(nz - 1, int((p.z - lo.y) / cell));
        return size_t(iz) * nx + ix;
    };
    for (auto& p : pos) top[at(p)] = std::max(top[at(p)], p.y + r);
    const int w = int(std::ceil(window / cell));
    std::vector<double> out(pos.size(), -1.0);
    for (size_t i = 0; i < pos.size(); ++i) {
        if (pos[i].y + r < top[at(pos[i])] - 2 * r) continue;
        const int ix = int(at(pos[i]) % nx), iz = int(at(pos[i]) / nx);
        // Plane h = a + b x + c z through the occupied columns in the window.
        double s[3][3] = {}, t[3] = {};
        int n = 0;
        for (int dz = -w; dz <= w; ++dz)
            for (int dx = -w; dx <= w; ++dx) {
                const int x = ix + dx, z = iz + dz;
                if (x < 0 || z < 0 || x >= nx || z >= nz || dx * dx + dz * dz > w * w) continue;
                const float h = top[size_t(z) * nx + x];
                if (h < -1e29f) continue;
                const double v[3] = {1.0, dx * double(cell), dz * double(cell)};
                for (int a = 0; a < 3; ++a) {
                    for (int b = 0; b < 3; ++b) s[a][b] += v[a] * v[b];
                    t[a] += v[a] * h;
                }
                ++n;
            }
        if (n < 6) continue;
        // Solve the 3 x 3 normal equations (Cramer).
        auto det = [](double m[3][3]) {
            return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                   m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        };
        const double d = det(s);
        if (!(std::abs(d) > 0)) continue;
        double g[2];
        for (int k = 1; k < 3; ++k) {
            double m[3][3];
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) m[a][b] = b == k ? t[a] : s[a][b];
            g[k - 1] = det(m) / d;
        }
        out[i] = glm::degrees(std::atan(std::hypot(g[0], g[1])));
    }
    return out;
}

// Where a pile stands: its axis through `centre` along `up` (the ground's
// normal). Far from the origin the grains' positions are taken relative to
// the centre (exact in float within a factor two of it), so the fit sees
// the pile's shape, not the rounding of 1e4 m coordinates.
struct PileFrame {
    glm::vec3 centre{0.0f};
    glm::vec3 up{0, 1, 0};
    // The directions across up (e1, e2): with up along y, x and z.
    glm::vec3 e1() const {
        const glm::vec3 a = std::abs(up.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0);
        return glm::normalize(glm::cross(up, a));
    }
    glm::vec3 e2() const { return glm::cross(e1(), up); }
    // Height along up and the across-up offset (e1, e2) of p: (e1, up, e2).
    glm::vec3 local(const glm::vec3& p) const {
        const glm::vec3 d = p - centre, a = e1(), b = e2();
        return glm::vec3(glm::dot(d, a), glm::dot(d, up), glm::dot(d, b));
    }
    // The point at local (e1, up, e2) coordinates l (a pile built around the
    // y axis at the origin, placed in this frame).
    glm::vec3 world(const glm::vec3& l) const { return centre + e1() * l.x + up * l.y + e2() * l.z; }
};

// Flank angle of surface points (local (e1, height, e2) of a PileFrame):
// in each of `sectors` azimuthal sectors, a least-squares line
// height = a - tan θ ρ, ρ the distance from the axis, over the flank:
// heights between 20 % and 80 % of the peak (the top fifth is the rounded
// or truncated apex, the bottom fifth the toe, where grains lie on the
// ground beyond the cone), the band taken on the fitted line (below).
// Mean over sectors and its standard error.
inline PileAngle flank_fit(const std::vector<glm::dvec3>& tops, int sectors = 8) {
    PileAngle out;
    out.sectors = sectors;
    if (tops.empty()) return out;
    double peak = 0;
    for (const glm::dvec3& q : tops) peak = std::max(peak, q.y);
    out.peak = peak;
    // Per sector: the points' (ρ, height), then the line through those on
    // the flank. The flank is chosen by the fitted line's height at a point's
    // ρ, not by its own height (after a first fit by the heights): a band on
    // the fitted variable cuts the scatter about the line unevenly at its
    // ends and flattens the slope (truncation on the response), a band on ρ
    // does not.
    std::vector<std::vector<glm::dvec2>> pts(static_cast<size_t>(sectors));
    for (const glm::dvec3& q : tops) {
        const double a = std::atan2(q.z, q.x) + snowfx::common::kPi;
        const size_t s = size_t(std::min(sectors - 1, int(a / (2 * snowfx::common::kPi) * sectors)));
        pts[s].push_back(glm::dvec2(std::hypot(q.x, q.z), q.y));
    }
    std::vector<double> angles;
    for (const auto& sec : pts) {
        double a0 = 0, slope = 0;
        bool fitted = false;
        for (int pass = 0; pass < 4; ++pass) {
            double sx = 0, sy = 0, sxx = 0, sxy = 0;
            int n = 0;
            for (const glm::dvec2& q : sec) {
                const double h = pass == 0 ? q.y : a0 + slope * q.x;
                if (h < 0.2 * peak || h > 0.8 * peak) continue;
                sx += q.x, sy += q.y, sxx += q.x * q.x, sxy += q.x * q.y, ++n;
            }
            const double d = n * sxx - sx * sx;
            if (n < 3 || !(d > 0)) break;
            slope = (n * sxy - sx * sy) / d;
            a0 = (sy - slope * sx) / n;
            fitted = true;
            if (!(slope < 0)) break;  // no falling flank to select by
        }
        angles.push_back(fitted ? glm::degrees(std::atan(std::max(0.0, -slope))) : 0.0);  // unfitted: flat
    }
    double m = 0, v = 0;
    for (double a : angles) m += a;
    m /= double(angles.size());
    for (double a : angles) v += (a - m) * (a - m);
    out.mean_deg = m;
    out.stderr_deg = angles.size() > 1 ? std::sqrt(v / double(angles.size() - 1) / double(angles.size())) : 0.0;
    return out;
}

// Flank angle of a pile (axis through frame.centre along frame.up),
// fitted to its top surface grains: the highest grain top in each square
// column of side 2 r across up (columns of one area everywhere, so the top
// grain sits as far below the true surface at the foot as near the apex;
// pile_angle's radial bins within a sector grow with the radius, so their
// highest top reads the surface better at the foot than near the apex,
// which flattens the fit: a carved 42° cone read 38.7° there), at its
// centre's distance from the axis, by flank_fit.
inline PileAngle flank_angle(const std::vector<glm::vec3>& pos, float r, const PileFrame& frame = {}, int sectors = 8) {
    if (pos.empty()) return flank_fit({}, sectors);
    const float cell = 2 * r;
    std::vector<glm::vec3> q(pos.size());
    glm::vec2 lo(1e30f), hi(-1e30f);
    for (size_t i = 0; i < pos.size(); ++i) {
        q[i] = frame.local(pos[i]);
        lo = glm::min(lo, glm::vec2(q[i].x, q[i].z)), hi = glm::max(hi, glm::vec2(q[i].x, q[i].z));
    }
    const int nx = int((hi.x - lo.x) / cell) + 1, nz = int((hi.y - lo.y) / cell) + 1;
    std::vector<int> top(size_t(nx) * size_t(nz), -1);
    for (size_t i = 0; i < q.size(); ++i) {
        const int ix = std::min(nx - 1, int((q[i].x - lo.x) / cell)), iz = std::min(nz - 1, int((q[i].z - lo.y) / cell));
        int& t = top[size_t(iz) * size_t(nx) + size_t(ix)];
        if (t < 0 || q[i].y > q[size_t(t)].y) t = int(i);
    }
    std::vector<glm::dvec3> tops;
    for (int t : top)
        if (t >= 0) tops.push_back(glm::dvec3(q[size_t(t)].x, double(q[size_t(t)].y + r), q[size_t(t)].z));
    return flank_fit(tops, sectors);
}

// Surface grains asleep on a local slope steeper than `max_deg`.
inline size_t steep_sleepers(const snowfx::plugin::grains::GrainSolver& solver, float r, double max_deg) {
    const std::vector<double> slope = surface_slopes(solver.positions(), r, 5 * r);
    size_t n = 0;
    for (size_t i = 0; i < slope.size(); ++i) n += solver.asleep()[i] && slope[i] > max_deg;
    return n;
}

struct PileRun {
    double angle_deg = 0, peak = 0;  // pile_angle (grain_scenes.h)
    double flank_deg = 0;            // flank_angle (fitted to the top surface grains)
    double settled_s = -1;         // simulated time when >= 99 % of the grains slept (-1: not within max_s)
    size_t steep_asleep_max = 0;   // the most surface grains asleep beyond max_deg at any check
    double steep_asleep_at = -1;   // when that was (s)
    size_t grains = 0;
};

// Builds the pile (seeded shape, or poured), then steps it until >= 99 %
// of its grains sleep or max_s has passed; every `check_s` counts the grains
// asleep on a slope steeper than max_deg.
inline PileRun run_pile(snowfx::plugin::grains::GrainSolver& solver, const PileShape& shape, int count, float r, float dt,
                        float max_s, uint64_t seed, double max_deg, float check_s = 0.05f) {
    PileRun out;
    double t = 0;
    if (shape.kind == PileShape::Pour) {
        pour_pile(solver, count, r, dt, 0.0f, seed);
    } else if (shape.kind == PileShape::Emit) {
        // A disc of 3 r above where a 45° cone of the poured grains would
        // peak, pouring 300 grains a second.
        const double grain = 4.0 / 3.0 * snowfx::common::kPi * double(r) * r * r;
        const float peak = float(std::cbrt(3 * count * grain / 0.6 / snowfx::common::kPi));
        snowfx::plugin::grains::EmitterSettings e;
        e.position = glm::vec3(0, 1.6f * peak + 4 * r, 0);
        e.radius = 3 * r;
        e.rate = float(300 * grain);
        e.duration = float(count / 300.0);
        e.grain_radius = r;
        e.seed = seed;
        snowfx::plugin::grains::GrainEmitter pour(e);
        for (int k = 0; pour.emitted() < pour.total() && t < 4 * e.duration; ++k) {
            t += dt;
            pour.emit(solver, t);
            solver.substep(dt);
        }
    } else if (shape.loose) {
        seed_shape(solver, shape, count, r, seed);
    } else {
        for (auto& p : packed_shape(shape, count, r, seed)) solver.add_grain(p, r);
    }
    const int per_check = std::max(1, int(std::lround(check_s / dt)));
    for (int k = 0; t < max_s; ++k) {
        const auto st = solver.substep(dt);
        t += dt;
        if ((k + 1) % per_check == 0) {
            const size_t steep = steep_sleepers(solver, r, max_deg);
            if (steep > out.steep_asleep_max) out.steep_asleep_max = steep, out.steep_asleep_at = t;
            if (st.sleeping >= 0.99 * double(solver.size())) {
                out.settled_s = t;
                break;
            }
        }
    }
    const PileAngle a = pile_angle(solver.positions(), r);
    out.angle_deg = a.mean_deg;
    out.peak = a.peak;
    out.flank_deg = flank_angle(solver.positions(), r).mean_deg;
    out.grains = solver.size();
    return out;
}

}  // namespace grains_test

// The pour source (see grain_emitter.h).
#include "grains/grain_emitter.h"

#include "abi/generator.h"
#include "grains/sphere_volume.h"
#include "snowfx/common/constants.h"
#include "snowfx/common/hash.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace snowfx::plugin::grains {
namespace {

constexpr int kAttempts = 8;        // spots tried per due grain and substep
constexpr float kClearance = 0.2f;  // gap (radii) a new grain keeps from every other

using common::mix64;
float unit(uint64_t h) { return common::unit_float(mix64(h)); }

void require(bool ok, const std::string& name, const char* expected, double got) {
    if (ok) return;
    std::ostringstream s;
    s << name << ": expected " << expected << ", got " << got;
    throw plugin::InvalidArgument(s.str());
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

void validate(const EmitterSettings& e, const char* prefix) {
    const std::string p(prefix);
    require(finite(e.position), p + "position", "finite coordinates (m)",
            double(e.position.x + e.position.y + e.position.z));
    require(std::isfinite(e.radius) && e.radius >= 0, p + "radius", "a finite number >= 0 (m)", e.radius);
    require(finite(e.velocity), p + "velocity", "a finite vector (m/s)",
            double(e.velocity.x + e.velocity.y + e.velocity.z));
    require(std::isfinite(e.rate) && e.rate >= 0, p + "rate", "a finite number >= 0 (m^3/s of grains)", e.rate);
    require(std::isfinite(e.start) && e.start >= 0, p + "start", "a finite time >= 0 (s)", e.start);
    require(std::isfinite(e.duration) && e.duration >= 0, p + "time", "a finite time >= 0 (s)", e.duration);
    require(std::isfinite(e.grain_radius) && e.grain_radius > 0, "grain_radius", "a finite number > 0 (m)",
            e.grain_radius);
}

GrainEmitter::GrainEmitter(const EmitterSettings& settings) : s_(settings) {
    validate(s_);
    const double r = s_.grain_radius;
    per_second_ = double(s_.rate) / sphere_volume(r);
}

size_t GrainEmitter::due(double t_end) const {
    const double t = std::min(t_end, double(s_.start) + double(s_.duration)) - double(s_.start);
    if (!(t > 0)) return 0;
    return size_t(std::floor(t * per_second_ + 1e-9));
}

size_t GrainEmitter::total() const { return due(double(s_.start) + double(s_.duration)); }

size_t GrainEmitter::emit(GrainSolver& solver, double t_end) {
    const size_t target = due(t_end);
    if (emitted_ >= target) return 0;
    const float r = s_.grain_radius;
    // The grains that could overlap a new one: those within a grain's reach
    // of the mouth (a slab about the disc's plane). Largest radius among
    // them bounds the test below.
    const auto& x = solver.positions();
    const auto& rad = solver.radii();
    float r_big = r;
    for (float q : rad) r_big = std::max(r_big, q);
    const float reach = r + r_big + kClearance * r;
    std::vector<glm::vec4> near;
    for (size_t i = 0; i < x.size(); ++i) {
        const glm::vec3 d = x[i] - s_.position;
        const float rho = s_.radius + reach;
        if (std::abs(d.y) < reach && d.x * d.x + d.z * d.z < rho * rho) near.emplace_back(x[i], rad[i]);
    }
    size_t added = 0;
    for (; emitted_ < target; ++emitted_) {
        bool placed = false;
        for (int a = 0; a < kAttempts && !placed; ++a) {
            const uint64_t key = mix64(s_.seed ^ mix64(uint64_t(emitted_) * kAttempts + uint64_t(a)));
            // Uniform over the disc (radius ∝ √u), or a point jittered by r / 10.
            const float rho = (s_.radius > 0 ? s_.radius : 0.1f * r) * std::sqrt(unit(key));
            const float phi = 2.0f * float(common::kPi) * unit(key + 1);
            const glm::vec3 p = s_.position + glm::vec3(rho * std::cos(phi), 0.0f, rho * std::sin(phi));
            placed = std::none_of(near.begin(), near.end(), [&](const glm::vec4& q) {
                const float gap = q.w + r + kClearance * r;
                const glm::vec3 d = glm::vec3(q) - p;
                return glm::dot(d, d) < gap * gap;
            });
            if (!placed) continue;
            solver.add_grain(p, r, s_.velocity);
            near.emplace_back(p, r);
            ++added;
        }
        if (!placed) break;  // late: it tries again next substep
    }
    return added;
}

}  // namespace snowfx::plugin::grains

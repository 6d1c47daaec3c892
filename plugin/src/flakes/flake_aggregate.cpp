#include "flakes/flake_aggregate.h"
#include "snowfx/common/constants.h"

#include "abi/generator.h"
#include "core/rng.h"

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <string>

namespace snowfx::plugin::flakes {

namespace {
using common::kPi;
constexpr uint64_t kStreamAggregate = 0x61676772ull;  // "aggr", within kStreamFlakes

glm::dvec3 uniform_direction(core::Rng& rng) {
    const double z = 2 * rng.uniform_double() - 1, phi = 2 * kPi * rng.uniform_double();
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
}

// Uniform random rotation (Shoemake, Graphics Gems III).
glm::dmat3 uniform_rotation(core::Rng& rng) {
    const double u1 = rng.uniform_double(), u2 = rng.uniform_double(), u3 = rng.uniform_double();
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    const glm::dquat q(b * std::cos(2 * kPi * u3), a * std::sin(2 * kPi * u2), a * std::cos(2 * kPi * u2),
                       b * std::sin(2 * kPi * u3));  // (w, x, y, z)
    return glm::mat3_cast(q);
}
}  // namespace

void validate(const AggregateParams& p) {
    if (p.crystals < 1) throw InvalidArgument("aggregate_crystals: expected >= 1, got " + std::to_string(p.crystals));
    if (!(p.crystal_diameter > 0))
        throw InvalidArgument("aggregate crystal diameter: expected > 0 m, got " + std::to_string(p.crystal_diameter));
    if (!(p.crystal_spacing > 0 && p.crystal_spacing <= 1))
        throw InvalidArgument("crystal_spacing: expected in (0, 1], got " + std::to_string(p.crystal_spacing));
}

AggregateMesh build_aggregate(const std::vector<CrystalMesh>& crystals, const AggregateParams& p) {
    validate(p);
    if (crystals.empty()) throw InvalidArgument("aggregate: no crystal meshes to build from");
    core::Rng rng(p.seed, core::kStreamFlakes, common::hash_combine(kStreamAggregate, uint64_t(p.index)));
    const double step = p.crystal_spacing * p.crystal_diameter;
    std::vector<glm::dvec3> centres;
    std::vector<glm::dmat3> rotations;
    std::vector<int> source;
    for (int i = 0; i < p.crystals; ++i) {
        glm::dvec3 c(0);
        if (i > 0) {
            // Up to 32 tries for a spot not too close to another centre; the last try is kept.
            for (int attempt = 0; attempt < 32; ++attempt) {
                c = centres[rng.below(uint32_t(centres.size()))] + step * uniform_direction(rng);
                bool clear = true;
                for (const glm::dvec3& o : centres) clear &= glm::length(o - c) >= 0.5 * step;
                if (clear) break;
            }
        }
        centres.push_back(c);
        rotations.push_back(uniform_rotation(rng));
        source.push_back(int(rng.below(uint32_t(crystals.size()))));
    }
    glm::dvec3 mean(0);
    for (const glm::dvec3& c : centres) mean += c;
    mean /= double(centres.size());

    AggregateMesh out;
    for (size_t i = 0; i < centres.size(); ++i) {
        const CrystalMesh& cm = crystals[size_t(source[i])];
        const double s = p.crystal_diameter / cm.diameter;
        const uint32_t base = uint32_t(out.positions.size());
        for (const glm::vec3& v : *cm.positions)
            out.positions.push_back(glm::vec3(rotations[i] * (glm::dvec3(v) * s) + centres[i] - mean));
        for (uint32_t k : *cm.indices) out.indices.push_back(base + k);
    }
    double r = 0;
    for (const glm::vec3& v : out.positions) r = std::max(r, double(glm::length(v)));
    out.diameter = 2 * r;
    return out;
}

}  // namespace snowfx::plugin::flakes

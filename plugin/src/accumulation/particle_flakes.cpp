#include "accumulation/particle_flakes.h"
#include "snowfx/common/constants.h"

#include "core/rng.h"
#include "flakes/flake_population.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace snowfx::plugin::accumulation {

namespace {

using common::kPi;
constexpr uint64_t kStreamLook = 0x6c6f6f6bull;  // "look"

glm::dmat3 axis_angle(const glm::dvec3& axis, double angle) {
    return glm::dmat3(glm::rotate(glm::dmat4(1.0), angle, axis));
}

glm::dvec3 uniform_direction(plugin::core::Rng& rng) {
    const double z = 2 * rng.uniform_double() - 1, phi = 2 * kPi * rng.uniform_double();
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    return {r * std::cos(phi), z, r * std::sin(phi)};
}

// Small prototypes: the particles are a few millimetres and many.
plugin::flakes::PopulationSettings population(uint64_t seed) {
    plugin::flakes::PopulationSettings p;
    plugin::flakes::FlakeSettings& f = p.crystals;
    f.growth.radius = 50;
    f.growth.seed = seed;
    f.count = 4;
    f.mesh.diameter = 0.003;
    f.mesh.triangle_budget = 800;
    f.image_size = 0;
    p.aggregates = 4;
    p.max_crystals = 10;
    p.crystal_diameter = 0.0025;
    return p;
}

}  // namespace

void append_particle_flakes(const ParticlePool& pool, const ParticleFlakeSettings& s, const plugin::Context* ctx,
                            plugin::Output& out) {
    const auto pop = plugin::flakes::flake_population(population(s.seed), ctx);
    const uint32_t first = uint32_t(out.prototypes.size());
    for (const plugin::OutMesh& m : pop->meshes) {
        out.prototypes.push_back(m);
        out.prototypes.back().material = "snow";  // the scenes' flake material (diffuse white)
    }
    plugin::OutInstances in;
    in.name = "falling_snow";
    in.motion_steps = 2;
    glm::vec3 lo(1e30f), hi(-1e30f);
    const glm::dmat3 flat(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0));  // z → +Y
    for (size_t i = 0; i < pool.size(); ++i) {
        if (!pool.alive[i]) continue;
        plugin::core::Rng rng(s.seed, plugin::core::kStreamAccumulation, common::hash_combine(kStreamLook, i));
        const bool crystal = rng.uniform_double() < 0.3;
        const uint32_t k = crystal ? rng.below(uint32_t(pop->crystals))
                                   : uint32_t(pop->crystals) + rng.below(uint32_t(pop->meshes.size() - pop->crystals));
        const double size = 2 * s.radius * (0.7 + 0.6 * rng.uniform_double());
        const double scale = size / pop->diameter[k];
        glm::dmat3 base = crystal ? axis_angle({0, 1, 0}, 2 * kPi * rng.uniform_double()) * flat
                                  : axis_angle(uniform_direction(rng), 2 * kPi * rng.uniform_double());
        const glm::dvec3 axis = crystal ? glm::dvec3(1, 0, 0) : uniform_direction(rng);
        const double rate = (crystal ? 10.0 : 60.0) * kPi / 180 * (2 * rng.uniform_double() - 1);
        in.prototype_ids.push_back(first + k);
        for (int step = 0; step < 2; ++step) {
            const double t = pool.age[i] + step * s.shutter;
            // Crystals rock (±10° at their own rate), aggregates tumble.
            const glm::dmat3 r = crystal ? axis_angle(axis, 10 * kPi / 180 * std::sin(rate * 20 * t)) * base
                                         : axis_angle(axis, rate * t) * base;
            const glm::dvec3 x = glm::dvec3(pool.pos[i]) + glm::dvec3(pool.vel[i]) * (step * s.shutter);
            for (int c = 0; c < 3; ++c)
                for (int row = 0; row < 3; ++row) in.transforms.push_back(float(r[c][row] * scale));
            in.transforms.insert(in.transforms.end(), {float(x.x), float(x.y), float(x.z)});
            lo = glm::min(lo, glm::vec3(x));
            hi = glm::max(hi, glm::vec3(x));
        }
    }
    plugin::OutParticleMedium medium;
    medium.name = "falling_snow";
    medium.instances = uint32_t(out.instances.size());
    if (in.prototype_ids.empty()) lo = hi = glm::vec3(0.0f);
    medium.particle_min = medium.medium_min = lo;
    medium.particle_max = medium.medium_max = hi;
    const glm::vec3 size = hi - lo;
    const double volume = double(size.x) * size.y * size.z;
    medium.number_density = volume > 0 ? double(in.prototype_ids.size()) / volume : 0;
    medium.prototype_discs.assign(4 * first, 0.0f);  // earlier prototypes (none today) have no disc
    medium.prototype_discs.insert(medium.prototype_discs.end(), pop->discs.begin(), pop->discs.end());
    medium.disc_pixels = s.disc_pixels;
    medium.medium_pixels = 0;  // the particles thin out with height: no homogeneous medium
    out.instances.push_back(std::move(in));
    out.media.push_back(std::move(medium));
}

}  // namespace snowfx::plugin::accumulation

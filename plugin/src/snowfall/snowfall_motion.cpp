#include "snowfall/snowfall_motion.h"
#include "snowfx/common/constants.h"

#include "abi/generator.h"
#include "core/rng.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace snowfx::plugin::snowfall {

namespace {
constexpr double kG = 9.81;  // m/s²
using common::kPi;
constexpr double kDeg = common::kDegToRad;

std::string num(double v) { return std::to_string(v); }

glm::dmat3 axis_angle(const glm::dvec3& axis, double angle) {
    return glm::dmat3(glm::rotate(glm::dmat4(1.0), angle, axis));
}

glm::dvec3 uniform_direction(core::Rng& rng) {
    const double z = 2 * rng.uniform_double() - 1, phi = 2 * kPi * rng.uniform_double();
    const double rxy = std::sqrt(std::max(0.0, 1 - z * z));
    return {rxy * std::cos(phi), z, rxy * std::sin(phi)};
}

// Uniform random rotation (Shoemake, Graphics Gems III), as a matrix.
glm::dmat3 uniform_rotation(core::Rng& rng) {
    const double u1 = rng.uniform_double(), u2 = rng.uniform_double(), u3 = rng.uniform_double();
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    const double x = a * std::sin(2 * kPi * u2), y = a * std::cos(2 * kPi * u2);
    const double z = b * std::sin(2 * kPi * u3), w = b * std::cos(2 * kPi * u3);
    return glm::dmat3(1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y),   // column 0
                      2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x),   // column 1
                      2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y));  // column 2
}

// Prototype z (the flake's normal) → world +Y: a plate falling flat.
const glm::dmat3 kFlat(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0));  // columns
}  // namespace

void validate(const SnowfallSettings& s) {
    for (int k = 0; k < 3; ++k)
        if (!(s.box_max[k] > s.box_min[k])) throw InvalidArgument("box_max: expected every component > box_min");
    if (!s.rate_mode && s.count < 0) throw InvalidArgument("count: expected >= 0, got " + std::to_string(s.count));
    if (s.rate_mode && !(s.rate > 0)) throw InvalidArgument("rate: expected > 0 particles/s, got " + num(s.rate));
    if (!(s.fall_speed_min > 0) || !(s.fall_speed_max >= s.fall_speed_min))
        throw InvalidArgument("fall_speed_max: expected 0 < fall_speed_min <= fall_speed_max, got " + num(s.fall_speed_min) +
                              ".." + num(s.fall_speed_max));
    if (!(s.scale_min > 0) || !(s.scale_max >= s.scale_min))
        throw InvalidArgument("scale_max: expected 0 < scale_min <= scale_max, got " + num(s.scale_min) + ".." + num(s.scale_max));
    if (!(s.gust_period > 0)) throw InvalidArgument("gust_period: expected > 0 s, got " + num(s.gust_period));
    if (s.prototype_count == 0) throw InvalidArgument("flake_count: expected >= 1");
    if (s.physics) {
        if (s.prototype_diameter.size() != s.prototype_count || s.crystal_prototypes < 1 ||
            s.crystal_prototypes > s.prototype_count)
            throw InvalidArgument("prototypes: physical mode needs crystal prototypes and every prototype's diameter");
        if (s.physics->kind_fraction(FlakeKind::Crystal) < 1 && s.crystal_prototypes == s.prototype_count)
            throw InvalidArgument("aggregate_count: expected >= 1 when flake_type has aggregates");
    }
}

SnowfallMotion::SnowfallMotion(const SnowfallSettings& s) : s_(s) {
    validate(s_);
    const glm::dvec3 horizontal(s_.wind.x, 0, s_.wind.z);
    gust_dir_ = glm::length(horizontal) > 0 ? glm::normalize(horizontal) : glm::dvec3(1, 0, 0);
    if (s_.rate_mode && s_.preroll < 0) s_.preroll = (s_.box_max.y - s_.box_min.y) / s_.fall_speed_min;
}

Particle SnowfallMotion::particle(uint64_t id) const {
    core::Rng rng(s_.seed, core::kStreamSnowfall, id);
    Particle p;
    p.id = id;
    const glm::dvec3 size = s_.box_max - s_.box_min;
    p.start = s_.box_min + glm::dvec3(rng.uniform_double(), rng.uniform_double(), rng.uniform_double()) * size;
    if (s_.rate_mode) {
        p.start.y = s_.box_max.y;
        p.birth = double(id) / s_.rate - s_.preroll;
    }
    if (s_.physics) return physical_particle(p, rng);
    p.fall_speed = s_.fall_speed_min + (s_.fall_speed_max - s_.fall_speed_min) * rng.uniform_double();
    p.flutter_phase = 2 * kPi * rng.uniform_double();
    p.flutter_frequency = s_.flutter_frequency * (0.7 + 0.6 * rng.uniform_double());
    p.flutter_angle = 2 * kPi * rng.uniform_double();
    p.tumble_axis = uniform_direction(rng);
    p.tumble_rate = s_.tumble_rate * kDeg * (2 * rng.uniform_double() - 1);
    p.tumble_phase = 2 * kPi * rng.uniform_double();
    p.scale = s_.scale_min + (s_.scale_max - s_.scale_min) * rng.uniform_double();
    p.prototype = rng.below(s_.prototype_count);
    return p;
}

Particle SnowfallMotion::physical_particle(Particle p, core::Rng& rng) const {
    const double u0 = rng.uniform_double(), u1 = rng.uniform_double(), u2 = rng.uniform_double(),
                 u3 = rng.uniform_double();
    const SnowfallPhysics::Flake f = s_.physics->sample(u0, u1, u2, u3);
    p.kind = f.kind;
    p.diameter = f.diameter;
    p.fall_speed = f.fall_speed;
    p.flutter_phase = 2 * kPi * rng.uniform_double();
    p.flutter_frequency = s_.flutter_frequency * (0.7 + 0.6 * rng.uniform_double());
    p.flutter_angle = 2 * kPi * rng.uniform_double();
    if (f.kind == FlakeKind::Crystal) {
        // Flat, at a random azimuth, spinning slowly about the vertical.
        p.tumble_axis = {0, 1, 0};
        p.tumble_rate = 0.25 * s_.tumble_rate * kDeg * (2 * rng.uniform_double() - 1);
        p.tumble_phase = 2 * kPi * rng.uniform_double();
        p.prototype = rng.below(s_.crystal_prototypes);
    } else {
        p.base = uniform_rotation(rng);
        p.tumble_axis = uniform_direction(rng);
        p.tumble_rate = s_.tumble_rate * kDeg * (2 * rng.uniform_double() - 1);
        p.tumble_phase = 0;
        // The clump whose size is nearest in log (clumps are listed by size).
        const uint32_t first = s_.crystal_prototypes;
        uint32_t best = first;
        for (uint32_t k = first; k < s_.prototype_count; ++k)
            if (std::abs(std::log(s_.prototype_diameter[k] / f.diameter)) <
                std::abs(std::log(s_.prototype_diameter[best] / f.diameter)))
                best = k;
        p.prototype = best;
    }
    p.scale = f.diameter / s_.prototype_diameter[p.prototype];
    return p;
}

ParticleState SnowfallMotion::state(const Particle& p, double t) const {
    ParticleState st;
    const double age = t - p.birth;
    const double tau = p.fall_speed / kG;
    const glm::dvec3 drift = s_.wind - glm::dvec3(0, p.fall_speed, 0);
    // Gust response of the first-order drag (steady state), integrated from birth.
    const double omega = 2 * kPi / s_.gust_period;
    const double gain = s_.gust / std::sqrt(1 + omega * tau * omega * tau), lag = std::atan(omega * tau);
    const double gust_v = gain * std::sin(omega * t - lag);
    const double gust_x = -gain / omega * (std::cos(omega * t - lag) - std::cos(omega * p.birth - lag));
    // Flutter: horizontal zig-zag, started from the spawn point.
    const double wf = 2 * kPi * p.flutter_frequency, ph = wf * age + p.flutter_phase;
    const glm::dvec3 fdir(std::cos(p.flutter_angle), 0, std::sin(p.flutter_angle));
    const double fx = s_.flutter_amplitude * (std::sin(ph) - std::sin(p.flutter_phase));
    const double fv = s_.flutter_amplitude * wf * std::cos(ph);
    st.position = p.start + drift * age + gust_dir_ * gust_x + fdir * fx;
    st.velocity = drift + gust_dir_ * gust_v + fdir * fv;
    // Orientation: flat plate (prototype z → world +Y), rocking with the
    // zig-zag about the horizontal axis across it, then tumbling.
    const glm::dvec3 rock_axis(-fdir.z, 0, fdir.x);
    const glm::dmat3 tumble = axis_angle(p.tumble_axis, p.tumble_phase + p.tumble_rate * age);
    if (s_.physics && p.kind != FlakeKind::Crystal) {
        st.rotation = tumble * p.base;  // a uniform orientation stays uniform
        return st;
    }
    const glm::dmat3 rock = axis_angle(rock_axis, s_.tilt * kDeg * std::cos(ph));
    // Crystals rock about the horizontal axis across their zig-zag and spin
    // about the vertical; the uniform model tumbles them as well.
    st.rotation = s_.physics ? rock * tumble * kFlat : tumble * rock * kFlat;
    return st;
}

bool SnowfallMotion::alive_at(const Particle& p, double t) const {
    if (!s_.rate_mode) return true;
    if (t < p.birth) return false;
    return p.start.y - p.fall_speed * (t - p.birth) >= s_.box_min.y;
}

double SnowfallMotion::candidates(double t) const {
    if (!s_.rate_mode) return double(s_.count);
    // Born in [t − longest lifetime, t]: id = (birth + preroll)·rate.
    const double longest = (s_.box_max.y - s_.box_min.y) / s_.fall_speed_min;
    const double first = std::max(0.0, std::ceil((t - longest + s_.preroll) * s_.rate));
    const double last = std::floor((t + s_.preroll) * s_.rate);
    return last >= first ? last - first + 1 : 0.0;
}

std::vector<uint64_t> SnowfallMotion::alive(double t, const std::function<void()>& poll) const {
    std::vector<uint64_t> ids;
    if (!s_.rate_mode) {
        ids.resize(size_t(s_.count));
        for (size_t i = 0; i < ids.size(); ++i) ids[i] = i;
        return ids;
    }
    const double longest = (s_.box_max.y - s_.box_min.y) / s_.fall_speed_min;
    const double first = std::max(0.0, std::ceil((t - longest + s_.preroll) * s_.rate));
    const double last = std::floor((t + s_.preroll) * s_.rate);
    uint64_t n = 0;
    for (double i = first; i <= last; ++i) {
        if (poll && (++n & 0xffff) == 0) poll();
        const Particle p = particle(uint64_t(i));
        if (alive_at(p, t)) ids.push_back(uint64_t(i));
    }
    return ids;
}

glm::dvec3 SnowfallMotion::wrap_offset(const glm::dvec3& x) const {
    if (s_.rate_mode) return glm::dvec3(0);
    const glm::dvec3 size = s_.box_max - s_.box_min;
    return -glm::floor((x - s_.box_min) / size) * size;
}

}  // namespace snowfx::plugin::snowfall

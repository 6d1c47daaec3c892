#include "snowfall/snowfall_physics.h"
#include "snowfx/common/constants.h"

#include "abi/generator.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace snowfx::plugin::snowfall {

namespace {
using common::kPi;
constexpr double kIceOverWater = 0.917;        // ice / water density
constexpr double kHolroyd = 0.17;              // aggregate density 0.17/D g/cm³, D in mm
constexpr double kCrystalSpeed = 0.3;          // m/s, single plane dendrites
constexpr double kMmPerHourToMm3PerM2s = 1e6 / 3600;  // 1 mm/h of water = 277.8 mm³ m⁻² s⁻¹

std::string num(double v) { return std::to_string(v); }

// ∫_0^b e^{−Λx}·(π/6)x³·v(D(x)) dx by Simpson's rule (the integrand is smooth and
// negligible beyond 40/Λ): the water the flakes up to melted size b carry.
double water_flux_per_n0(FlakeKind k, double lambda, double b, double crystal_ratio) {
    const int n = 4000;
    b = std::min(b, 40.0 / lambda);
    const double h = b / n;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
        const double x = i * h;
        const double f = x > 0 ? std::exp(-lambda * x) * kPi / 6 * x * x * x *
                                     fall_speed_law(k, flake_diameter(k, x, crystal_ratio))
                               : 0.0;
        sum += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
    }
    return sum * h / 3;
}

// ∫_a^b e^{−Λx}·v(D(x)) dx, same rule.
double speed_integral(FlakeKind k, double lambda, double a, double b, double crystal_ratio) {
    const int n = 2000;
    const double h = (b - a) / n;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
        const double x = a + i * h;
        const double f = std::exp(-lambda * x) * fall_speed_law(k, flake_diameter(k, x, crystal_ratio));
        sum += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
    }
    return sum * h / 3;
}
}  // namespace

FlakeMix parse_flake_mix(const std::string_view& name) {
    if (name == "crystals") return FlakeMix::Crystals;
    if (name == "aggregates") return FlakeMix::Aggregates;
    if (name == "mixed") return FlakeMix::Mixed;
    if (name == "wet") return FlakeMix::Wet;
    throw InvalidArgument("flake_type: expected crystals|aggregates|mixed|wet, got '" + std::string(name) + "'");
}

void validate(const PhysicsSettings& s) {
    if (!(s.rate > 0)) throw InvalidArgument("snowfall_rate: expected > 0 mm/h, got " + num(s.rate));
    if (!(s.crystal_fraction >= 0 && s.crystal_fraction <= 1))
        throw InvalidArgument("crystal_fraction: expected 0..1, got " + num(s.crystal_fraction));
    if (!(s.wet_growth >= 1)) throw InvalidArgument("wet_growth: expected >= 1, got " + num(s.wet_growth));
    if (!(s.min_diameter > 0) || !(s.max_diameter > s.min_diameter))
        throw InvalidArgument("max_diameter: expected 0 < min_diameter < max_diameter, got " + num(s.min_diameter) +
                              ".." + num(s.max_diameter) + " m");
    if (!(s.speed_scatter >= 0)) throw InvalidArgument("speed_scatter: expected >= 0, got " + num(s.speed_scatter));
    if (!(s.crystal_melted_ratio > 0 && s.crystal_melted_ratio < 1))
        throw InvalidArgument("crystal prototypes: melted/diameter ratio " + num(s.crystal_melted_ratio) +
                              " outside (0, 1)");
}

double gunn_marshall_lambda(double rate) { return 2.55 * std::pow(rate, -0.48); }
double gunn_marshall_n0(double rate) { return 3800 * std::pow(rate, -0.87); }

double flake_diameter(FlakeKind k, double melted, double crystal_ratio) {
    if (k == FlakeKind::Crystal) return melted / crystal_ratio;
    return std::sqrt(melted * melted * melted / kHolroyd);
}

double melted_diameter(FlakeKind k, double d, double crystal_ratio) {
    if (k == FlakeKind::Crystal) return d * crystal_ratio;
    return std::cbrt(kHolroyd * d * d);
}

double fall_speed_law(FlakeKind k, double d) {
    switch (k) {
    case FlakeKind::Crystal: return kCrystalSpeed;
    case FlakeKind::Aggregate: return 0.8 * std::pow(d, 0.16);
    case FlakeKind::Wet: return 0.79 * std::pow(d, 0.27);
    }
    return 0;
}

SnowfallPhysics::SnowfallPhysics(const PhysicsSettings& s) : s_(s) {
    validate(s_);
    double share[3] = {0, 0, 0};  // f_k: share of N0 of each kind
    switch (s_.mix) {
    case FlakeMix::Crystals: share[0] = 1; break;
    case FlakeMix::Aggregates: share[1] = 1; break;
    case FlakeMix::Mixed: share[0] = s_.crystal_fraction; share[1] = 1 - s_.crystal_fraction; break;
    case FlakeMix::Wet: share[2] = 1; break;
    }
    // N0 from the water flux of the flakes that exist, up to max_diameter (the
    // exponential is cut there: at 10 mm/h it would put ~40 % of the water in
    // flakes larger than 25 mm): R = N0·Σ f_k ∫_0^{b_k} e^{−Λ_k x}(π/6)x³ v_k dx.
    double flux = 0;
    for (int k = 0; k < 3; ++k)
        if (share[k] > 0)
            flux += share[k] * water_flux_per_n0(FlakeKind(k), lambda(FlakeKind(k)), melted_max(FlakeKind(k)),
                                                 s_.crystal_melted_ratio);
    n0_ = s_.rate * kMmPerHourToMm3PerM2s / flux;
    // Water content: N0·Σ f_k ∫_0^{b_k} e^{−Λ_k x}(π/6)x³ dx = N0·Σ f_k·(π/Λ_k⁴)·P(4, Λ_k b_k)
    // mm³ per m³, P the regularised lower incomplete gamma function.
    water_ = 0;
    for (int k = 0; k < 3; ++k) {
        if (share[k] <= 0) continue;
        const double L = lambda(FlakeKind(k)), y = L * melted_max(FlakeKind(k));
        const double p4 = 1 - std::exp(-y) * (1 + y + y * y / 2 + y * y * y / 6);
        water_ += share[k] * n0_ * kPi / std::pow(L, 4) * p4 * 1e-6;  // kg/m³
    }
    double count[3] = {0, 0, 0}, speed = 0;
    for (int k = 0; k < 3; ++k) {
        if (share[k] <= 0) continue;
        const FlakeKind kind = FlakeKind(k);
        const double L = lambda(kind), a = melted_min(kind), b = melted_max(kind);
        count[k] = share[k] * n0_ * (std::exp(-L * a) - std::exp(-L * b)) / L;
        speed += share[k] * n0_ * speed_integral(kind, L, a, b, s_.crystal_melted_ratio);
    }
    density_ = count[0] + count[1] + count[2];
    for (int k = 0; k < 3; ++k) fraction_[k] = density_ > 0 ? count[k] / density_ : 0;
    mean_speed_ = density_ > 0 ? speed / density_ : 0;
}

double SnowfallPhysics::lambda(FlakeKind k) const {
    const double L = gunn_marshall_lambda(s_.rate);
    return k == FlakeKind::Wet ? L / s_.wet_growth : L;
}

double SnowfallPhysics::melted_min(FlakeKind k) const {
    return melted_diameter(k, s_.min_diameter * 1e3, s_.crystal_melted_ratio);
}

double SnowfallPhysics::melted_max(FlakeKind k) const {
    return melted_diameter(k, s_.max_diameter * 1e3, s_.crystal_melted_ratio);
}

SnowfallPhysics::Flake SnowfallPhysics::sample(double u_kind, double u_size, double ua, double ub) const {
    Flake f;
    f.kind = FlakeKind::Aggregate;
    double c = 0;
    for (int k = 0; k < 3; ++k) {
        if (fraction_[k] <= 0) continue;
        f.kind = FlakeKind(k);
        c += fraction_[k];
        if (u_kind < c) break;
    }
    // Truncated exponential on [a, b] by inversion.
    const double L = lambda(f.kind), a = melted_min(f.kind), b = melted_max(f.kind);
    const double melted = a - std::log1p(-u_size * -std::expm1(-L * (b - a))) / L;
    const double d = std::clamp(flake_diameter(f.kind, melted, s_.crystal_melted_ratio), s_.min_diameter * 1e3,
                                s_.max_diameter * 1e3);
    f.diameter = d * 1e-3;
    // Log-normal scatter with mean 1: exp(σZ − σ²/2), Z from Box–Muller.
    const double z = std::sqrt(-2 * std::log(std::max(ua, 1e-300))) * std::cos(2 * kPi * ub);
    const double sg = s_.speed_scatter;
    // Kept within [½, 2] of the law, so the slowest flake's lifetime is bounded.
    f.fall_speed = fall_speed_law(f.kind, d) * std::clamp(std::exp(sg * z - 0.5 * sg * sg), 0.5, 2.0);
    return f;
}

}  // namespace snowfx::plugin::snowfall

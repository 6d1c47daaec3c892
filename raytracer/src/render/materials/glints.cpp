#include "render/materials/glints.h"

#include "media/rng.h"
#include "render/sampling/sampling.h"

#include <algorithm>
#include <cmath>

namespace snowfx::render {
namespace {

constexpr double kLightWavelength = 550e-9;  // m: diffraction width of a facet's reflection
constexpr int kMaxLevel = 40;               // footprints up to 2^40 facet widths

// Uniform in [0, 1) from a hash.
double to_unit(uint64_t h) { return double(h >> 11) * 0x1.0p-53; }

}  // namespace

GlintField::GlintField(float facet_size, float weight, float alpha)
    : d_(facet_size), weight_(weight), ggx_(alpha) {}

void GlintField::set_sources(const std::vector<GlintSource>& suns) {
    suns_ = suns;
    sides_.clear();
    for (const GlintSource& s : suns_) sides_.push_back(bin_side(s));
}

float GlintField::bin_side(const GlintSource& sun) const {
    // Half vectors turn half as fast as the reflected direction: the sun's
    // radius and the facet's diffraction half-width (λ/d) count half each.
    const double rho_sun = 0.5 * double(sun.half_angle);
    const double rho_diffraction = 0.5 * kLightWavelength / double(d_);
    const double rho = std::sqrt(rho_sun * rho_sun + rho_diffraction * rho_diffraction);
    return float(std::sqrt(double(kPi)) * rho);  // a square bin of the cone's solid angle π ρ²
}

GlintField::Bin GlintField::bin(const glm::vec3& m, float side) const {
    // Lambert azimuthal equal-area map of the hemisphere about +z: the area
    // of a region of q is its solid angle, so every bin spans side².
    const float k = std::sqrt(2 / std::max(1e-6f, 1 + m.z));
    const glm::vec2 q(m.x * k, m.y * k);
    Bin b;
    b.i = int(std::floor(q.x / side));
    b.j = int(std::floor(q.y / side));
    const glm::vec2 c((float(b.i) + 0.5f) * side, (float(b.j) + 0.5f) * side);
    const float r2 = std::min(glm::dot(c, c), 2.0f);  // beyond the horizon: clamp onto it
    const float cos_t = 1 - r2 / 2, sin_t = std::sqrt(std::max(0.0f, 1 - cos_t * cos_t));
    const float r = std::sqrt(glm::dot(c, c));
    const glm::vec3 mc(c.x / r * sin_t, c.y / r * sin_t, cos_t);
    // Fraction of facets (of the projected surface) with normals in the bin.
    b.lambda_per_facet = ggx_.D(mc) * cos_t * side * side;
    return b;
}

uint32_t GlintField::poisson(double lambda, double u) {
    if (!(lambda > 0)) return 0;
    if (lambda > 64) {
        // Normal approximation (relative skew 1/8 or less); clipping at 0
        // needs z < -8: never in doubles from 53-bit uniforms.
        const double p = std::clamp(u, 1e-300, 1 - 1e-16);
        // Inverse normal CDF, Acklam's rational approximation (rel. error 1.2e-9).
        static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                   1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
        static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                   6.680131188771972e+01, -1.328068155288572e+01};
        static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                   -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
        static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                   3.754408661907416e+00};
        double z;
        if (p < 0.02425) {
            const double q = std::sqrt(-2 * std::log(p));
            z = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
        } else if (p > 1 - 0.02425) {
            const double q = std::sqrt(-2 * std::log(1 - p));
            z = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
        } else {
            const double q = p - 0.5, r = q * q;
            z = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
                (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
        }
        return uint32_t(std::max(0.0, std::floor(lambda + std::sqrt(lambda) * z + 0.5)));
    }
    // Inverse CDF by summation (lambda <= 64: at most a few hundred terms).
    double p = std::exp(-lambda), cdf = p;
    uint32_t k = 0;
    while (u >= cdf && k < 1000) {
        ++k;
        p *= lambda / double(k);
        cdf += p;
        if (p < 1e-18 && double(k) > lambda) break;  // the rest of the tail is below rounding
    }
    return k;
}

float GlintField::vertex_multiplier(const glm::ivec3& v, int level, double lambda, const Bin& b, uint32_t sun) const {
    const uint64_t h_cell = media::mix_seed(uint64_t(int64_t(v.x)), uint64_t(int64_t(v.y)), uint64_t(int64_t(v.z)),
                                            uint64_t(level));
    const uint64_t h = media::mix_seed(h_cell, uint64_t(uint32_t(b.i)), uint64_t(uint32_t(b.j)), uint64_t(sun));
    return float(double(poisson(lambda, to_unit(h))) / lambda);
}

float GlintField::level_multiplier(const glm::vec3& p, int level, const Bin& b, uint32_t sun) const {
    const double facets = std::ldexp(1.0, 2 * level);  // (spacing / d)^2 facets on the surface per lattice cell
    const double lambda = facets * double(b.lambda_per_facet);
    if (!(lambda > 0)) return 1;
    const double spacing = double(d_) * std::ldexp(1.0, level);
    // Each level's lattice is shifted by its own random offset so that the
    // lattices of two levels do not share vertices.
    const uint64_t lh = media::mix_seed(uint64_t(level), 0x61696e74ULL);
    const glm::dvec3 offset(to_unit(lh), to_unit(media::mix_seed(lh, 1)), to_unit(media::mix_seed(lh, 2)));
    const glm::dvec3 q = glm::dvec3(p) / spacing + offset;
    const glm::dvec3 f = glm::floor(q), t = q - f;
    const glm::ivec3 v0(f);
    // Trilinear between the counts at the lattice's vertices: the pattern is
    // continuous on the surface, so the samples of one pixel (whose hits
    // spread over its footprint) see nearly one value and converge fast.
    double sum = 0;
    for (int k = 0; k < 8; ++k) {
        const glm::ivec3 o(k & 1, (k >> 1) & 1, (k >> 2) & 1);
        const double w = (o.x ? t.x : 1 - t.x) * (o.y ? t.y : 1 - t.y) * (o.z ? t.z : 1 - t.z);
        if (w > 0) sum += w * double(vertex_multiplier(v0 + o, level, lambda, b, sun));
    }
    return float(sum);
}

float GlintField::multiplier(const SurfaceHit& h, const glm::vec3& wo, const glm::vec3& wi) const {
    if (!active() || !(h.footprint > 0) || wo.z <= 0 || wi.z <= 0) return 1;
    const Frame frame(h.ns);
    uint32_t sun = 0;
    for (; sun < suns_.size(); ++sun) {
        const GlintSource& s = suns_[sun];
        // A delta sun (radius 0) is one direction: give it the facet's own width.
        const float radius = std::max(s.half_angle, 1e-4f);
        if (glm::dot(wi, frame.to_local(s.dir)) >= std::cos(radius)) break;
    }
    if (sun == suns_.size()) return 1;
    // The facets that glint are those facing the sun's centre: one value over
    // the sun's disc (a bin spans the disc), so sampling the disc adds no noise.
    const glm::vec3 m = glm::normalize(wo + frame.to_local(suns_[sun].dir));
    if (m.z <= 0) return 1;
    // The ray cone's cross-section spread over the surface it meets.
    const double area = double(h.footprint) * double(h.footprint) / std::max(0.1, double(wo.z));
    const double level = std::clamp(0.5 * std::log2(area / (double(d_) * double(d_))), 0.0, double(kMaxLevel));
    const int l0 = int(level);
    const float t = float(level - l0);
    const Bin b = bin(m, sides_[sun]);
    float s = level_multiplier(h.p, l0, b, sun);
    if (t > 0) s = (1 - t) * s + t * level_multiplier(h.p, l0 + 1, b, sun);
    return 1 - weight_ + weight_ * s;
}

}  // namespace snowfx::render

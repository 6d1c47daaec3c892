#include "media/random_walk.h"

#include "media/henyey_greenstein.h"
#include "snowfx/common/constants.h"

#include <algorithm>
#include <cmath>

namespace snowfx::media {

namespace {

// Per-channel weight of the walk so far: 3 W_c exp(l_c) / sum_k exp(l_k),
// with l_c = log(p_c / p_hero) and W_c the product of albedos (and roulette).
glm::dvec3 channel_weight(const glm::dvec3& albedo_product, const glm::dvec3& log_ratio) {
    double m = std::max({log_ratio.x, log_ratio.y, log_ratio.z});
    glm::dvec3 e(std::exp(log_ratio.x - m), std::exp(log_ratio.y - m), std::exp(log_ratio.z - m));
    return albedo_product * (3.0 / (e.x + e.y + e.z)) * e;
}

double max3(const glm::dvec3& v) { return std::max({v.x, v.y, v.z}); }

// Russian roulette; false: the walk is absorbed. Only when a channel weight
// may be low: the largest channel weight is at least the smallest albedo
// product (weights sum to 3 x a convex combination of the products).
bool roulette(glm::dvec3& albedo_product, const glm::dvec3& log_ratio, const WalkSettings& settings, Rng& rng) {
    if (std::min({albedo_product.x, albedo_product.y, albedo_product.z}) >= settings.roulette_below) return true;
    const double m = max3(channel_weight(albedo_product, log_ratio));
    if (m >= settings.roulette_below) return true;
    const double survive = m / settings.roulette_below;
    if (rng.uniform() >= survive) return false;
    albedo_product /= survive;
    return true;
}

// Cosine-distributed direction about the unit normal n.
glm::dvec3 sample_cosine_about(const glm::dvec3& n, double u1, double u2) {
    const double r = std::sqrt(u1), phi = 2.0 * common::kPi * u2;
    const glm::dvec3 a = std::abs(n.x) > 0.5 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
    const glm::dvec3 x = glm::normalize(glm::cross(a, n)), y = glm::cross(n, x);
    return glm::normalize(r * std::cos(phi) * x + r * std::sin(phi) * y + std::sqrt(std::max(0.0, 1.0 - u1)) * n);
}

}  // namespace

WalkSettings walk_settings(WalkMode mode, int max_bounces, double g) {
    WalkSettings s;
    s.max_bounces = max_bounces;
    if (mode == WalkMode::Exact) {
        s.similarity_after = -1;
        s.max_bounces = int(std::min(double(1 << 30), max_bounces / std::max(1e-3, 1.0 - g)));
    }
    return s;
}

WalkResult random_walk(const MediumCoefficients& medium, const WalkSettings& settings,
                       const glm::dvec3& entry, const glm::dvec3& dir,
                       const WalkBoundary& boundary, Rng& rng) {
    // Full and similarity-reduced coefficients.
    const glm::dvec3 sigma_t = medium.sigma_t, albedo = medium.albedo;
    const double g = medium.g;
    const glm::dvec3 sigma_t_reduced = sigma_t * (1.0 - g * albedo);
    const glm::dvec3 albedo_reduced = albedo * (1.0 - g) / (1.0 - g * albedo);

    const int hero = std::min(int(rng.uniform() * 3.0), 2);
    // log(sigma_t,c / sigma_t,hero) per phase: constant along the walk.
    const glm::dvec3 log_st_full = glm::log(sigma_t / sigma_t[hero]);
    const glm::dvec3 log_st_reduced = glm::log(sigma_t_reduced / sigma_t_reduced[hero]);

    glm::dvec3 albedo_product(1.0), log_ratio(0.0);
    glm::dvec3 p = entry, w = dir;

    WalkResult r;
    for (;;) {
        const bool reduced = settings.similarity_after >= 0 && r.bounces >= settings.similarity_after;
        const glm::dvec3& st = reduced ? sigma_t_reduced : sigma_t;
        const glm::dvec3& alb = reduced ? albedo_reduced : albedo;
        const glm::dvec3& log_st = reduced ? log_st_reduced : log_st_full;
        const double st_hero = st[hero];

        double t = -std::log1p(-rng.uniform()) / st_hero;
        BoundaryHit hit = boundary.intersect(p, w, t);
        if (hit.hit && hit.opaque) {
            // Reached the host: transmitted there with exp(-sigma_t,c t) per
            // channel, reflected by it, and on inside.
            log_ratio -= (st - st_hero) * hit.t;
            albedo_product *= hit.reflectance;
            p = hit.point;
            r.length += hit.t;
            ++r.bounces;
            ++r.contacts;
            if (r.bounces >= settings.max_bounces) {
                r.capped = true;
                r.capped_weight = channel_weight(albedo_product, log_ratio);
                return r;
            }
            if (!roulette(albedo_product, log_ratio, settings, rng)) return r;
            w = sample_cosine_about(-hit.normal, rng.uniform(), rng.uniform());
            continue;
        }
        if (hit.hit) {
            // Passed the boundary: probability exp(-sigma_t,c t) per channel.
            log_ratio -= (st - st_hero) * hit.t;
            r.length += hit.t;
            r.exited = true;
            r.point = hit.point;
            r.direction = w;
            r.normal = hit.normal;
            r.weight = channel_weight(albedo_product, log_ratio);
            return r;
        }
        if (r.bounces >= settings.max_bounces) {
            r.capped = true;
            r.capped_weight = channel_weight(albedo_product, log_ratio);
            return r;
        }
        // Scattering event at distance t: density sigma_t,c exp(-sigma_t,c t).
        log_ratio += log_st - (st - st_hero) * t;
        albedo_product *= alb;
        p += t * w;
        r.length += t;
        ++r.bounces;

        if (!roulette(albedo_product, log_ratio, settings, rng)) return r;  // absorbed
        // The direction of the next segment: HG for the first events, then
        // isotropic (the reduced medium's phase function).
        double u1 = rng.uniform(), u2 = rng.uniform();
        const bool next_reduced = settings.similarity_after >= 0 && r.bounces > settings.similarity_after;
        w = next_reduced ? sample_uniform_sphere(u1, u2) : hg_sample_direction(w, g, u1, u2);
    }
}

void WalkStats::add(const WalkResult& r) {
    ++walks;
    exited += r.exited ? 1 : 0;
    capped += r.capped ? 1 : 0;
    bounces += uint64_t(r.bounces);
    contacts += uint64_t(r.contacts);
    length += r.length;
    exit_weight += r.weight;
    capped_weight += r.capped_weight;
}

void WalkStats::merge(const WalkStats& o) {
    walks += o.walks; exited += o.exited; capped += o.capped; bounces += o.bounces; contacts += o.contacts;
    length += o.length; exit_weight += o.exit_weight; capped_weight += o.capped_weight;
}

glm::dvec3 WalkStats::cap_loss_fraction() const {
    glm::dvec3 f(0.0);
    for (int c = 0; c < 3; ++c) {
        double total = exit_weight[c] + capped_weight[c];
        f[c] = total > 0.0 ? capped_weight[c] / total : 0.0;
    }
    return f;
}

}  // namespace snowfx::media

#include "render/integrator/snowfall_haze.h"

#include "snowfx/common/constants.h"
#include "snowfx/common/rng.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstring>
#include <stdexcept>

namespace snowfx::render {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// [t0, t1] of the ray inside the box (empty: t0 > t1).
void box_interval(const Ray& r, const glm::vec3& lo, const glm::vec3& hi, float* t0, float* t1) {
    float a = -kInf, b = kInf;
    for (int k = 0; k < 3; ++k) {
        if (r.d[k] == 0) {
            if (r.o[k] < lo[k] || r.o[k] > hi[k]) { a = 1; b = 0; break; }
            continue;
        }
        const float inv = 1.0f / r.d[k];
        float n = (lo[k] - r.o[k]) * inv, f = (hi[k] - r.o[k]) * inv;
        if (n > f) std::swap(n, f);
        a = std::max(a, n);
        b = std::min(b, f);
    }
    *t0 = a;
    *t1 = b;
}

// [t0, t1] of the ray inside the ball (empty: t0 > t1), in double for
// rays that start far away.
void ball_interval(const Ray& r, const glm::vec3& c, float radius, float* t0, float* t1) {
    if (!std::isfinite(radius)) { *t0 = -kInf; *t1 = kInf; return; }
    const glm::dvec3 oc = glm::dvec3(r.o) - glm::dvec3(c), d(r.d);
    const double a = glm::dot(d, d), b = glm::dot(oc, d), q = glm::dot(oc, oc) - double(radius) * radius;
    const double disc = b * b - a * q;
    if (!(disc >= 0) || !(a > 0)) { *t0 = 1; *t1 = 0; return; }
    const double s = std::sqrt(disc);
    *t0 = float((-b - s) / a);
    *t1 = float((-b + s) / a);
}


}  // namespace

SnowfallHaze::SnowfallHaze(const HazeDesc& d, const std::function<int(const std::string&)>& material_index)
    : medium_min_(d.medium_min), medium_max_(d.medium_max), particle_min_(d.particle_min),
      particle_max_(d.particle_max), centre_(d.centre), radius_(d.radius), density_(d.number_density),
      discs_(d.discs), object_id_(d.object_id) {
    if (discs_.empty() || d.material_of.size() != discs_.size())
        throw std::runtime_error("haze '" + d.name + "': needs one material per disc");
    std::vector<int> frame_material;
    for (const std::string& m : d.materials) frame_material.push_back(material_index(m));
    for (uint16_t k : d.material_of) material_.push_back(frame_material.at(k));
    area_cdf_.resize(discs_.size());
    double sum = 0;
    for (size_t i = 0; i < discs_.size(); ++i) area_cdf_[i] = sum += discs_[i].w;
    if (!(sum > 0)) throw std::runtime_error("haze '" + d.name + "': its discs have no area");
    for (double& c : area_cdf_) c /= sum;
    table_.resize(size_t(kMu) * kPhi);
    for (int i = 0; i < kMu; ++i)
        for (int j = 0; j < kPhi; ++j) {
            const float mu = float(i) / (kMu - 1), phi = common::kTwoPiF * float(j) / kPhi, st = std::sqrt(1 - mu * mu);
            table_[size_t(i) * kPhi + j] = float(sigma_t_exact({st * std::cos(phi), mu, st * std::sin(phi)}));
        }
}

double SnowfallHaze::sigma_t_exact(const glm::vec3& w) const {
    double sum = 0;
    for (const glm::vec4& d : discs_) sum += double(d.w) * std::abs(double(d.x) * w.x + double(d.y) * w.y + double(d.z) * w.z);
    return density_ * sum / double(discs_.size());
}

float SnowfallHaze::sigma_t(const glm::vec3& w0) const {
    const glm::vec3 w = w0.y < 0 ? -w0 : w0;  // σ_t(ω) = σ_t(−ω)
    const float mu = std::clamp(w.y, 0.0f, 1.0f) * (kMu - 1);
    float phi = std::atan2(w.z, w.x);
    if (phi < 0) phi += common::kTwoPiF;
    phi *= kPhi / common::kTwoPiF;
    const int i = std::min(int(mu), kMu - 2), j = int(phi) % kPhi, j1 = (j + 1) % kPhi;
    const float fu = mu - float(i), fp = phi - std::floor(phi);
    const float* a = &table_[size_t(i) * kPhi];
    const float* b = a + kPhi;
    return (1 - fu) * ((1 - fp) * a[j] + fp * a[j1]) + fu * ((1 - fp) * b[j] + fp * b[j1]);
}

int SnowfallHaze::intervals(const Ray& ray, float tmax, float t0[2], float t1[2]) const {
    float a, b;
    box_interval(ray, medium_min_, medium_max_, &a, &b);
    a = std::max(a, 0.0f);
    b = std::min(b, tmax);
    if (!(a < b)) return 0;
    // The part where the particles are drawn: particle box ∩ ball (convex, one interval).
    float pa, pb, sa, sb;
    box_interval(ray, particle_min_, particle_max_, &pa, &pb);
    ball_interval(ray, centre_, radius_, &sa, &sb);
    const float ea = std::max(pa, sa), eb = std::min(pb, sb);
    int n = 0;
    if (!(ea < eb) || eb <= a || ea >= b) {
        t0[0] = a;
        t1[0] = b;
        return 1;
    }
    if (ea > a) { t0[n] = a; t1[n] = ea; ++n; }
    if (eb < b) { t0[n] = eb; t1[n] = b; ++n; }
    return n;
}

float SnowfallHaze::optical_depth_per_t(const Ray& ray) const {
    const float len = glm::length(ray.d);
    return len > 0 ? sigma_t(ray.d / len) * len : 0.0f;
}

float SnowfallHaze::transmittance(const Ray& ray, float tmax) const {
    float t0[2], t1[2];
    const int n = intervals(ray, tmax, t0, t1);
    if (n == 0) return 1;
    float length = 0;
    for (int k = 0; k < n; ++k) length += t1[k] - t0[k];
    return std::exp(-optical_depth_per_t(ray) * length);
}

bool SnowfallHaze::sample_distance(const Ray& ray, float tmax, float u, float* t) const {
    float t0[2], t1[2];
    const int n = intervals(ray, tmax, t0, t1);
    if (n == 0) return false;
    const float k = optical_depth_per_t(ray);
    if (!(k > 0)) return false;
    // Optical depth reached: −ln(1 − u); the ray passes if it exceeds the total.
    float tau = -std::log1p(-std::min(u, 1 - 1e-7f));
    for (int i = 0; i < n; ++i) {
        const float seg = k * (t1[i] - t0[i]);
        if (tau < seg) {
            *t = t0[i] + tau / k;
            return true;
        }
        tau -= seg;
    }
    return false;
}

void SnowfallHaze::flake_hit(const Ray& ray, float t, float u, SurfaceHit* h) const {
    const glm::vec3 w = glm::normalize(ray.d);
    uint64_t bits;
    {
        const double ud = double(u);
        std::memcpy(&bits, &ud, sizeof bits);
    }
    common::SplitMix64 rng(bits ^ 0x68617a65ull);  // "haze"
    // A disc ∝ area, kept with probability |n·ω|: ∝ area·|n·ω| (≤ 256 tries,
    // then the last one: the chance of getting there is negligible).
    size_t i = 0;
    for (int attempt = 0; attempt < 256; ++attempt) {
        i = size_t(std::upper_bound(area_cdf_.begin(), area_cdf_.end(), rng.uniform_double()) - area_cdf_.begin());
        i = std::min(i, discs_.size() - 1);
        if (rng.uniform_double() < std::abs(glm::dot(glm::vec3(discs_[i]), w))) break;
    }
    glm::vec3 n(discs_[i]);
    if (glm::dot(n, w) > 0) n = -n;
    h->p = ray.o + ray.d * t;
    h->p_error = glm::vec3(0.0f);  // nothing to re-hit: the flake is not in the scene
    h->ng = h->ns = n;
    h->uv = glm::vec2(0.5f);
    h->t = t;
    h->time = ray.time;
    h->prim_id = uint32_t(i);
    h->object_id = object_id_;
    h->object = -1;
    h->material = material_[i];
    h->instance = 0;
    h->prototype = 0;
    h->mesh = nullptr;
    h->bary = glm::vec2(0.0f);
}

}  // namespace snowfx::render

// "sun": a distant disc light with an angular size. Radiance is uniform over
// the disc, chosen so the irradiance on a plane facing the sun is
// `irradiance`·color (for a cap of half-angle α: E = π sin²α · L).
//   elevation         Float  degrees above the horizon        default 45
//   azimuth           Float  degrees, 0 = towards +Z, 90 = +X   default 0
//   irradiance        Float  on a plane facing the sun (1 ≈ 100 klux)   default 1
//   color             Color  tint                              default 1
//   angular_diameter  Float  degrees (the real sun: 0.53); 0 = delta light   default 0.53
#include "render/lights/light.h"
#include "render/param_helpers.h"
#include "render/sampling/sampling.h"
#include "render/perf/simd8.h"

#include <algorithm>
#include <cmath>

namespace snowfx::render {

glm::vec3 sun_direction(const ParamSet& p) {
    const float el = float(p.get_float("elevation")) * kPi / 180, az = float(p.get_float("azimuth")) * kPi / 180;
    return {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
}

namespace {

class Sun : public Light {
public:
    Sun(glm::vec3 dir, glm::vec3 irradiance, float half_angle) : dir_(dir), frame_(dir), irradiance_(irradiance) {
        cos_max_ = std::cos(half_angle);
        delta_ = half_angle <= 0;
        cone_pdf_ = delta_ ? 0 : 1 / (2 * kPi * (1 - cos_max_));
        // The solid angle from the float cos_max_ the cone is sampled and tested
        // with: for the real sun 1 - cos α ≈ 1e-5 is a few hundred float steps,
        // and sin²α of the exact angle put the disc's irradiance 0.25 % low.
        const double c = cos_max_;
        radiance_ = delta_ ? irradiance : irradiance / float(kPi * (1 - c * c));
    }
    bool sample(const SurfaceHit& ref, glm::vec2 u, LightSample* s) const override {
        const SurfaceHit* r = &ref;  // one lane of sample_many's kernel, so both agree bit for bit
        sample_many(1, &r, &u, &s);
        return true;
    }
    // Directions uniform in the disc's cone, eight lanes at a time (simd8.h).
    void sample_many(int n, const SurfaceHit* const*, const glm::vec2* u, LightSample* const* out) const override {
        constexpr int kChunk = 64;
        float ux[kChunk], uy[kChunk], wx[kChunk], wy[kChunk], wz[kChunk];
        simd::for_chunks<kChunk>(n, [&](int base, int m, int m8) {
            for (int k = 0; k < m8; ++k) {
                const glm::vec2& uk = u[base + std::min(k, m - 1)];
                ux[k] = uk.x;
                uy[k] = uk.y;
            }
            if (!delta_) cone_lanes(m8, ux, uy, wx, wy, wz);
            for (int k = 0; k < m; ++k) {
                LightSample& s = *out[base + k];
                s.wi = delta_ ? dir_ : glm::vec3(wx[k], wy[k], wz[k]);
                s.pdf = delta_ ? 1.0f : cone_pdf_;
                s.L = radiance_;
                s.infinite = true;
                s.delta = delta_;
                s.coherent = true;
            }
        });
    }
    glm::vec3 le(const glm::vec3& d) const override {
        return !delta_ && glm::dot(d, dir_) >= cos_max_ ? radiance_ : glm::vec3(0);
    }
    float pdf(const glm::vec3& d) const override {
        return !delta_ && glm::dot(d, dir_) >= cos_max_ ? cone_pdf_ : 0;
    }
    glm::vec3 le_pdf(const glm::vec3& d, float* pdf) const override {
        const bool in_disc = !delta_ && glm::dot(d, dir_) >= cos_max_;
        *pdf = in_disc ? cone_pdf_ : 0;
        return in_disc ? radiance_ : glm::vec3(0);
    }
    bool is_infinite() const override { return true; }
    bool is_delta() const override { return delta_; }
    // Its irradiance E over the bounding sphere's 4π R², as a sky's πL is
    // (light.h): pbrt-v4's π R² E weighs the sun a quarter as much against a
    // sky, and on a covered dragon under a 28° sun sampled the sky twice as
    // often as the sun (docs/peer-comparison.md: 1.5-1.9x less variance there).
    float power(float R) const override { return 4 * kPi * R * R * luminance(irradiance_); }

private:
    // glm::normalize(frame_.to_world(sample_uniform_cone(u, cos_max_))) of
    // the lanes [0, n), n a multiple of 8. One compiled copy (not inlined)
    // for sample() and sample_many(): inlined into each, the compiler may
    // round them differently (fused multiply-adds).
    [[gnu::noinline]] void cone_lanes(int n, const float* ux, const float* uy, float* wx, float* wy, float* wz) const {
        for (int k = 0; k < n; k += 8) {
            const simd::f8 vx = simd::load(ux + k);
            const simd::f8 c = (1.0f - vx) + vx * cos_max_;
            const simd::f8 sn = simd::sqrt(simd::max(simd::splat(0.0f), 1.0f - c * c));
            simd::f8 sp, cp;
            simd::sincos((2 * kPi) * simd::load(uy + k), &sp, &cp);
            const simd::f8 lx = sn * cp, ly = sn * sp;
            const simd::f8 x = lx * frame_.x.x + ly * frame_.y.x + c * frame_.z.x;
            const simd::f8 y = lx * frame_.x.y + ly * frame_.y.y + c * frame_.z.y;
            const simd::f8 z = lx * frame_.x.z + ly * frame_.y.z + c * frame_.z.z;
            const simd::f8 inv = 1.0f / simd::sqrt(x * x + y * y + z * z);
            simd::store(wx + k, x * inv);
            simd::store(wy + k, y * inv);
            simd::store(wz + k, z * inv);
        }
    }

    glm::vec3 dir_;
    Frame frame_;
    float cos_max_;
    float cone_pdf_;  // solid-angle density of a uniform direction in the disc
    bool delta_;
    glm::vec3 radiance_;
    glm::vec3 irradiance_;  // on a plane facing the sun
};

ParamTable params() {
    return {param_float("elevation", 45, -90, 90, "deg", "angle above the horizon"),
            param_float("azimuth", 0, -360, 360, "deg", "0 = towards +Z, 90 = towards +X"),
            param_float("irradiance", 1, 0, 1e6, "", "irradiance on a plane facing the sun (1 = 100 klux)"),
            param_vec("color", ParamType::Color, glm::dvec3(1), 0, 1e6, "", "tint"),
            param_float("angular_diameter", 0.53, 0, 30, "deg", "apparent diameter of the disc; 0 = delta light")};
}

std::unique_ptr<Light> make(const ParamSet& p, const LightContext&) {
    const glm::vec3 E = glm::vec3(p.get_vec3("color")) * float(p.get_float("irradiance"));
    return std::make_unique<Sun>(sun_direction(p), E, float(p.get_float("angular_diameter")) * kPi / 360);
}

LightRegistrar reg{"sun", params(), make};

}  // namespace
}  // namespace snowfx::render

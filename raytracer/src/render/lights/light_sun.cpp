// "sun": a distant disc light with an angular size. Radiance is uniform over
// the disc, chosen so the irradiance on a plane facing the sun is
// `irradiance`·color (for a cap of half-angle α: E = π sin²α · L); the real
// sun's angular diameter is 0.53°, 0 makes a delta light.
// Parameters: the table in params() below is their one description (name,
// type, default, range, unit, doc); `snowfx schema lights --markdown` prints it
// as docs/parameters/lights.md#sun.
#include "render/lights/light.h"
#include "scene/param_table.h"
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

ParamTable params() {
    return {ParamRow::real("elevation", 45, -90, 90, "deg", "angle above the horizon"),
            ParamRow::real("azimuth", 0, -360, 360, "deg", "0 = towards +Z, 90 = towards +X"),
            ParamRow::real("irradiance", 1, 0, 1e6, "", "irradiance on a plane facing the sun (1 = 100 klux)"),
            ParamRow::bounded_vec3("color", ParamType::Color, glm::dvec3(1), 0, 1e6, "", "tint"),
            ParamRow::real("angular_diameter", 0.53, 0, 30, "deg", "apparent diameter of the disc; 0 = delta light")};
}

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
    bool sample(const SurfaceHit&, glm::vec2 u, LightSample* s) const override {
        if (delta_) s->wi = dir_;
        else cone(u.x, u.y, &s->wi.x, &s->wi.y, &s->wi.z);
        finish(s);
        return true;
    }
    // The same kernel eight lanes at a time (simd8.h).
    void sample_many(int n, const SurfaceHit* const*, const glm::vec2* u, LightSample* const* out) const override {
        constexpr int kChunk = 64;
        float ux[kChunk], uy[kChunk];
        simd::for_chunks<kChunk>(n, [&](int base, int m, int m8) {
            for (int k = 0; k < m8; ++k) {
                const glm::vec2& uk = u[base + std::min(k, m - 1)];
                ux[k] = uk.x;
                uy[k] = uk.y;
            }
            for (int k = 0; k < m8; k += 8) {
                simd::f8 wx{}, wy{}, wz{};
                if (!delta_) cone(simd::load(ux + k), simd::load(uy + k), &wx, &wy, &wz);
                for (int l = 0; l < 8 && k + l < m; ++l) {
                    LightSample& s = *out[base + k + l];
                    s.wi = delta_ ? dir_ : glm::vec3(wx[l], wy[l], wz[l]);
                    finish(&s);
                }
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
    // often as the sun (docs/peer-noise-sources.md: 1.5-1.9x less variance there).
    float power(float R) const override { return 4 * kPi * R * R * luminance(irradiance_); }

private:
    // glm::normalize(frame_.to_world(sample_uniform_cone(u, cos_max_))),
    // written once over the float type F: float for sample(), simd::f8 for
    // sample_many(), so one lane and a batch agree by construction (every
    // product feeding a sum spelled simd::fmadd, simd::dot3).
    template <class F>
    void cone(F ux, F uy, F* wx, F* wy, F* wz) const {
        using simd::broadcast;
        using simd::dot3;
        const F c = simd::fmadd(ux, broadcast<F>(cos_max_), 1.0f - ux);  // (1 - u) + u cos α
        // 1 - c² rounded once: for the real sun c is within 1.1e-5 of 1, where
        // rounding c² first would put sin² off by up to ~1e-3 relative.
        const F sn = simd::sqrt(simd::max(broadcast<F>(0.0f), simd::fmadd(-c, c, broadcast<F>(1.0f))));
        F sp, cp;
        simd::sincos((2 * kPi) * uy, &sp, &cp);
        const F lx = sn * cp, ly = sn * sp;
        const F x = dot3(lx, ly, c, broadcast<F>(frame_.x.x), broadcast<F>(frame_.y.x), broadcast<F>(frame_.z.x));
        const F y = dot3(lx, ly, c, broadcast<F>(frame_.x.y), broadcast<F>(frame_.y.y), broadcast<F>(frame_.z.y));
        const F z = dot3(lx, ly, c, broadcast<F>(frame_.x.z), broadcast<F>(frame_.y.z), broadcast<F>(frame_.z.z));
        const F inv = 1.0f / simd::sqrt(dot3(x, y, z, x, y, z));
        *wx = x * inv;
        *wy = y * inv;
        *wz = z * inv;
    }
    // Everything but the direction: the same for every sample.
    void finish(LightSample* s) const {
        s->pdf = delta_ ? 1.0f : cone_pdf_;
        s->L = radiance_;
        s->infinite = true;
        s->delta = delta_;
        s->coherent = true;
    }

    glm::vec3 dir_;
    Frame frame_;
    float cos_max_;
    float cone_pdf_;  // solid-angle density of a uniform direction in the disc
    bool delta_;
    glm::vec3 radiance_;
    glm::vec3 irradiance_;  // on a plane facing the sun
};

std::unique_ptr<Light> make(const ParamSet& p, const LightContext&) {
    const glm::vec3 E = glm::vec3(p.get_vec3("color")) * float(p.get_float("irradiance"));
    return std::make_unique<Sun>(sun_direction(p), E, float(p.get_float("angular_diameter")) * kPi / 360);
}

LightRegistrar reg{"sun", params(), make};

}  // namespace
}  // namespace snowfx::render

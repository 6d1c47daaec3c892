// "sun": a distant disc light with an angular size. Radiance is uniform over
// the disc, chosen so the irradiance on a plane facing the sun is
// `irradiance`·color (for a cap of half-angle α: E = π sin²α · L).
//   elevation         Float  degrees above the horizon        default 45
//   azimuth           Float  degrees, 0 = towards +Z, 90 = +X   default 0
//   irradiance        Float  on a plane facing the sun (1 ≈ 100 klux)   default 1
//   color             Color  tint                              default 1
//   angular_diameter  Float  degrees (the real sun: 0.53); 0 = delta light   default 0.53
#include "render/light.h"
#include "render/param_helpers.h"
#include "render/sampling.h"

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
        const float s = std::sin(half_angle);
        radiance_ = delta_ ? irradiance : irradiance / (kPi * s * s);
    }
    bool sample(const SurfaceHit&, glm::vec2 u, LightSample* s) const override {
        if (delta_) {
            s->wi = dir_;
            s->pdf = 1;
        } else {
            s->wi = glm::normalize(frame_.to_world(sample_uniform_cone(u, cos_max_)));
            s->pdf = cone_pdf_;
        }
        s->L = radiance_;
        s->infinite = true;
        s->delta = delta_;
        s->coherent = true;
        return true;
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
    float power(float R) const override { return kPi * R * R * luminance(irradiance_); }

private:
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

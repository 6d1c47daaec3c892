// "sky": the sky dome, constant or Preetham.
// The Preetham model (Preetham, Shirley, Smits 1999) takes the sun direction
// from the scene's first "sun" light (elevation 45° if none), so sky and sun
// agree. Its luminance in kcd/m² is divided by 100 so that 1.0 ≈ 100 klux
// matches the sun's irradiance scale. The sky is baked into a cube map of
// 6 faces of 64×64 texels (cube_map.h: no trig per lookup or sample;
// half-float radiance; texels of 1.8° at a face centre, 0.8° at its corners,
// 1.3° as the root of the mean solid angle, against 1.1° for the 256×128
// equal-area map it replaced; radiance bilinear between texel centres, so
// the sky seen directly shows no texel bands), importance sampled by
// 4×4-texel blocks.
//
// Parameters: the table in params() below is their one description (name,
// type, default, range, unit, doc); `snowfx schema lights --markdown` prints it
// as docs/parameters/lights.md#sky.
#include "render/lights/light_sky.h"

#include "render/lights/cube_map.h"
#include "render/lights/light.h"
#include "scene/param_table.h"
#include "render/sampling/sampling.h"

#include <algorithm>
#include <cmath>

namespace snowfx::render {
namespace {

ParamTable params() {
    return {ParamRow::choice("model", "constant", "constant|preetham", "constant | preetham"),
            ParamRow::bounded_vec3("radiance", ParamType::Color, glm::dvec3(1), 0, 1e6, "", "constant model: radiance"),
            ParamRow::real("turbidity", 3, 1.7, 10, "", "preetham: atmospheric turbidity"),
            ParamRow::real("intensity", 1, 0, 1e6, "", "preetham: multiplier"),
            ParamRow::bounded_vec3("ground", ParamType::Color, glm::dvec3(0), 0, 1e6, "", "preetham: radiance below the horizon")};
}

constexpr int kSkyFaceSize = 64;

// Sampled uniformly over the sphere when it is the only light; beside others
// its selection weight is 0 (power(), light.h).
class ConstantSky : public Light {
public:
    explicit ConstantSky(glm::vec3 L) : L_(L) {}
    bool sample(const SurfaceHit&, glm::vec2 u, LightSample* s) const override {
        s->wi = sample_uniform_sphere(u);
        s->pdf = 1 / (4 * kPi);
        s->L = L_;
        s->infinite = true;
        return true;
    }
    glm::vec3 le(const glm::vec3&) const override { return L_; }
    float pdf(const glm::vec3&) const override { return 1 / (4 * kPi); }
    bool is_infinite() const override { return true; }
    // Left to BSDF sampling beside other lights (light.h); 4π² R² L before,
    // as a baked sky's.
    float power(float) const override { return 0; }

private:
    glm::vec3 L_;
};

class MapSky : public Light {
public:
    explicit MapSky(std::unique_ptr<CubeMap> m) : map_(std::move(m)) {}
    bool sample(const SurfaceHit&, glm::vec2 u, LightSample* s) const override {
        s->wi = map_->sample(u, &s->pdf, &s->L);
        if (s->pdf <= 0) return false;
        s->infinite = true;
        return true;
    }
    glm::vec3 le(const glm::vec3& d) const override { return map_->radiance(d); }
    float pdf(const glm::vec3& d) const override { return map_->pdf(d); }
    glm::vec3 le_pdf(const glm::vec3& d, float* pdf) const override { return map_->radiance_pdf(d, pdf); }
    void sample_many(int n, const SurfaceHit* const*, const glm::vec2* u, LightSample* const* out) const override {
        constexpr int kChunk = CubeMap::kBatch;
        glm::vec3 wi[kChunk], L[kChunk];
        float pdf[kChunk];
        for (int k0 = 0; k0 < n; k0 += kChunk) {
            const int m = std::min(kChunk, n - k0);
            map_->sample_many(m, u + k0, wi, pdf, L);
            for (int k = 0; k < m; ++k) {
                LightSample* s = out[k0 + k];
                s->wi = wi[k];
                s->pdf = pdf[k];  // 0: failed, as sample() would return
                s->L = L[k];
                s->infinite = true;
            }
        }
    }
    void le_pdf_many(int n, const glm::vec3* dirs, glm::vec3* L, float* pdf) const override {
        map_->radiance_pdf_many(n, dirs, L, pdf);
    }
    bool is_infinite() const override { return true; }
    float power(float R) const override { return 4 * kPi * kPi * R * R * map_->mean_luminance(); }

private:
    std::unique_ptr<CubeMap> map_;
};

}  // namespace

PreethamSky::PreethamSky(const glm::vec3& sun, float T, float scale, glm::vec3 ground)
    : sun_(sun), ground_(ground), scale_(scale), theta_sun_(std::acos(std::clamp(sun.y, 0.0f, 1.0f)) * 0.999f) {
    const float ts = theta_sun_;
    pY_ = {0.1787f * T - 1.4630f, -0.3554f * T + 0.4275f, -0.0227f * T + 5.3251f, 0.1206f * T - 2.5771f,
           -0.0670f * T + 0.3703f};
    px_ = {-0.0193f * T - 0.2592f, -0.0665f * T + 0.0008f, -0.0004f * T + 0.2125f, -0.0641f * T - 0.8989f,
           -0.0033f * T + 0.0452f};
    py_ = {-0.0167f * T - 0.2608f, -0.0950f * T + 0.0092f, -0.0079f * T + 0.2102f, -0.0441f * T - 1.6537f,
           -0.0109f * T + 0.0529f};
    const float chi = (4.0f / 9 - T / 120) * (kPi - 2 * ts);
    Yz_ = (4.0453f * T - 4.9710f) * std::tan(chi) - 0.2155f * T + 2.4192f;
    const float t2 = ts * ts, t3 = t2 * ts;
    xz_ = T * T * (0.00166f * t3 - 0.00375f * t2 + 0.00209f * ts) +
          T * (-0.02903f * t3 + 0.06377f * t2 - 0.03202f * ts + 0.00394f) +
          (0.11693f * t3 - 0.21196f * t2 + 0.06052f * ts + 0.25886f);
    yz_ = T * T * (0.00275f * t3 - 0.00610f * t2 + 0.00317f * ts) +
          T * (-0.04214f * t3 + 0.08970f * t2 - 0.04153f * ts + 0.00516f) +
          (0.15346f * t3 - 0.26756f * t2 + 0.06670f * ts + 0.26688f);
}

float PreethamSky::perez(const Perez& p, float cos_theta, float gamma) {
    const float cg = std::cos(gamma);
    return (1 + p.A * std::exp(p.B / std::max(cos_theta, 1e-3f))) * (1 + p.C * std::exp(p.D * gamma) + p.E * cg * cg);
}

glm::vec3 PreethamSky::operator()(const glm::vec3& d) const {
    if (d.y <= 0) return ground_;
    const float ts = theta_sun_;
    const float gamma = std::acos(std::clamp(glm::dot(d, sun_), -1.0f, 1.0f));
    const float Y = Yz_ * perez(pY_, d.y, gamma) / perez(pY_, 1, ts);
    const float x = xz_ * perez(px_, d.y, gamma) / perez(px_, 1, ts);
    const float y = yz_ * perez(py_, d.y, gamma) / perez(py_, 1, ts);
    const glm::vec3 XYZ{x / y * Y, Y, (1 - x - y) / y * Y};
    const glm::vec3 rgb(3.2409699f * XYZ.x - 1.5373832f * XYZ.y - 0.4986108f * XYZ.z,
                        -0.9692436f * XYZ.x + 1.8759675f * XYZ.y + 0.0415551f * XYZ.z,
                        0.0556301f * XYZ.x - 0.2039770f * XYZ.y + 1.0569715f * XYZ.z);
    return glm::max(rgb, glm::vec3(0)) * (scale_ / 100);
}

namespace {

std::unique_ptr<Light> make(const ParamSet& p, const LightContext& ctx) {
    if (p.get_string("model") == "constant") return std::make_unique<ConstantSky>(glm::vec3(p.get_vec3("radiance")));
    glm::vec3 sun = glm::normalize(glm::vec3(0, 1, 1));
    if (ctx.all)
        for (const LightDesc& l : *ctx.all)
            if (l.type == "sun") { sun = sun_direction(l.params); break; }
    const PreethamSky sky(sun, float(p.get_float("turbidity")), float(p.get_float("intensity")),
                          glm::vec3(p.get_vec3("ground")));
    // The sky is smooth (the sun is its own light): sampling by 4×4-texel blocks
    // loses little and keeps the sampling tables (6 × 16×16) in cache.
    return std::make_unique<MapSky>(std::make_unique<CubeMap>(kSkyFaceSize, 4, sky));
}

LightRegistrar reg{"sky", params(), make};

}  // namespace
}  // namespace snowfx::render

// "environment": HDR latitude-longitude map (see env_map.h for the mapping),
// radiance bilinear between texel centres, importance sampled. The file is
// any image OpenImageIO reads (EXR, HDR, ...).
// Parameters: the table in params() below is their one description (name,
// type, default, range, unit, doc); `snowfx schema lights --markdown` prints it
// as docs/parameters/lights.md#environment.
#include "render/lights/env_map.h"
#include "render/lights/light.h"
#include "scene/param_table.h"
#include "render/sampling/sampling.h"

namespace snowfx::render {
namespace {

ParamTable params() {
    return {ParamRow::text("file", ParamType::Path, "", "latitude-longitude HDR image", true),
            ParamRow::text("colorspace", ParamType::String, "Linear Rec.709", "OCIO colour space of the file"),
            ParamRow::real("intensity", 1, 0, 1e6, "", "multiplier"),
            ParamRow::real("rotation", 0, -360, 360, "deg", "rotation about +Y"),
            ParamRow::flag("importance_sampling", true, "false: uniform sphere sampling (tests)")};
}

class EnvironmentLight : public Light {
public:
    explicit EnvironmentLight(std::unique_ptr<EnvironmentMap> m) : map_(std::move(m)) {}
    bool sample(const SurfaceHit&, glm::vec2 u, LightSample* s) const override {
        s->wi = map_->sample(u, &s->pdf, &s->L);
        if (s->pdf <= 0) return false;
        s->infinite = true;
        return true;
    }
    glm::vec3 le(const glm::vec3& d) const override { return map_->radiance(d); }
    float pdf(const glm::vec3& d) const override { return map_->pdf(d); }
    glm::vec3 le_pdf(const glm::vec3& d, float* pdf) const override { return map_->radiance_pdf(d, pdf); }
    bool is_infinite() const override { return true; }
    float power(float R) const override { return 4 * kPi * kPi * R * R * map_->mean_luminance(); }

private:
    std::unique_ptr<EnvironmentMap> map_;
};

std::unique_ptr<Light> make(const ParamSet& p, const LightContext&) {
    Image img = load_image_linear(p.get_string("file"), p.get_string("colorspace"));
    const float k = float(p.get_float("intensity"));
    for (float& v : img.rgb) v *= k;
    return std::make_unique<EnvironmentLight>(std::make_unique<EnvironmentMap>(
        std::move(img), float(p.get_float("rotation")) * kPi / 180, p.get_bool("importance_sampling")));
}

LightRegistrar reg{"environment", params(), make};

}  // namespace
}  // namespace snowfx::render

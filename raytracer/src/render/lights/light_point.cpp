// "point": isotropic point light.
// Parameters: the table in params() below is their one description (name,
// type, default, range, unit, doc); `snowfx schema lights --markdown` prints it
// as docs/parameters/lights.md#point.
#include "render/lights/light.h"
#include "scene/param_table.h"
#include "render/sampling/sampling.h"

namespace snowfx::render {
namespace {

ParamTable params() {
    return {ParamRow::bounded_vec3("position", ParamType::Vec3, {0, 2, 0}, -1e300, 1e300, "m", "position"),
            ParamRow::real("intensity", 1, 0, 1e12, "", "radiant intensity per steradian"),
            ParamRow::bounded_vec3("color", ParamType::Color, glm::dvec3(1), 0, 1e6, "", "tint")};
}

class PointLight : public Light {
public:
    PointLight(glm::vec3 p, glm::vec3 I) : p_(p), I_(I) {}
    bool sample(const SurfaceHit& ref, glm::vec2, LightSample* s) const override {
        const glm::vec3 d = p_ - ref.p;
        const float d2 = glm::dot(d, d);
        if (d2 == 0) return false;
        s->wi = d / std::sqrt(d2);
        s->L = I_ / d2;
        s->pdf = 1;
        s->p = p_;
        s->delta = true;
        return true;
    }
    bool is_delta() const override { return true; }
    float power(float) const override { return 4 * kPi * luminance(I_); }

private:
    glm::vec3 p_, I_;
};

std::unique_ptr<Light> make(const ParamSet& p, const LightContext&) {
    return std::make_unique<PointLight>(glm::vec3(p.get_vec3("position")),
                                        glm::vec3(p.get_vec3("color")) * float(p.get_float("intensity")));
}

LightRegistrar reg{"point", params(), make};

}  // namespace
}  // namespace snowfx::render

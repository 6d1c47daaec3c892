// The Lambertian exit lobe (exit_lobe.h). Out of line on purpose: its
// sampling is compiled once, whichever copy of the path loop calls it.
#include "render/integrator/exit_lobe.h"

#include "render/sampling/sampling.h"

namespace snowfx::render {

glm::vec3 LambertianExit::eval(const SurfaceHit&, const glm::vec3&, const glm::vec3& wi) const {
    return wi.z > 0 ? glm::vec3(kInvPi) : glm::vec3(0);
}

float LambertianExit::pdf(const SurfaceHit&, const glm::vec3&, const glm::vec3& wi) const {
    return wi.z > 0 ? wi.z * kInvPi : 0;
}

bool LambertianExit::sample(const SurfaceHit&, const glm::vec3&, float, glm::vec2 u, BSDFSample* s) const {
    s->wi = sample_cosine_hemisphere(u);
    s->pdf = s->wi.z * kInvPi;
    s->f = glm::vec3(kInvPi);
    s->weight = glm::vec3(1);
    s->specular = false;
    return s->pdf > 0;
}

const LambertianExit kLambertianExit;

}  // namespace snowfx::render

// A diffuse ground under the sun's disc and a constant sky, direct light only:
// the scene with an analytic answer that the light-sampling tests share.
#pragma once

#include "render_fixture.h"
#include "snowfx/common/constants.h"

#include <cmath>

namespace snowfx::test {

struct SunSkyGround {
    double elevation_deg = 28;
    double albedo = 0.5;
    double sun_irradiance = 1.0;  // W/m² on a surface facing the sun
    double sky_radiance = 0.3;
};

inline TestScene sun_sky_ground(const SunSkyGround& g) {
    TestScene t(4, 4);
    t.scene.render.max_depth = 1;  // direct light (the sky found by BSDF sampling included)
    t.material("ground", "diffuse").set("color", constant_texture(glm::dvec3(g.albedo)));
    t.mesh(quad(2), "ground");
    ParamSet& sun = t.light("sun");
    sun.set("elevation", g.elevation_deg);
    sun.set("angular_diameter", 0.53);
    sun.set("irradiance", g.sun_irradiance);
    ParamSet& sky = t.light("sky");
    sky.set("model", std::string("constant"));
    sky.set("radiance", glm::dvec3(g.sky_radiance));
    return t;
}

// ρ/π (E sin(elevation) + π L_sky): the sky's whole upper hemisphere is seen,
// the sun's disc is wholly above the horizon.
inline double sun_sky_ground_radiance(const SunSkyGround& g) {
    return g.albedo / snowfx::common::kPi * (g.sun_irradiance * std::sin(g.elevation_deg * snowfx::common::kPi / 180) + snowfx::common::kPi * g.sky_radiance);
}

}  // namespace snowfx::test
